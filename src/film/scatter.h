// scatter.h: adding records into pixel sums (docs/design.md M6, docs/film.md). Two loops over the
// same rules: the paper's plain loop (the reference, and the baseline `rayfilm bench film`
// measures), and rayfilm's, which lets several threads share one record list without atomics
// (each owns interleaved blocks of rows) and prefetches the pixels it is about to add to.
//
// Both classify a record the same way, in this order: an empty slot; a pixel outside the
// image; a non-finite color; a zero color (skipped); else its color is added to the pixel.
// Both add the records of one pixel in list order, so their sums are bitwise equal.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "shared/rf_record.h"

namespace rf {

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

// The rules above, once: what a record is for a width x height film.
enum class RecordClass { Empty, Outside, NonFinite, Zero, Add };
inline RecordClass classify_record(const float4& r, uint32_t width, uint32_t height) {
  const uint32_t bits = record_bits(r);
  if (bits == RF_RECORD_EMPTY_BITS) return RecordClass::Empty;
  if (record_pixel_x(bits) >= width || record_pixel_y(bits) >= height) return RecordClass::Outside;
  if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z)) return RecordClass::NonFinite;
  if (r.x == 0.0f && r.y == 0.0f && r.z == 0.0f) return RecordClass::Zero;
  return RecordClass::Add;
}
// Counts a record that is not added (by `weight`: 1, or 0 where another part counts it).
inline void count_skipped(ContributeStats& st, RecordClass c, uint64_t weight = 1) {
  if (c == RecordClass::Empty) st.empty += weight;
  else if (c == RecordClass::Outside) st.rejected_coords += weight;
  else if (c == RecordClass::NonFinite) st.rejected_nonfinite += weight;
  else if (c == RecordClass::Zero) st.zero += weight;
}

// Pixel sums of a row-major image of float4 (xyz: the sum, w: unused).
struct PixelSums {
  float4* pixels;
  uint32_t width, height;
};

// The paper's loop: one record after the other, no prefetch.
ContributeStats scatter_plain(PixelSums img, const float4* records, size_t count);

// Rows are dealt to `parts` owners in blocks of kScatterBlockRows: block b belongs to part
// b % parts. scatter_part adds only the records of its part's rows (and counts, in part 0,
// the records that belong to no row: empty, outside, non-finite, zero), so the parts of one
// list may run on different threads at once and their stats add up to scatter_plain's.
constexpr uint32_t kScatterBlockRows = 8;
ContributeStats scatter_part(PixelSums img, const float4* records, size_t count, int part, int parts);

}  // namespace rf
