/* rf_lt.cl: light tracing's entry points (and IBPT's light pass, bp.mis = 1): one light path
   per work-item, one kernel per bounce, each writing at most one record per path into that
   bounce's staging slot, and raising the bounce's alive flag if the path goes on. */
#include "rf_lt.h"
#include "rf_scene_args.cl"

__kernel void lt_start_kernel(RF_PASS_ARGS, __global RfLightPath* paths) {
  uint j = get_global_id(0);
  if (j >= bp.count) return;
  RF_SCENE_VIEW(sc, bp);
  RfLightPath st;
  records[j] = lt_start(&sc, &cam, bp.index_base + j, bp.seed, bp.mis, bp.max_depth, bp.hide_emitters, &st);
  paths[j] = st;
  /* every writer writes the same value; reading first keeps the cache line shared (on a CPU
     device, stores from every work-item to one line would bounce it between the cores) */
  if (st.alive && alive[bp.bounce % RF_ALIVE_SLOTS] == 0u) alive[bp.bounce % RF_ALIVE_SLOTS] = 1u;
}

__kernel void lt_bounce_kernel(RF_PASS_ARGS, __global RfLightPath* paths) {
  uint j = get_global_id(0);
  if (j >= bp.count) return;
  RF_SCENE_VIEW(sc, bp);
  RfLightPath st = paths[j];
  records[j] = lt_bounce(&sc, &cam, bp.seed, bp.mis, bp.max_depth, bp.rr_depth, bp.hide_emitters, &st);
  paths[j] = st;
  /* every writer writes the same value; reading first keeps the cache line shared (on a CPU
     device, stores from every work-item to one line would bounce it between the cores) */
  if (st.alive && alive[bp.bounce % RF_ALIVE_SLOTS] == 0u) alive[bp.bounce % RF_ALIVE_SLOTS] = 1u;
}
