// Device parity: the shared functions give the same results on the OpenCL device as on the
// host, and the boundary structs have the same layout on both sides.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "scene/builtin.h"
#include "scene/mitsuba_xml.h"
#include "shared/rf_bsdf.h"
#include "shared/rf_bump.h"
#include "shared/rf_bvh.h"
#include "shared/rf_morton.h"
#include "shared/rf_record.h"
#include "shared/rf_sobol.h"
#include "shared/rf_texture.h"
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
  auto v = download<cl_uint>(o, 42);
  const size_t expect[] = {sizeof(RfBvhNode),
                           offsetof(RfBvhNode, offset),
                           offsetof(RfBvhNode, count),
                           sizeof(RfTriangle),
                           offsetof(RfTriangle, e2),
                           sizeof(RfTriNormals),
                           sizeof(RfMaterial),
                           offsetof(RfMaterial, type),
                           offsetof(RfMaterial, ior),
                           sizeof(RfLight),
                           offsetof(RfLight, tri),
                           offsetof(RfLight, cdf),
                           sizeof(RfCamera),
                           offsetof(RfCamera, tan_x),
                           offsetof(RfCamera, height),
                           sizeof(RfBatchParams),
                           offsetof(RfBatchParams, count),
                           offsetof(RfBatchParams, scene_epsilon),
                           offsetof(RfMaterial, texture),
                           offsetof(RfMaterial, nonlinear),
                           offsetof(RfLight, env_height),
                           sizeof(RfTexture),
                           offsetof(RfTexture, bilinear),
                           sizeof(RfTriUV),
                           offsetof(RfBatchParams, env_light),
                           offsetof(RfMaterial, opacity_texture),
                           offsetof(RfCamera, sample_border),
                           offsetof(RfBatchParams, bounce),
                           sizeof(RfChainParams),
                           offsetof(RfChainParams, chains),
                           offsetof(RfChainParams, b),
                           offsetof(RfChainParams, large_density),
                           offsetof(RfMaterial, lobes2),
                           offsetof(RfMaterial, lobe_textures),
                           offsetof(RfMaterial, map),
                           offsetof(RfMaterial, map_texture),
                           offsetof(RfMaterial, blend_texture),
                           offsetof(RfMaterial, blend_weight),
                           offsetof(RfCamera, shift_x),
                           offsetof(RfLight, type),
                           sizeof(RfLightPath),
                           offsetof(RfLightPath, light_flags)};
  static_assert(sizeof(expect) / sizeof(expect[0]) == 42);
  for (size_t i = 0; i < 42; ++i) EXPECT_EQ(v[i], expect[i]) << "field " << i;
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
  for (int type :
       {RF_MAT_DIFFUSE, RF_MAT_MIRROR, RF_MAT_GLASS, RF_MAT_ROUGH_CONDUCTOR, RF_MAT_ROUGH_DIELECTRIC,
        RF_MAT_THIN_DIELECTRIC, RF_MAT_PLASTIC, RF_MAT_ROUGH_PLASTIC, RF_MAT_PRINCIPLED, RF_MAT_PRINCIPLED_THIN}) {
    for (int dist : {RF_DIST_GGX, RF_DIST_BECKMANN}) {
      MaterialDesc md;
      md.type = type;
      md.albedo = {0.7f, 0.5f, 0.3f};
      md.ior = 1.5f;
      md.alpha_u = 0.3f;
      md.alpha_v = type == RF_MAT_ROUGH_PLASTIC ? 0.3f : 0.15f;
      md.distribution = dist;
      md.eta = {0.2f, 0.9f, 1.1f};
      md.k = {3.0f, 2.5f, 2.0f};
      if (type == RF_MAT_PRINCIPLED || type == RF_MAT_PRINCIPLED_THIN) {  // every lobe on
        MaterialDesc::Principled& p = md.principled;
        p.roughness = 0.4f, p.anisotropic = 0.5f, p.metallic = 0.3f, p.spec_trans = 0.5f, p.spec_tint = 0.3f;
        p.sheen = 0.5f, p.sheen_tint = 0.5f, p.clearcoat = 0.5f, p.clearcoat_gloss = 0.5f, p.flatness = 0.5f;
        p.diff_trans = 0.8f;
        const float2 a = principled_alphas(p.roughness, p.anisotropic);
        md.alpha_u = a.x, md.alpha_v = a.y, md.distribution = RF_DIST_GGX;
        if (type == RF_MAT_PRINCIPLED_THIN) md.two_sided = true;
      }
      Scene sc;
      sc.materials = {md};
      CompiledScene cs = test::compile_with_one_triangle(sc);
      RfMaterial m = cs.materials[0];
      Mem bd = upload(cs.data), bw = upload(wo), bu = upload(u),
          bo = device().create_buffer(3 * n * 16, CL_MEM_WRITE_ONLY);
      Kernel k = create_kernel(test::test_program(), "bsdf_probe");
      cl_mem a = bw.get(), b = bu.get(), c = bo.get(), d = bd.get();
      set_args(k.get(), m, d, a, b, c);
      test::run_kernel(k.get(), n);
      auto out = download<float4>(c, 3 * n);
      for (size_t i = 0; i < n; ++i) {
        RfBsdfSample s = bsdf_sample(&m, cs.data.data(), f4_xyz(wo[i]), u[i].x, u[i].y, u[i].z, RF_RADIANCE);
        // Device math may differ in the last bits (sqrt, exp, sin/cos, FMA contraction).
        ASSERT_NEAR(out[3 * i].x, s.wi.x, 1e-3f) << "type " << type << " dist " << dist << " item " << i;
        ASSERT_NEAR(out[3 * i].z, s.wi.z, 1e-3f);
        ASSERT_NEAR(out[3 * i].w, s.pdf, 2e-3f * std::max(1.0f, s.pdf)) << "type " << type << " item " << i;
        ASSERT_NEAR(out[3 * i + 1].x, s.weight.x, 2e-3f * std::max(1.0f, s.weight.x)) << "type " << type;
        ASSERT_EQ(out[3 * i + 1].w, static_cast<float>(s.is_delta));
      }
    }
  }
}

// The maps of tests/data/maps/maps.xml (rf_bump.h) on the device against the host: the frame
// for a camera-side direction, its factor, the light side's sample and mixture pdf, and the
// heights' gradient, at random surface points.
TEST(Device, MapsMatchHost) {
  CompiledScene cs = compile_scene(load_mitsuba_xml(std::string(RF_SOURCE_DIR) + "/tests/data/maps/maps.xml"));
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  auto dir = [&]() { return sample_uniform_sphere(U(rng), U(rng)); };
  const size_t n = 256;
  Mem bt = upload(cs.textures), bd = upload(cs.data);
  Kernel k = create_kernel(test::test_program(), "map_probe");
  int compared = 0, light_samples = 0;
  for (const RfMaterial& m : cs.materials) {
    std::vector<float4> in(6 * n);
    for (size_t i = 0; i < n; ++i) {
      const float3 ng = dir(), ns = f3_normalize(ng + dir() * 0.3f);
      const float3 t = f3_normalize(cross(ng, dir())), b = f3_normalize(cross(ng, t));
      const bool back = i % 3 == 2 && (m.flags & RF_BSDF_TWO_SIDED);
      float3 w = dir();
      if ((dot(w, ng) < 0.0f) != back) w = -w;
      in[6 * i + 0] = f3_to_f4(ng, back ? 1.0f : 0.0f);
      in[6 * i + 1] = f3_to_f4(ns, 1.5f * U(rng));
      in[6 * i + 2] = f3_to_f4(t * (0.5f + U(rng)), 1.5f * U(rng));
      in[6 * i + 3] = f3_to_f4((b + t * (U(rng) - 0.5f)) * (0.5f + U(rng)), 0.0f);
      in[6 * i + 4] = f3_to_f4(w, 0.0f);
      in[6 * i + 5] = make_float4(U(rng), U(rng), U(rng), 0.0f);
    }
    Mem bi = upload(in), bo = device().create_buffer(4 * n * 16, CL_MEM_WRITE_ONLY);
    cl_mem a = bt.get(), d = bd.get(), ii = bi.get(), o = bo.get();
    set_args(k.get(), m, a, d, ii, o);
    test::run_kernel(k.get(), n);
    auto out = download<float4>(o, 4 * n);
    for (size_t i = 0; i < n; ++i) {
      const float4* v = &in[6 * i];
      RfFrame u;
      u.n = f4_xyz(v[1]);
      u.s = f3_normalize(f4_xyz(v[2]) - u.n * dot(u.n, f4_xyz(v[2])));
      u.t = cross(u.n, u.s);
      const float2 uv = make_float2(v[1].w, v[2].w);
      const RfMap mp = map_at(cs.textures.data(), cs.data.data(), &m, uv, u, f4_xyz(v[2]), f4_xyz(v[3]), f4_xyz(v[0]),
                              v[0].w != 0.0f, (m.flags & RF_BSDF_ORIENTED) != 0u);
      const float3 w = f4_xyz(v[4]);
      const RfShading sh = map_shading_for(mp, w);
      const RfMapSample ms = map_light_sample(&m, cs.data.data(), mp, w, v[5].x, v[5].y, v[5].z);
      const float2 g = m.map == RF_MAP_BUMP ? texture_grad1(cs.textures.data(), cs.data.data(), m.map_texture, uv)
                                            : make_float2(0.0f, 0.0f);
      const float4* r = &out[4 * i];
      ASSERT_NEAR(r[0].x, sh.f.n.x, 1e-4f) << "item " << i;
      ASSERT_NEAR(r[0].z, sh.f.n.z, 1e-4f) << "item " << i;
      ASSERT_NEAR(r[0].w, shading_factor(sh, u.n), 1e-4f) << "item " << i;
      ASSERT_NEAR(r[3].x, g.x, 1e-3f * std::max(1.0f, std::fabs(g.x))) << "item " << i;
      ASSERT_NEAR(r[3].y, g.y, 1e-3f * std::max(1.0f, std::fabs(g.y))) << "item " << i;
      // a sample near a form boundary may fall into the other form on the device
      if (r[3].z == static_cast<float>(ms.at.state) && ms.bs.pdf > 0.0f) {
        ASSERT_NEAR(r[1].x, ms.bs.wi.x, 2e-3f) << "item " << i;
        ASSERT_NEAR(r[1].z, ms.bs.wi.z, 2e-3f) << "item " << i;
        ASSERT_NEAR(r[1].w, ms.bs.pdf, 5e-3f * std::max(1.0f, ms.bs.pdf)) << "item " << i;
        ASSERT_NEAR(r[2].y, ms.bs.weight.y, 5e-3f * std::max(1.0f, ms.bs.weight.y)) << "item " << i;
        const float lp = map_light_pdf(&m, cs.data.data(), mp, w, ms.bs.wi);
        ASSERT_NEAR(r[2].w, lp, 5e-3f * std::max(1.0f, lp)) << "item " << i;
        ++light_samples;
      }
      ++compared;
    }
  }
  EXPECT_EQ(compared, static_cast<int>(34 * n));
  EXPECT_GT(light_samples, 34 * static_cast<int>(n) / 2);
}

TEST(Device, TexturesAndEnvironmentMatchHost) {
  Scene sc;
  TextureDesc bmp;
  bmp.width = 5;
  bmp.height = 4;
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  for (int i = 0; i < 5 * 4 * 3; ++i) bmp.texels.push_back(U(rng) * 3.0f);
  sc.textures = {bmp};
  sc.textures[0].wrap = RF_WRAP_MIRROR;
  sc.textures.push_back(bmp);  // the environment map
  sc.environment.present = true;
  sc.environment.texture = 1;
  sc.environment.radiance = {2, 2, 2};
  const float c = std::cos(0.4f), s = std::sin(0.4f);
  const float rot[9] = {c, 0, s, 0, 1, 0, -s, 0, c};
  std::copy(rot, rot + 9, sc.environment.to_local);
  MaterialDesc md;
  md.texture = 0;
  sc.materials = {md};
  CompiledScene cs = test::compile_with_one_triangle(sc);
  ASSERT_GE(cs.env_light, 0);
  const size_t n = 2000;
  std::vector<float4> in(n);
  for (size_t i = 0; i < n; ++i) {
    float3 d = sample_uniform_sphere(U(rng), U(rng));
    in[i] = make_float4(d.x * 2.5f, d.y * 2.5f, d.z, 0.0f);  // uv spans outside [0, 1]: wrapping
    float l = std::sqrt(in[i].x * in[i].x + in[i].y * in[i].y + in[i].z * in[i].z);
    if (i % 2) in[i] = make_float4(d.x, d.y, d.z, 0.0f);
    (void)l;
  }
  Mem bt = upload(cs.textures), bd = upload(cs.data), bl = upload(cs.lights), bi = upload(in);
  Mem bo = device().create_buffer(2 * n * 16, CL_MEM_WRITE_ONLY);
  Kernel k = create_kernel(test::test_program(), "texture_probe");
  cl_mem a = bt.get(), b = bd.get(), l = bl.get(), ii = bi.get(), o = bo.get();
  cl_int tex = 0, env = cs.env_light;
  set_args(k.get(), a, b, l, tex, env, ii, o);
  test::run_kernel(k.get(), n);
  auto out = download<float4>(o, 2 * n);
  for (size_t i = 0; i < n; ++i) {
    float3 t = texture_eval(cs.textures.data(), cs.data.data(), 0, make_float2(in[i].x, in[i].y));
    ASSERT_NEAR(out[2 * i].x, t.x, 1e-4f) << i;
    ASSERT_NEAR(out[2 * i].z, t.z, 1e-4f) << i;
    if (i % 2) {
      float3 d = f4_xyz(in[i]);
      float3 e = env_radiance(cs.textures.data(), cs.data.data(), cs.lights[env], d);
      float p = env_pdf(cs.data.data(), cs.lights[env], d);
      ASSERT_NEAR(out[2 * i + 1].y, e.y, 1e-3f * std::max(1.0f, e.y)) << i;
      ASSERT_NEAR(out[2 * i].w, p, 1e-3f * std::max(1.0f, p)) << i;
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
  RfSceneView sc{};
  sc.nodes = cs.nodes.data();
  sc.tris = cs.tris.data();
  sc.env_light = -1;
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

// A damaged kernel-cache entry (a copy cut short, a flipped byte, a directory in its place) is
// rebuilt from source, never handed to the OpenCL implementation: PoCL aborted on such files.
TEST(Device, DamagedKernelCacheEntriesAreRebuilt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("rayfilm-cache-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const char* old = std::getenv("RAYFILM_CACHE_DIR");
  const std::string saved = old ? old : "";
  setenv("RAYFILM_CACHE_DIR", dir.c_str(), 1);
  auto build = [&] {
    ProgramStats st;
    Program p = build_program(device(), "rf_sort.cl", "", &st);
    create_kernel(p.get(), "camera_sample_keys");  // the program works
    return st.from_cache;
  };
  auto entry = [&] {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
    return files.size() == 1 ? files[0] : fs::path();
  };
  EXPECT_FALSE(build());
  const fs::path f = entry();
  ASSERT_FALSE(f.empty());
  EXPECT_TRUE(build());
  const auto size = fs::file_size(f);
  fs::resize_file(f, size - 1);  // cut by one byte
  EXPECT_FALSE(build());
  EXPECT_EQ(fs::file_size(f), size);  // written again, whole
  EXPECT_TRUE(build());
  {
    std::fstream io(f, std::ios::in | std::ios::out | std::ios::binary);
    io.seekp(static_cast<std::streamoff>(size / 2));
    char c = 0;
    io.read(&c, 1);
    io.seekp(static_cast<std::streamoff>(size / 2));
    c = static_cast<char>(c ^ 0x20);
    io.write(&c, 1);
  }
  EXPECT_FALSE(build());
  EXPECT_TRUE(build());
  fs::remove(f);
  fs::create_directory(f);  // a directory where the entry should be
  EXPECT_FALSE(build());
  EXPECT_FALSE(build());  // it cannot be replaced: built from source each time, no error
  if (old)
    setenv("RAYFILM_CACHE_DIR", saved.c_str(), 1);
  else
    unsetenv("RAYFILM_CACHE_DIR");
  fs::remove_all(dir);
}
