// film.h: the image in host memory (DESIGN section 4). It stores unnormalized sums of
// record colors per pixel (float32 RGB padded to 16 bytes) and, for the whole image, the
// number of paths each estimator has traced. Pixel value = sum * W * H / N, computed at
// output time. Films merge by addition.
#pragma once
#include <cstddef>
#include <cstdint>

#include "shared/rf_record.h"

namespace rf {

enum class Estimator { Camera = 0, Light = 1 };

struct ContributeStats {
  uint64_t added = 0;  // records added to a pixel
  uint64_t empty = 0;  // empty slots (paths that contributed nothing)
  uint64_t zero = 0;   // records of zero color (skipped, nothing to add)
  uint64_t rejected_coords = 0;
  uint64_t rejected_nonfinite = 0;
  void merge(const ContributeStats& o) {
    added += o.added, empty += o.empty, zero += o.zero;
    rejected_coords += o.rejected_coords, rejected_nonfinite += o.rejected_nonfinite;
  }
};

class Film {
 public:
  // huge_pages: back the image with 2 MB pages where the kernel allows (DESIGN M9).
  Film(int width, int height, bool huge_pages = true);
  ~Film();
  Film(const Film&) = delete;
  Film& operator=(const Film&) = delete;

  int width() const { return m_width; }
  int height() const { return m_height; }
  size_t bytes() const { return m_bytes; }

  // Scatter-adds a record list (DESIGN M6). Rejects and counts records with coordinates
  // outside the image or a non-finite color; skips empty slots.
  ContributeStats contribute(const float4* records, size_t count);
  void add_paths(Estimator e, uint64_t n) { m_paths[static_cast<int>(e)] += n; }
  uint64_t paths(Estimator e) const { return m_paths[static_cast<int>(e)]; }
  // Adds a dense image of W*H float4 sums (the device-film baseline's read-back).
  void add_image(const float* rgba);
  void merge(const Film& other);

  const float4& sum(int x, int y) const { return m_pixels[static_cast<size_t>(y) * m_width + x]; }
  // Normalized radiance of a pixel (box filter): sum * W * H / N_camera, plus the same
  // for light-path records with N_light.
  float3 value(int x, int y) const;
  // The scale that turns sums into radiance (camera and light estimators share one film,
  // so IBPT, which traces equal counts, uses one factor; see DESIGN section 4).
  double scale() const;

 private:
  int m_width, m_height;
  size_t m_bytes;
  float4* m_pixels;
  uint64_t m_paths[2] = {0, 0};
};

}  // namespace rf
