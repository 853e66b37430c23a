#include "film/scatter.h"


namespace rf {

ContributeStats scatter_plain(PixelSums img, const float4* records, size_t count) {
  ContributeStats st;
  for (size_t i = 0; i < count; ++i) {
    const float4 r = records[i];
    const RecordClass c = classify_record(r, img.width, img.height);
    if (c != RecordClass::Add) {
      count_skipped(st, c);
      continue;
    }
    const uint32_t bits = record_bits(r);
    float4& px = img.pixels[static_cast<size_t>(record_pixel_y(bits)) * img.width + record_pixel_x(bits)];
    px.x += r.x;
    px.y += r.y;
    px.z += r.z;
    ++st.added;
  }
  return st;
}

// Records are taken in groups, software-pipelined: while the records of one group are
// classified and their pixels prefetched, the group before it is added, so each pixel line
// has a whole group's time to arrive (a random pixel of a large film is a cache and TLB
// miss: the groups keep many of them in flight instead of one).
constexpr int kScatterGroup = 32;

namespace {

struct Group {
  size_t slot[kScatterGroup];
  float4 color[kScatterGroup];
  int n = 0;
};

inline void add_group(float4* pixels, const Group& g) {
  for (int j = 0; j < g.n; ++j) {
    float4& px = pixels[g.slot[j]];
    px.x += g.color[j].x;
    px.y += g.color[j].y;
    px.z += g.color[j].z;
  }
}

}  // namespace

ContributeStats scatter_part(PixelSums img, const float4* records, size_t count, int part, int parts) {
  ContributeStats st;
  const bool counts = part == 0;  // part 0 counts the records that belong to no row
  const bool pow2 = (parts & (parts - 1)) == 0;
  const uint32_t mask = static_cast<uint32_t>(parts - 1), np = static_cast<uint32_t>(parts), me = static_cast<uint32_t>(part);
  Group groups[2];
  int cur = 0;
  size_t i = 0;
  while (i < count) {
    Group& g = groups[cur];
    g.n = 0;
    for (; i < count && g.n < kScatterGroup; ++i) {
      const float4 r = records[i];
      const RecordClass c = classify_record(r, img.width, img.height);
      if (c != RecordClass::Add) {
        count_skipped(st, c, counts);
        continue;
      }
      const uint32_t bits = record_bits(r);
      const uint32_t x = record_pixel_x(bits), y = record_pixel_y(bits);
      const uint32_t block = y / kScatterBlockRows;
      if ((pow2 ? block & mask : block % np) != me) continue;
      const size_t k = static_cast<size_t>(y) * img.width + x;
      __builtin_prefetch(img.pixels + k, 1, 3);
      g.slot[g.n] = k;
      g.color[g.n] = r;
      ++g.n;
    }
    cur ^= 1;
    add_group(img.pixels, groups[cur]);  // the group before (empty at first)
    st.added += static_cast<uint64_t>(groups[cur].n);
    groups[cur].n = 0;
  }
  add_group(img.pixels, groups[cur ^ 1]);
  st.added += static_cast<uint64_t>(groups[cur ^ 1].n);
  return st;
}

}  // namespace rf
