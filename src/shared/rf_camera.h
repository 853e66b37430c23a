/* rf_camera.h: the pinhole camera. */
#ifndef RF_CAMERA_H
#define RF_CAMERA_H
#include "rf_math.h"
#include "rf_types.h"

/* Primary ray direction (unit) through film position (px, py) in pixels, y down. */
RF_FN float3 camera_direction(RfCamera c, float px, float py) {
  float sx = (2.0f * px / (float)c.width - 1.0f) * c.tan_x;
  float sy = (1.0f - 2.0f * py / (float)c.height) * c.tan_y;
  return f3_normalize(f4_xyz(c.w) + f4_xyz(c.u) * sx + f4_xyz(c.v) * sy);
}

#endif
