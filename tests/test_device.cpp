// Device parity: the shared functions give the same results on the OpenCL device as on the
// host, and the boundary structs have the same layout on both sides.
#include <gtest/gtest.h>

#include <cstddef>
#include <random>

#include "scene/builtin.h"
#include "shared/rf_bsdf.h"
#include "shared/rf_bvh.h"
#include "shared/rf_morton.h"
#include "shared/rf_record.h"
#include "shared/rf_sobol.h"
#include "test_util.h"

using namespace rf;
using rf::test::device;
using rf::test::download;
using rf::test::upload;

TEST(Device, StructLayoutMatchesHost) {
  Kernel k = create_kernel(test::test_program(), "layout_probe");
  Mem out = device().create_buffer(64 * sizeof(cl_uint), CL_MEM_WRITE_ONLY);
  cl_mem o = out.get();
  set_args(k.get(), o);
  test::run_kernel(k.get(), 1);
  auto v = download<cl_uint>(o, 18);
  const size_t expect[] = {
      sizeof(RfBvhNode),     offsetof(RfBvhNode, offset),    offsetof(RfBvhNode, count),
      sizeof(RfTriangle),    offsetof(RfTriangle, e2),       sizeof(RfTriNormals),
      sizeof(RfMaterial),    offsetof(RfMaterial, type),     offsetof(RfMaterial, ior),
      sizeof(RfLight),       offsetof(RfLight, tri),         offsetof(RfLight, cdf),
      sizeof(RfCamera),      offsetof(RfCamera, tan_x),      offsetof(RfCamera, height),
      sizeof(RfBatchParams), offsetof(RfBatchParams, count), offsetof(RfBatchParams, scene_epsilon)};
  for (int i = 0; i < 18; ++i) EXPECT_EQ(v[i], expect[i]) << "field " << i;
}

TEST(Device, SobolMatchesHostBitForBit) {
  std::mt19937_64 rng(1);
  const size_t n = 20000;
  std::vector<cl_ulong> idx(n);
  std::vector<cl_uint> dim(n);
  for (size_t i = 0; i < n; ++i) {
    idx[i] = i < n / 2 ? i : rng();
    dim[i] = static_cast<cl_uint>(rng() % (RF_SOBOL_DIMS + 16));
  }
  Mem bi = upload(idx), bd = upload(dim);
  Mem bo = device().create_buffer(n * sizeof(float), CL_MEM_WRITE_ONLY),
      bb = device().create_buffer(n * 4, CL_MEM_WRITE_ONLY);
  Kernel k = create_kernel(test::test_program(), "sobol_probe");
  cl_mem a = bi.get(), b = bd.get(), c = bo.get(), d = bb.get();
  cl_uint seed = 77;
  set_args(k.get(), a, b, seed, c, d);
  test::run_kernel(k.get(), n);
  auto out = download<float>(c, n);
  auto bits = download<cl_uint>(d, n);
  for (size_t i = 0; i < n; ++i) {
    ASSERT_EQ(out[i], sobol_sample(idx[i], dim[i], seed)) << i;
    ASSERT_EQ(bits[i], sobol_bits(static_cast<uint>(idx[i]), dim[i] % RF_SOBOL_DIMS)) << i;
  }
}

TEST(Device, MortonAndRecordPackingMatchHost) {
  std::vector<cl_uint> xy = {0, 0, 65534, 65534, 65535, 65535, 1, 65534, 12345, 54321, 511, 0};
  const size_t n = xy.size() / 2;
  Mem in = upload(xy);
  Mem mo = device().create_buffer(n * 4, CL_MEM_WRITE_ONLY), ro = device().create_buffer(n * 16, CL_MEM_WRITE_ONLY);
  Kernel k = create_kernel(test::test_program(), "morton_record_probe");
  cl_mem a = in.get(), b = mo.get(), c = ro.get();
  set_args(k.get(), a, b, c);
  test::run_kernel(k.get(), n);
  auto m = download<cl_uint>(b, n);
  auto r = download<float4>(c, n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(m[i], morton_encode(xy[2 * i], xy[2 * i + 1]));
    EXPECT_EQ(record_pixel_x(record_bits(r[i])), xy[2 * i]);
    EXPECT_EQ(record_pixel_y(record_bits(r[i])), xy[2 * i + 1]);
    EXPECT_EQ(r[i].y, 2.0f);
  }
}

TEST(Device, BsdfSamplingMatchesHost) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  const size_t n = 4096;
  std::vector<float4> wo(n), u(n);
  for (size_t i = 0; i < n; ++i) {
    float3 w = sample_cosine_hemisphere(U(rng), U(rng));
    if (i % 3 == 0) w.z = -w.z;
    wo[i] = f3_to_f4(w, 0);
    u[i] = make_float4(U(rng), U(rng), U(rng), 0);
  }
  for (int type : {RF_MAT_DIFFUSE, RF_MAT_MIRROR, RF_MAT_GLASS, RF_MAT_ROUGH_CONDUCTOR}) {
    RfMaterial m{};
    m.type = type;
    m.albedo = make_float4(0.7f, 0.5f, 0.3f, 0);
    m.ior = 1.5f;
    m.alpha = 0.3f;
    m.eta = make_float4(0.2f, 0.9f, 1.1f, 0);
    m.k = make_float4(3.0f, 2.5f, 2.0f, 0);
    Mem bw = upload(wo), bu = upload(u), bo = device().create_buffer(3 * n * 16, CL_MEM_WRITE_ONLY);
    Kernel k = create_kernel(test::test_program(), "bsdf_probe");
    cl_mem a = bw.get(), b = bu.get(), c = bo.get();
    set_args(k.get(), m, a, b, c);
    test::run_kernel(k.get(), n);
    auto out = download<float4>(c, 3 * n);
    for (size_t i = 0; i < n; ++i) {
      RfBsdfSample s = bsdf_sample(m, f4_xyz(wo[i]), u[i].x, u[i].y, u[i].z, RF_RADIANCE);
      // Device math may differ in the last bits (sqrt, sin/cos, FMA contraction).
      ASSERT_NEAR(out[3 * i].x, s.wi.x, 1e-4f) << "type " << type << " item " << i;
      ASSERT_NEAR(out[3 * i].z, s.wi.z, 1e-4f);
      ASSERT_NEAR(out[3 * i].w, s.pdf, 1e-4f * std::max(1.0f, s.pdf));
      ASSERT_NEAR(out[3 * i + 1].x, s.weight.x, 1e-4f);
      ASSERT_EQ(out[3 * i + 1].w, static_cast<float>(s.is_delta));
    }
  }
}

TEST(Device, ClosestHitMatchesHost) {
  CompiledScene cs = compile_scene(builtin_scene("cornell-teapot"));
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  const size_t n = 5000;
  std::vector<float4> rays(2 * n);
  for (size_t i = 0; i < n; ++i) {
    rays[2 * i] = make_float4(0.6f * U(rng), 1.0f + 0.6f * U(rng), 0.6f * U(rng), 0);
    rays[2 * i + 1] = f3_to_f4(f3_normalize(make_float3(U(rng), U(rng), U(rng))), 0);
  }
  Mem nodes = upload(cs.nodes), tris = upload(cs.tris), br = upload(rays);
  Mem bo = device().create_buffer(n * 16, CL_MEM_WRITE_ONLY);
  Kernel k = create_kernel(test::test_program(), "intersect_probe");
  cl_mem a = nodes.get(), b = tris.get(), c = br.get(), d = bo.get();
  set_args(k.get(), a, b, c, d);
  test::run_kernel(k.get(), n);
  auto out = download<float4>(d, n);
  RfSceneView sc{cs.nodes.data(), cs.tris.data(), nullptr, nullptr, nullptr, 0, 0.0f};
  int mismatches = 0;
  for (size_t i = 0; i < n; ++i) {
    RfHit h = scene_intersect(&sc, f4_xyz(rays[2 * i]), f4_xyz(rays[2 * i + 1]));
    int dev_tri = as_int(out[i].w);
    if (dev_tri != h.tri) {
      ++mismatches;  // a grazing ray may pick a neighbouring triangle at equal distance
      continue;
    }
    if (h.tri >= 0) {
      ASSERT_NEAR(out[i].x, h.t, 1e-4f * h.t);
    }
  }
  EXPECT_LE(mismatches, 5);
}
