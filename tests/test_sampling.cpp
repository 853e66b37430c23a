// Sobol, Owen scrambling, Morton codes and record packing: host unit tests.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "shared/rf_morton.h"
#include "shared/rf_record.h"
#include "shared/rf_sobol.h"

// The unscrambled first dimensions of Sobol's sequence are known in closed form:
// dimension 0 is the van der Corput sequence (bit reversal of the index); dimension 1
// (polynomial x + 1, m_k = 1) gives V_k = sum of 2^(32-j) for j <= k with binomial parity.
TEST(Sobol, DimensionZeroIsVanDerCorput) {
  for (uint i = 0; i < 4096; ++i) EXPECT_EQ(sobol_bits(i, 0), reverse_bits_u32(i)) << i;
}

TEST(Sobol, FirstPointsOfDimensionOne) {
  // Direct order: index 1 -> 1/2, 2 -> 3/4 (V_2 = 0.11b), 3 -> 1/4, 4 -> 5/8 (V_3 = 0.101b).
  EXPECT_EQ(sobol_bits(1, 1), 0x80000000u);
  EXPECT_EQ(sobol_bits(2, 1), 0xC0000000u);
  EXPECT_EQ(sobol_bits(3, 1), 0x40000000u);
  EXPECT_EQ(sobol_bits(4, 1), 0xA0000000u);
}

// The host's byte tables give the bit loop's product (the OpenCL devices run the loop) for
// every dimension, on indices that set each byte alone, all bits, and random ones.
TEST(Sobol, HostByteTablesEqualTheBitLoop) {
  std::vector<uint> idx = {0u, 1u, 255u, 256u, 65535u, 65536u, 0x00FF0000u, 0xFF000000u, 0xFFFFFFFFu, 0x80000001u};
  uint x = 12345u;
  for (int k = 0; k < 2000; ++k) idx.push_back(x = x * 1664525u + 1013904223u);
  for (uint dim = 0; dim < RF_SOBOL_DIMS; ++dim)
    for (uint i : idx) ASSERT_EQ(sobol_bits_reversed(i, dim), sobol_bits_reversed_loop(i, dim)) << "dim " << dim << " i " << i;
}

// The host sampler's blocks of dimensions (sobol_block, 8 lanes at a time) give the values the
// OpenCL devices compute one at a time (bit loop, hashed scramble seed), bit for bit: for the
// two prepared seeds and one that is not, indices past 2^32 (no prepared seeds there), blocks
// that run to the table's end and dimensions past it, read in the order a path reads them and
// out of order (a blend reads a bounce's lobe number before its light sample).
TEST(Sobol, HostSamplerBlocksEqualTheDevicesValues) {
  const uint seed = 1234u, light_seed = seed ^ 0x4c54u;
  RfSobolSeeds prepared;
  sobol_prepare_seeds(&prepared, seed, light_seed);
  auto device_value = [](rf_u64 index, uint dim, uint s) {
    const uint lo = static_cast<uint>(index), hi = static_cast<uint>(index >> 32);
    if (dim >= RF_SOBOL_DIMS) return u32_to_unit_float(hash_combine(hash_combine(hash_combine(s, dim), lo), hi));
    return u32_to_unit_float(owen_scramble_reversed(sobol_bits_reversed_loop(lo, dim), sobol_seed(s, dim, hi)));
  };
  std::vector<rf_u64> idx = {0u, 1u, 255u, 256u, 0xFFFFFFFFu, (rf_u64(1) << 32) + 5u, (rf_u64(7) << 40) + 123456u};
  uint x = 99u;
  for (int k = 0; k < 300; ++k) idx.push_back(x = x * 1664525u + 1013904223u);
  // dimension orders: ascending from 2 (a camera path), from 0 (a light path), a bounce's
  // lobe number first, a light path's bounces announced by sampler_expect (kExpect: the next
  // 7 dimensions from that one) and read from their lens point on, and a run across the
  // table's end
  const uint kExpect = 1u << 16;
  std::vector<std::vector<uint>> orders = {{}, {}, {}, {}, {}};
  for (uint d = 2; d < 60; ++d) orders[0].push_back(d);
  for (uint d = 0; d < 60; ++d) orders[1].push_back(d);
  for (uint b = 0; b < 8; ++b)
    for (uint d : {3u, 0u, 1u, 2u, 3u, 4u, 5u, 6u}) orders[2].push_back(4u + 7u * b + d);
  for (uint b = 0; b < 16; ++b)
    for (uint d : {kExpect, 4u, 5u, 0u, 1u, 2u, 3u}) orders[3].push_back(8u + 7u * b + (d == kExpect ? kExpect : d));
  for (uint d = RF_SOBOL_DIMS - 12; d < RF_SOBOL_DIMS + 4; ++d) orders[4].push_back(d);
  int checked = 0;
  for (uint s : {seed, light_seed, 77u})
    for (rf_u64 i : idx)
      for (const auto& order : orders) {
        RfSampler smp = sampler_make(i, s, 0u);
        smp.prepared = &prepared;
        for (uint d : order) {
          if (d & kExpect) {
            sampler_expect(&smp, d & ~kExpect, 7u);
            continue;
          }
          ASSERT_EQ(sampler_get(&smp, d), device_value(i, d, s)) << "seed " << s << " index " << i << " dim " << d;
          ++checked;
        }
      }
  EXPECT_GT(checked, 100000);
}

// Every Sobol dimension is a (0,1)-sequence: the first 2^m points put exactly one point in
// each interval [k/2^m, (k+1)/2^m). Owen scrambling preserves it.
TEST(Sobol, EachDimensionIsStratifiedBeforeAndAfterScrambling) {
  const int m = 10;
  for (uint dim = 0; dim < RF_SOBOL_DIMS; dim += 7) {
    std::set<uint> plain, scrambled;
    for (uint i = 0; i < (1u << m); ++i) {
      plain.insert(sobol_bits(i, dim) >> (32 - m));
      scrambled.insert(static_cast<uint>(sobol_sample(i, dim, 1234u) * (1 << m)));
    }
    EXPECT_EQ(plain.size(), 1u << m) << "dim " << dim;
    EXPECT_EQ(scrambled.size(), 1u << m) << "dim " << dim;
  }
}

// Dimensions 0 and 1 form a (0,2)-sequence: the first 2^m points are a (0,m,2)-net, one point
// in every elementary interval of area 2^-m, and Owen scrambling keeps that (docs/design.md M2).
TEST(Sobol, ImagePlaneDimensionsAreAZeroMTwoNet) {
  const int m = 12;
  for (uint seed : {0u, 7u, 99u}) {
    for (int a = 0; a <= m; ++a) {
      std::set<uint64_t> cells;
      for (uint i = 0; i < (1u << m); ++i) {
        uint cx = static_cast<uint>(sobol_sample(i, 0, seed) * (1 << a));
        uint cy = static_cast<uint>(sobol_sample(i, 1, seed) * (1 << (m - a)));
        cells.insert((static_cast<uint64_t>(cx) << 32) | cy);
      }
      EXPECT_EQ(cells.size(), 1u << m) << "seed " << seed << " a " << a;
    }
  }
}

TEST(Sobol, DifferentSeedsAndIndexBlocksDecorrelate) {
  // Two seeds (and two 2^32-index blocks) give different scrambles of the same points.
  int same_seed = 0, same_block = 0;
  for (uint i = 0; i < 1000; ++i) {
    same_seed += sobol_sample(i, 3, 1) == sobol_sample(i, 3, 2);
    same_block += sobol_sample(i, 3, 1) == sobol_sample(i + (1ull << 32), 3, 1);
  }
  EXPECT_LT(same_seed, 5);
  EXPECT_LT(same_block, 5);
}

TEST(Sobol, ValuesLieInUnitInterval) {
  for (uint dim = 0; dim < RF_SOBOL_DIMS + 8; ++dim)
    for (uint64_t i = 0; i < 2000; ++i) {
      float v = sobol_sample(i * 7919u + (i << 33), dim, 5);
      ASSERT_GE(v, 0.0f);
      ASSERT_LT(v, 1.0f);
    }
}

TEST(Sobol, PseudoRandomDimensionsBeyondTheTableHaveMeanOneHalf) {
  // Mean of n uniform values: standard deviation 1/sqrt(12 n); bound at 5 sigma.
  const int n = 20000;
  double acc = 0;
  for (int i = 0; i < n; ++i) acc += sobol_sample(i, RF_SOBOL_DIMS + 3, 11);
  EXPECT_NEAR(acc / n, 0.5, 5.0 / std::sqrt(12.0 * n));
}

TEST(Morton, RoundTripsAndInterleaves) {
  std::mt19937 rng(42);
  for (int k = 0; k < 10000; ++k) {
    uint x = rng() & 0xFFFF, y = rng() & 0xFFFF;
    uint c = morton_encode(x, y);
    ASSERT_EQ(morton_decode_x(c), x);
    ASSERT_EQ(morton_decode_y(c), y);
  }
  for (uint v : {0u, 1u, 65534u, 65535u}) {
    EXPECT_EQ(morton_decode_x(morton_encode(v, 0)), v);
    EXPECT_EQ(morton_decode_y(morton_encode(0, v)), v);
  }
  EXPECT_EQ(morton_encode(1, 0), 1u);
  EXPECT_EQ(morton_encode(0, 1), 2u);
  EXPECT_EQ(morton_encode(3, 3), 15u);
  EXPECT_EQ(morton_encode(65535, 65535), 0xFFFFFFFFu);
}

TEST(Record, PackingRoundTripsAtCornerCoordinates) {
  const uint vals[] = {0u, 1u, 65534u, 65535u};
  for (uint x : vals)
    for (uint y : vals) {
      float4 r = record_make(make_float3(0.25f, 0.5f, 2.0f), x, y);
      // The .w float must survive being copied as a float (as the staging copy does).
      volatile float w = r.w;
      float4 copy = r;
      copy.w = w;
      uint bits = record_bits(copy);
      EXPECT_EQ(record_pixel_x(bits), x);
      EXPECT_EQ(record_pixel_y(bits), y);
      EXPECT_EQ(copy.x, 0.25f);
      EXPECT_EQ(copy.z, 2.0f);
    }
  EXPECT_EQ(record_bits(record_empty()), RF_RECORD_EMPTY_BITS);
  EXPECT_EQ(record_pack_pixel(65535, 65535), RF_RECORD_EMPTY_BITS);
}
