#include "util/index_range.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>

namespace rf {

IndexRange part_range(uint64_t total, uint64_t k, uint64_t n) {
  if (n == 0 || k == 0 || k > n) throw std::invalid_argument("part_range: part k of n needs 1 <= k <= n");
  // 128-bit products: total x k does not fit 64 bits for large renders
  const unsigned __int128 t = total;
  IndexRange r;
  r.begin = static_cast<uint64_t>(t * (k - 1) / n);
  r.end = static_cast<uint64_t>(t * k / n);
  return r;
}

namespace {
bool parse_u64(const std::string& s, uint64_t* v) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) return false;
  errno = 0;
  *v = std::strtoull(s.c_str(), nullptr, 10);
  return errno != ERANGE;
}
}  // namespace

void parse_part(const std::string& text, uint64_t* k, uint64_t* n) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos || !parse_u64(text.substr(0, slash), k) || !parse_u64(text.substr(slash + 1), n))
    throw std::invalid_argument("--part " + text + ": expected K/N, part K of N, such as 2/8");
  if (*n == 0 || *k == 0 || *k > *n)
    throw std::invalid_argument("--part " + text + ": K must be from 1 to N (parts are counted from 1)");
}

std::vector<IndexRange> normalize_ranges(std::vector<IndexRange> r) {
  r.erase(std::remove_if(r.begin(), r.end(), [](const IndexRange& x) { return x.end <= x.begin; }), r.end());
  std::sort(r.begin(), r.end(), [](const IndexRange& a, const IndexRange& b) { return a.begin < b.begin; });
  std::vector<IndexRange> out;
  for (const IndexRange& x : r) {
    if (!out.empty() && x.begin <= out.back().end)
      out.back().end = std::max(out.back().end, x.end);
    else
      out.push_back(x);
  }
  return out;
}

uint64_t ranges_size(const std::vector<IndexRange>& r) {
  uint64_t n = 0;
  for (const IndexRange& x : r) n += x.size();
  return n;
}

std::string format_ranges(const std::vector<IndexRange>& r) {
  std::string s;
  for (const IndexRange& x : r) {
    if (!s.empty()) s += ',';
    s += std::to_string(x.begin);
    s += '-';
    s += std::to_string(x.end);
  }
  return s;
}

std::vector<IndexRange> parse_ranges(const std::string& text) {
  std::vector<IndexRange> r;
  size_t at = 0;
  while (at <= text.size()) {
    size_t comma = text.find(',', at);
    if (comma == std::string::npos) comma = text.size();
    const std::string item = text.substr(at, comma - at);
    const size_t dash = item.find('-');
    IndexRange x;
    if (dash == std::string::npos || !parse_u64(item.substr(0, dash), &x.begin) ||
        !parse_u64(item.substr(dash + 1), &x.end) || x.end <= x.begin)
      throw std::invalid_argument("sample ranges '" + text + "': expected BEGIN-END[,BEGIN-END...] with BEGIN < END");
    if (!r.empty() && x.begin < r.back().end)
      throw std::invalid_argument("sample ranges '" + text + "': not in increasing order, or overlapping");
    r.push_back(x);
    at = comma + 1;
  }
  return r;
}

bool ranges_overlap(const std::vector<IndexRange>& a, const std::vector<IndexRange>& b, IndexRange* where) {
  for (const IndexRange& x : a)
    for (const IndexRange& y : b) {
      const uint64_t lo = std::max(x.begin, y.begin), hi = std::min(x.end, y.end);
      if (lo < hi) {
        if (where) *where = {lo, hi};
        return true;
      }
    }
  return false;
}

}  // namespace rf
