/* rf_pt.cl: the path tracer's entry point (and IBPT's camera pass, bp.mis = 1): one camera
   path per work-item, in Morton order, one record per path written after its last bounce
   (DESIGN section 6). */
#include "rf_camera.h"
#include "rf_pt.h"
#include "rf_record.h"
#include "rf_scene_args.cl"

__kernel void pt_trace(RF_SCENE_ARGS, RfCamera cam, RfBatchParams bp, __global const uint* order,
                       __global float4* records) {
  uint j = get_global_id(0);
  if (j >= bp.count) return;
  RF_SCENE_VIEW(sc, bp);

  uint local_index = bp.sorted ? order[j] : j;
  ulong index = bp.index_base + local_index;
  float2 pos = image_position(index, bp.seed, bp.random_image, cam.width, cam.height);
  RfSampler smp = sampler_make(index, bp.seed, RF_PT_FIRST_DIM);
  float3 lens = camera_lens_point(cam, sampler_get(&smp, 2u), sampler_get(&smp, 3u));
  float3 d = camera_ray_direction(cam, pos.x, pos.y, lens);
  float3 L = pt_radiance(&sc, cam, lens, d, &smp, bp.max_depth, bp.rr_depth, bp.mis);
  if (L.x == 0.0f && L.y == 0.0f && L.z == 0.0f)
    records[j] = record_empty();
  else
    records[j] = record_make(L, image_pixel(pos.x, cam.width), image_pixel(pos.y, cam.height));
}
