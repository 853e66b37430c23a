// index_range.h: sets of sample indices. A render's samples are the indices of one range of
// the 64-bit sample space (RenderSettings::first_index, + samples); every sample's paths depend
// only on its index and the seed, so a render split into disjoint sets of indices (--part,
// devices, MPI ranks) and merged is a render of their union (docs/distributed.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace rf {

// The indices [begin, end).
struct IndexRange {
  uint64_t begin = 0, end = 0;
  uint64_t size() const { return end - begin; }
  bool operator==(const IndexRange& o) const { return begin == o.begin && end == o.end; }
};

// Part k (1 <= k <= n) of n of the indices [0, total): [total (k-1) / n, total k / n), so the
// parts are disjoint, cover the range and differ in size by at most one sample.
IndexRange part_range(uint64_t total, uint64_t k, uint64_t n);

// "--part k/N": k and N, or std::invalid_argument naming the flag.
void parse_part(const std::string& text, uint64_t* k, uint64_t* n);

// Sorted by begin, empty ranges dropped, touching ranges joined.
std::vector<IndexRange> normalize_ranges(std::vector<IndexRange> r);
uint64_t ranges_size(const std::vector<IndexRange>& r);

// "0-1000,2000-3000" (each BEGIN-END with END excluded) and back; parse throws
// std::invalid_argument on anything else, or on ranges that overlap.
std::string format_ranges(const std::vector<IndexRange>& r);
std::vector<IndexRange> parse_ranges(const std::string& text);

// Whether two sets share an index; `where` gets the first shared range.
bool ranges_overlap(const std::vector<IndexRange>& a, const std::vector<IndexRange>& b, IndexRange* where = nullptr);

}  // namespace rf
