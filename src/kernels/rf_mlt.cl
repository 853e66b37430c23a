/* rf_mlt.cl: the Markov chain kernels of PSSMLT and MMLT (rf_mlt.h): one work-item per
   bootstrap sample or per chain. A pass of cp.steps steps writes 2 x records weighted records
   per chain and step into its staging slot; no kernel needs an atomic (each chain owns its state and its counters). */
#include "rf_mlt.h"
#include "rf_scene_args.cl"

__kernel void mlt_bootstrap_kernel(RF_PASS_ARGS, __global float4* scratch, __global float* value) {
  uint j = get_global_id(0);
  if (j >= cp.count) return;
  RF_SCENE_VIEW(sc, bp);
  value[j] = mlt_bootstrap_item(&sc, &cam, mlt_chain_render(bp), bp.seed, &cp, bp.index_base + j,
                                scratch + (ulong)j * cp.records);
}

__kernel void mlt_start_kernel(RF_PASS_ARGS, __global const ulong* start, __global const int* depth,
                               __global float* pss, __global float4* recs, __global float* value,
                               __global uint* counters) {
  uint c = get_global_id(0);
  if (c >= cp.chains) return;
  RF_SCENE_VIEW(sc, bp);
  mlt_start_chain(&sc, &cam, mlt_chain_render(bp), bp.seed, &cp, c, start[c], depth[c], pss, recs, value, counters);
}

__kernel void mlt_step_kernel(RF_PASS_ARGS, __global float* pss_cur, __global float* pss_prop,
                              __global float4* recs_cur, __global float4* recs_prop, __global float* value,
                              __global const int* depth, __global uint* counters) {
  uint c = get_global_id(0);
  if (c >= cp.chains) return;
  RF_SCENE_VIEW(sc, bp);
  mlt_run_chain(&sc, &cam, mlt_chain_render(bp), bp.seed, &cp, c, pss_cur, pss_prop, recs_cur, recs_prop, value, depth,
                counters, records);
}
