// Reconstruction filters (rf_filter.h, docs/estimators.md "Filters"): the closed forms of the
// filters' integrals, the camera samples' offsets against their kernel (chi-square), the light
// records' pixel choice against the kernels' weights (chi-square), every pixel's kernel
// integrating to one, and the profile of a sharp edge rendered by PT, LT and IBPT against the
// kernel's integral across it.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "chi2.h"
#include "scene/scene.h"
#include "shared/rf_filter.h"
#include "test_util.h"

using namespace rf;

namespace {

struct FilterCase {
  const char* name;
  FilterDesc desc;
};

std::vector<FilterCase> filters() {
  FilterDesc box, tent, wide_tent, gauss, narrow_gauss;
  tent.type = wide_tent.type = FilterType::Tent;
  tent.radius = 1.0f;
  wide_tent.radius = 1.25f;
  gauss.type = narrow_gauss.type = FilterType::Gaussian;
  gauss.stddev = 0.5f;
  narrow_gauss.stddev = 0.4f;
  return {{"box", box}, {"tent", tent}, {"tent_1.25", wide_tent}, {"gaussian", gauss}, {"gaussian_0.4", narrow_gauss}};
}

RfCamera camera_with(const FilterDesc& f, int width = 16, bool border = false) {
  FilterDesc d = f;
  d.sample_border = border;
  CameraDesc c;
  return make_camera(c, width, 4, d);
}

}  // namespace

// F4: filter_cdf is the integral of filter_eval (midpoint rule on a fine grid).
TEST(Filters, CdfIsTheIntegralOfTheFilter) {
  for (const FilterCase& fc : filters()) {
    RfCamera c = camera_with(fc.desc);
    const float r = c.filter_radius;
    const int n = 20000;
    double acc = 0;
    for (int i = 0; i < n; ++i) {
      double x = -r + (i + 0.5) * 2.0 * r / n;
      acc += filter_eval(&c, static_cast<float>(x)) * 2.0 * r / n;
      if ((i + 1) % 2000 == 0) {
        float xe = static_cast<float>(-r + (i + 1) * 2.0 * r / n);
        EXPECT_NEAR(filter_cdf(&c, xe), acc, 2e-4 * r) << fc.name << " at " << xe;
      }
    }
    EXPECT_EQ(filter_cdf(&c, -r), 0.0f) << fc.name;
  }
}

// F2, F5: offsets drawn for a pixel follow its kernel w / (F(hi) - F(lo)) on its range, for the
// whole support and for ranges cut by the image's edge; a uniform offset (the box filter's)
// is rejected for the others (the negative control).
TEST(Filters, CameraOffsetsFollowTheKernel) {
  const int bins = 40, n = 200000;
  for (const FilterCase& fc : filters()) {
    RfCamera c = camera_with(fc.desc);
    const float r = c.filter_radius;
    const float ranges[3][2] = {{-r, r}, {-0.5f, r}, {-r, 0.8f}};
    for (const auto& rg : ranges) {
      float lo = std::max(-r, rg[0]), hi = std::min(r, rg[1]);
      std::mt19937 rng(7);
      std::uniform_real_distribution<float> U(0.0f, 1.0f);
      std::vector<double> obs(bins, 0.0), expect(bins, 0.0), uniform(bins, 0.0);
      for (int i = 0; i < n; ++i) {
        float x = filter_sample(&c, U(rng), lo, hi);
        ASSERT_GE(x, lo) << fc.name;
        ASSERT_LE(x, hi) << fc.name;
        obs[std::min(bins - 1, static_cast<int>((x - lo) / (hi - lo) * bins))] += 1;
      }
      const double Z = filter_cdf(&c, hi) - filter_cdf(&c, lo);
      for (int b = 0; b < bins; ++b) {
        float a = lo + (hi - lo) * b / bins, e = lo + (hi - lo) * (b + 1) / bins;
        expect[b] = n * (filter_cdf(&c, e) - filter_cdf(&c, a)) / Z;
        uniform[b] = static_cast<double>(n) / bins;
      }
      test::Chi2Result res = test::chi2_counts(obs, expect);
      EXPECT_TRUE(res.passed) << fc.name << " on [" << lo << ", " << hi << "]: " << res.message;
      if (c.filter != RF_FILTER_BOX) {
        EXPECT_FALSE(test::chi2_counts(obs, uniform).passed) << fc.name << ": a uniform offset would pass too";
      }
    }
  }
}

// F3: a light record at film coordinate f picks pixel q with probability g_q / S and carries
// S, so that pixel q receives g_q = w(f - c_q) / Z_q in expectation; and every pixel's kernel
// integrates to one over the film positions it is sampled at (with and without sample_border).
TEST(Filters, LightRecordsChoosePixelsByTheKernels) {
  const int width = 16, n = 200000;
  for (const FilterCase& fc : filters())
    for (bool border : {false, true}) {
      RfCamera c = camera_with(fc.desc, width, border);
      for (float f : {0.1f, 0.7f, 5.3f, 8.01f, 15.95f}) {  // (box: not on a pixel boundary)
        std::vector<double> g(width, 0.0);
        double S = 0;
        for (int q = 0; q < width; ++q) {
          float2 rg = filter_range(&c, q, width);
          double Z = filter_cdf(&c, rg.y) - filter_cdf(&c, rg.x);
          g[q] = Z > 0 ? filter_eval(&c, f - (q + 0.5f)) / Z : 0.0;
          S += g[q];
        }
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> U(0.0f, 1.0f);
        std::vector<double> obs(width, 0.0), expect(width, 0.0);
        float weight = 1.0f;
        for (int i = 0; i < n; ++i) {
          float u = U(rng), wgt = 1.0f;
          int q = filter_choose_pixel(&c, f, width, &u, &wgt);
          ASSERT_GE(q, 0) << fc.name << " f " << f;
          ASSERT_GE(u, 0.0f);
          ASSERT_LT(u, 1.0f);  // rescaled for the other axis
          obs[q] += 1;
          weight = wgt;
        }
        EXPECT_NEAR(weight, S, 1e-4 * S) << fc.name << " f " << f;
        for (int q = 0; q < width; ++q) expect[q] = n * g[q] / S;
        int reachable = 0;
        for (double gq : g) reachable += gq > 0;
        if (reachable == 1) {  // at the image's edge a narrow kernel has one pixel: all go there
          for (int q = 0; q < width; ++q) EXPECT_EQ(obs[q] > 0, g[q] > 0) << fc.name << " f " << f;
        } else {
          test::Chi2Result res = test::chi2_counts(obs, expect);
          EXPECT_TRUE(res.passed) << fc.name << " border " << border << " f " << f << ": " << res.message;
        }
      }
      // The kernel of pixel q, w(x - c_q) / Z_q, integrates to one over the positions sampled.
      for (int q : {0, 1, 7, width - 1}) {
        float2 rg = filter_range(&c, q, width);
        double Z = filter_cdf(&c, rg.y) - filter_cdf(&c, rg.x), acc = 0;
        const int m = 20000;
        for (int i = 0; i < m; ++i) {
          double x = rg.x + (i + 0.5) * (rg.y - rg.x) / m;
          acc += filter_eval(&c, static_cast<float>(x)) / Z * (rg.y - rg.x) / m;
        }
        EXPECT_NEAR(acc, 1.0, 2e-3) << fc.name << " pixel " << q << " border " << border;
      }
    }
}

namespace {

// A camera looking down -z at an emitter of radiance 1 that covers the view left of the film
// column x_edge (and beyond the image's left edge by more than any filter's reach).
Scene edge_scene(float x_edge, int width, int height, const FilterDesc& f) {
  Scene s;
  s.name = "edge";
  s.camera.eye = {0, 0, 0};
  s.camera.target = {0, 0, -1};
  s.camera.up = {0, 1, 0};
  s.camera.fov_degrees = 60.0f;
  s.camera.fov_axis = "x";
  s.filter = f;
  const float tx = std::tan(30.0f * RF_PI / 180.0f), ty = tx * height / width;
  const float xe = (2.0f * x_edge / width - 1.0f) * tx;
  MaterialDesc black;
  black.albedo = {0, 0, 0};
  s.materials = {black};
  Mesh m;
  m.positions = {{-3 * tx, -3 * ty, -1}, {xe, -3 * ty, -1}, {xe, 3 * ty, -1}, {-3 * tx, 3 * ty, -1}};
  m.indices = {0, 1, 2, 0, 2, 3};  // facing +z, toward the camera
  m.emission = {1, 1, 1};
  s.meshes = {m};
  return s;
}

// The expected value of pixel i: the kernel's mass left of the edge.
double edge_value(const RfCamera& c, int i, int width, float x_edge) {
  float2 rg = filter_range(&c, i, width);
  double F0 = filter_cdf(&c, rg.x), F1 = filter_cdf(&c, rg.y);
  float x = std::min(std::max(x_edge - (i + 0.5f), rg.x), rg.y);
  return (filter_cdf(&c, x) - F0) / (F1 - F0);
}

}  // namespace

// A sharp edge seen through each filter: PT, LT and IBPT give every pixel the kernel's mass
// on the bright side (within 5 standard errors of 8 seeds, plus 0.002), which the box filter's
// profile misses (the negative control). Pixels at the image's left edge see only the emitter,
// so their truncated kernels must still integrate to one: value 1.
TEST(Filters, SharpEdgeProfileIsTheKernelsMass) {
  const int width = 24, height = 2, spp = 4096, seeds = 8;
  const float x_edge = 11.02f;  // near a pixel boundary, where the filters differ most from a box
  FilterDesc box;
  RfCamera box_cam = make_camera(CameraDesc{}, width, height, box);
  for (const FilterCase& fc : filters())
    for (bool border : {false, true}) {
      if ((fc.desc.type == FilterType::Box && border) || fc.name == std::string("tent") ||
          fc.name == std::string("gaussian_0.4"))
        continue;  // (their samplers are checked above; the profile needs only one of each kind)
      FilterDesc f = fc.desc;
      f.sample_border = border;
      Scene scene = edge_scene(x_edge, width, height, f);
      RfCamera cam = make_camera(scene.camera, width, height, f);
      for (const char* integ : {"pt", "lt", "ibpt"}) {
        std::vector<std::vector<double>> runs(width);
        for (int s = 0; s < seeds; ++s) {
          RenderSettings rs;
          rs.integrator = &integrator_named(integ);
          rs.samples = static_cast<uint64_t>(width) * height * spp;
          rs.max_depth = 2;
          rs.seed = 100 + s;
          auto r = test::render_scene(scene, width, height, rs);
          for (int x = 0; x < width; ++x) {
            double v = 0;
            for (int y = 0; y < height; ++y) v += r.film->value(x, y).y / height;
            runs[x].push_back(v);
          }
        }
        // Standard errors from the seeds; a pixel's is at least the median of the row's (a few
        // seeds can agree by chance).
        std::vector<double> means(width), ses(width);
        for (int x = 0; x < width; ++x) {
          double mean = 0, var = 0;
          for (double v : runs[x]) mean += v / seeds;
          for (double v : runs[x]) var += (v - mean) * (v - mean) / (seeds - 1);
          means[x] = mean;
          ses[x] = std::sqrt(var / seeds);
        }
        std::vector<double> sorted = ses;
        std::sort(sorted.begin(), sorted.end());
        const double se_floor = sorted[width / 2];
        double worst_vs_box = 0;
        for (int x = 0; x < width; ++x) {
          double mean = means[x], se = std::max(ses[x], se_floor), expect = edge_value(cam, x, width, x_edge);
          EXPECT_NEAR(mean, expect, 5 * se + 2e-3) << fc.name << " border " << border << " " << integ << " pixel " << x;
          worst_vs_box =
              std::max(worst_vs_box, std::fabs(mean - edge_value(box_cam, x, width, x_edge)) - 5 * se - 2e-3);
        }
        if (f.type != FilterType::Box) {
          EXPECT_GT(worst_vs_box, 0.01) << fc.name << " " << integ << ": looks like a box";
        }
      }
    }
}
