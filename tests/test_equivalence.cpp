// test_equivalence.cpp: the two devices give the same image for the same samples. For every
// parity scene and every integrator that scene is compared with Mitsuba for, a small render on
// the native device and on the OpenCL device (PoCL in CI) with the same seed and sample count:
// the same sample sequence through the same shared physics. Together with parity on one device
// (test_scene_files.cpp) this proves the other device as a statistical comparison would, in
// seconds, and it catches what a statistical comparison cannot: a difference of one sample.
//
// Not bit for bit: the two compile the shared code with different compilers (PoCL's LLVM for
// OpenCL C, the host's clang with -march=native), which contract multiply-adds and evaluate
// sin, cos, exp and pow differently in the last bits, and the native device traces with Embree,
// whose hit distances differ from rayfilm's BVH in the last bits (Native.EmbreeHitsMatchTheBvh).
// A pixel is then equal to within kPixelTolerance (relative), unless one of its paths took
// another turn at a grazing hit, which is rare: at least kSamePixels of the lit pixels (either
// image above zero) are equal, and the image means within kMeanTolerance. Measured (AVX-512,
// 2026-12-25): every lit pixel equal in 65 of the 76 cases, the fewest 96.5 % (real/studio, pt),
// means within 1.3e-4. A Markov chain would amplify such a turn (its later
// states differ), and yet the Metropolis integrators' images were equal in every pixel too;
// their bootstraps' normalizations are compared as well. The negative control: another seed
// on one device must fail the pixel criterion (it left at most 12 % of the lit pixels equal).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "scene/mitsuba_xml.h"
#include "test_util.h"

namespace rf {
namespace {

constexpr int kSize = 24, kSpp = 16;      // small: equivalence needs no convergence
constexpr float kPixelTolerance = 1e-3f;  // relative, of a pixel's channel mean
constexpr double kSamePixels = 0.93;      // fraction of the lit pixels within it
constexpr double kMeanTolerance = 1e-3;   // relative, of the image means

struct Comparison {
  double same = 0;  // fraction of the lit pixels within kPixelTolerance
  double mean_a = 0, mean_b = 0;
};

Comparison compare(const MemoryFilm& a, const MemoryFilm& b) {
  Comparison c;
  int same = 0, lit = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const float3 p = a.value(x, y), q = b.value(x, y);
      const float ma = (p.x + p.y + p.z) / 3, mb = (q.x + q.y + q.z) / 3;
      if (ma == 0 && mb == 0) continue;  // black in both: equal in any image, no evidence
      ++lit;
      same += std::fabs(ma - mb) <= kPixelTolerance * std::max(std::fabs(ma), 1e-3f);
    }
  c.same = lit > 0 ? static_cast<double>(same) / lit : 0.0;
  c.mean_a = test::mean_value(a);
  c.mean_b = test::mean_value(b);
  return c;
}

struct Case {
  const char* scene;
  std::vector<const char*> integrators;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scene; }
class SameSamples : public ::testing::TestWithParam<Case> {};

TEST_P(SameSamples, GiveTheSameImageOnBothDevices) {
  const Case& c = GetParam();
  const Scene scene = load_mitsuba_xml(std::string(RF_SOURCE_DIR) + "/tests/scenes/" + c.scene + ".xml");
  for (const char* integ : c.integrators) {
    SCOPED_TRACE(integ);
    RenderSettings rs;
    rs.integrator = &integrator_named(integ);
    rs.samples = static_cast<uint64_t>(kSize) * kSize * kSpp;
    rs.max_depth = scene.hints.max_depth;
    rs.rr_depth = scene.hints.rr_depth;
    rs.hide_emitters = scene.hints.hide_emitters;
    if (test::is_chain(integ)) rs.chains = 64;
    rs.seed = 7;
    const auto cl = test::render_scene(scene, kSize, kSize, rs, test::On::OpenCL);
    const auto native = test::render_scene(scene, kSize, kSize, rs, test::On::Native);
    rs.seed = 8;
    const auto other = test::render_scene(scene, kSize, kSize, rs, test::On::Native);
    const Comparison same = compare(*cl.film, *native.film), control = compare(*cl.film, *other.film);
    ASSERT_GT(same.mean_a, 0) << "a black image proves nothing";
    const double mean_diff = std::fabs(same.mean_a - same.mean_b) / same.mean_a;
    const double control_diff = std::fabs(control.mean_a - control.mean_b) / control.mean_a;
    RecordProperty(std::string("same_") + integ, std::to_string(same.same));
    RecordProperty(std::string("mean_diff_") + integ, std::to_string(mean_diff));
    std::printf("equivalence %s %s: %.4f of pixels equal (control %.4f), means differ by %.2e (control %.2e)\n",
                c.scene, integ, same.same, control.same, mean_diff, control_diff);
    EXPECT_GE(same.same, kSamePixels);
    EXPECT_LT(mean_diff, kMeanTolerance);
    EXPECT_LT(control.same, kSamePixels) << "the control: another seed must not pass";
    if (test::is_chain(integ))
      EXPECT_NEAR(cl.stats.chains.b, native.stats.chains.b, 1e-4 * cl.stats.chains.b)
          << "the bootstraps' normalization";
  }
}

// The parity scenes (test_scene_files.cpp) with the integrators each is compared with Mitsuba
// for, and the Metropolis integrators on the ParityMlt scenes.
INSTANTIATE_TEST_SUITE_P(
    Devices, SameSamples,
    ::testing::Values(
        Case{"cbox", {"pt", "ibpt", "pssmlt", "mmlt"}}, Case{"mirror", {"pt", "ibpt"}},
        Case{"meshes", {"pt", "lt", "ibpt", "pssmlt", "mmlt"}}, Case{"rough", {"pt", "lt", "ibpt", "pssmlt", "mmlt"}},
        Case{"point", {"pt", "lt", "ibpt"}}, Case{"spot", {"pt", "lt", "ibpt"}}, Case{"sun", {"pt", "lt", "ibpt"}},
        Case{"dof", {"pt", "lt", "ibpt"}}, Case{"teapot", {"pt", "lt", "ibpt"}}, Case{"glass", {"pt", "ibpt"}},
        Case{"plastic", {"pt", "ibpt"}}, Case{"textured", {"pt", "lt", "ibpt", "pssmlt", "mmlt"}},
        Case{"envlit", {"pt", "lt", "ibpt"}}, Case{"principled", {"pt", "ibpt"}}, Case{"bumped", {"pt", "lt", "ibpt"}},
        Case{"blended", {"pt", "ibpt"}}, Case{"thin", {"pt", "lt", "ibpt"}}, Case{"framed", {"pt", "lt", "ibpt"}},
        Case{"real/studio", {"pt", "lt", "ibpt"}}, Case{"real/filter_tent", {"pt", "lt", "ibpt"}},
        Case{"real/filter_gaussian", {"pt", "lt", "ibpt"}}, Case{"real/masked", {"pt", "ibpt"}},
        Case{"real/clipped", {"pt", "lt", "ibpt"}}, Case{"real/sky", {"pt", "ibpt"}},
        Case{"door", {"pt", "ibpt", "pssmlt", "mmlt"}}),
    [](const ::testing::TestParamInfo<Case>& i) {
      std::string n = i.param.scene;
      for (char& ch : n)
        if (ch == '/') ch = '_';
      return n;
    });

}  // namespace
}  // namespace rf
