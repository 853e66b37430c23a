/* rf_pt.cl: the path tracer's entry point (and IBPT's camera pass, bp.mis = 1): one camera
   path per work-item, in Morton order, one record per path written after its last bounce
   (docs/design.md section 6). */
#include "rf_camera.h"
#include "rf_pt.h"
#include "rf_record.h"
#include "rf_scene_args.cl"

__kernel void pt_trace(RF_PASS_ARGS) {
  uint j = get_global_id(0);
  if (j >= bp.count) return;
  RF_SCENE_VIEW(sc, bp);

  uint local_index = bp.sorted ? order[j] : j;
  ulong index = bp.index_base + local_index;
  records[j] =
      pt_sample(&sc, &cam, index, bp.seed, bp.random_image, bp.max_depth, bp.rr_depth, bp.mis, bp.hide_emitters);
}
