// sensors.cpp: <sensor> (perspective, thinlens) with its <film>, <rfilter> and <sampler>,
// and <integrator>.
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "scene/mitsuba/builder.h"
#include "shared/rf_math.h"
#include "shared/rf_record.h"

namespace rf::mitsuba {
namespace {

// A crop window's film may be larger than an image (RF_MAX_IMAGE_DIM, the record format's
// 16-bit coordinates): only the window is rendered.
constexpr int kMaxCroppedFilm = 1 << 24;
// A principal point this far off the film (in film widths) leaves the image nearly parallel
// to the view plane; beyond it, float precision of the camera's window is gone.
constexpr float kMaxPrincipalOffset = 100.0f;

// Mitsuba's parse_fov(): `fov` along `fov_axis`, or a 35 mm camera of `focal_length`
// (default 50mm) measured on the diagonal.
void field_of_view(Object& s, CameraDesc& c) {
  if (s.has("fov") && s.has("focal_length")) s.fail("give fov or focal_length, not both");
  if (s.has("fov")) {
    c.fov_degrees = s.get_float("fov", 0.0f);
    c.fov_axis = s.get_string("fov_axis", "x");
    for (char& ch : c.fov_axis) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    static const std::set<std::string> axes = {"x", "y", "diagonal", "smaller", "larger"};
    if (!axes.count(c.fov_axis)) s.fail("fov_axis '" + c.fov_axis + "' is not x, y, diagonal, smaller or larger");
  } else {
    if (s.has("fov_axis")) s.get_string("fov_axis", "");  // Mitsuba ignores it without fov
    std::string f = s.get_string("focal_length", "50mm");
    std::string num = f.size() > 2 && f.compare(f.size() - 2, 2, "mm") == 0 ? f.substr(0, f.size() - 2) : f;
    char* end = nullptr;
    double mm = std::strtod(num.c_str(), &end);
    if (num.empty() || *end || !(mm > 0)) s.fail("focal_length '" + f + "' is not of the form <x>mm");
    c.fov_degrees =
        static_cast<float>(2.0 * std::atan(std::sqrt(36.0 * 36.0 + 24.0 * 24.0) / (2.0 * mm)) * 180.0 / M_PI);
    c.fov_axis = "diagonal";
  }
  if (!(c.fov_degrees > 0 && c.fov_degrees < 180)) s.fail("fov must be between 0 and 180 degrees");
}

void parse_film(Builder& b, Object& f) {
  if (f.type != "hdrfilm") f.fail("unsupported film (supported: hdrfilm)");
  f.check_children({"rfilter"});
  Scene& sc = b.scene();
  int w = f.get_int("width", 768), h = f.get_int("height", 576);
  if (f.has("crop_offset_x") || f.has("crop_offset_y") || f.has("crop_width") || f.has("crop_height")) {
    // A crop window: the image is that part of the film (docs/estimators.md, "Camera window").
    if (w < 1 || h < 1 || w > kMaxCroppedFilm || h > kMaxCroppedFilm)
      f.fail("width and height must be between 1 and " + std::to_string(kMaxCroppedFilm));
    int ox = f.get_int("crop_offset_x", 0), oy = f.get_int("crop_offset_y", 0);
    int cw = f.get_int("crop_width", w), ch = f.get_int("crop_height", h);  // Mitsuba's defaults
    if (ox < 0 || oy < 0 || cw < 1 || ch < 1 || ox > w - cw || oy > h - ch)
      f.fail("the crop window " + std::to_string(cw) + "x" + std::to_string(ch) + " at (" + std::to_string(ox) + ", " +
             std::to_string(oy) + ") does not lie inside the " + std::to_string(w) + "x" + std::to_string(h) + " film");
    if (cw > RF_MAX_IMAGE_DIM || ch > RF_MAX_IMAGE_DIM)
      f.fail("crop_width and crop_height must be at most " + std::to_string(RF_MAX_IMAGE_DIM));
    CameraDesc& c = sc.camera;
    c.film_width = w;
    c.film_height = h;
    c.crop_x = ox;
    c.crop_y = oy;
    c.crop_width = cw;
    c.crop_height = ch;
    sc.default_width = cw;
    sc.default_height = ch;
  } else {
    if (w < 1 || h < 1 || w > 65535 || h > 65535) f.fail("width and height must be between 1 and 65535");
    sc.default_width = w;
    sc.default_height = h;
  }
  static const std::set<std::string> formats = {"rgb", "rgba", "luminance", "luminance_alpha", "xyz", "xyza"};
  std::string pf = f.get_string("pixel_format", "rgb");
  if (!formats.count(pf)) f.fail("pixel_format '" + pf + "' is not supported (rgb, rgba, luminance, xyz)");
  // The output's channels and encoding are chosen by -o; these change nothing rendered.
  f.accept({"component_format", "file_format", "compensate", "banner", "high_quality_edges"});
  sc.filter.sample_border = f.get_bool("sample_border", false);
  // Mitsuba's default reconstruction filter is a gaussian of standard deviation 0.5.
  sc.filter.type = FilterType::Gaussian;
  sc.filter.stddev = 0.5f;
  sc.filter.radius = 2.0f;
  const auto filters = f.children_of("rfilter");
  if (filters.size() > 1) filters[1]->fail("a second <rfilter> in this film (a film has one)");
  for (auto& r : filters) {
    r->check_children({});
    if (r->type == "box") {
      sc.filter.type = FilterType::Box;
      sc.filter.radius = 0.5f;
    } else if (r->type == "tent") {
      sc.filter.type = FilterType::Tent;
      sc.filter.radius = r->get_float("radius", 1.0f);
      if (!(sc.filter.radius > 0.0f && sc.filter.radius <= 16.0f)) r->fail("radius must be in (0, 16] pixels");
    } else if (r->type == "gaussian") {
      sc.filter.type = FilterType::Gaussian;
      sc.filter.stddev = r->get_float("stddev", 0.5f);
      if (!(sc.filter.stddev > 0.0f && sc.filter.stddev <= 4.0f)) r->fail("stddev must be in (0, 4] pixels");
      sc.filter.radius = 4.0f * sc.filter.stddev;  // Mitsuba cuts it off there
    } else {
      r->fail("unsupported reconstruction filter (supported: box, tent, gaussian)");
    }
    r->check_used();
  }
  f.check_used();
}

void parse_sampler(Builder& b, Object& s) {
  static const std::set<std::string> types = {"independent", "stratified", "multijitter",
                                              "orthogonal",  "ldsampler",  "low_discrepancy"};
  if (!types.count(s.type)) s.fail("unknown sampler");
  s.check_children({});
  int spp = s.get_int("sample_count", 4);
  if (spp < 1) s.fail("sample_count must be at least 1");
  RenderHints& h = b.scene().hints;
  h.spp = static_cast<uint64_t>(spp);
  if (s.has("seed")) {
    h.seed = static_cast<uint32_t>(s.get_int("seed", 0));
    h.has_seed = true;
  }
  // rayfilm always samples with its scrambled Sobol sequence: these shape another sequence.
  s.accept({"jitter", "scramble", "strength"});
  s.check_used();
}

}  // namespace

void Builder::sensor(Object& s) {
  if (s.type != "perspective" && s.type != "thinlens") s.fail("unsupported sensor (supported: perspective, thinlens)");
  s.check_children({"film", "sampler"});
  m_have_sensor = true;
  CameraDesc& c = m_scene.camera;
  field_of_view(s, c);
  Mat4 m = s.get_transform("to_world").m;
  for (int col = 0; col < 3; ++col) {
    double n2 = m[col] * m[col] + m[4 + col] * m[4 + col] + m[8 + col] * m[8 + col];
    if (std::fabs(n2 - 1.0) > 1e-3) s.fail("to_world of a sensor must not scale (Mitsuba refuses it too)");
  }
  c.eye = xform_point(m, {0, 0, 0});
  float3 fwd = normalize(xform_vector(m, {0, 0, 1})), up = normalize(xform_vector(m, {0, 1, 0}));
  float3 left = normalize(xform_vector(m, {1, 0, 0}));
  c.target = c.eye + fwd;
  c.up = up;
  // A mirroring to_world turns Mitsuba's left vector into our right one.
  c.mirror = dot(left, cross(up, fwd)) < 0;
  c.near_clip = s.get_float("near_clip", 1e-2f);
  c.far_clip = s.get_float("far_clip", 1e4f);
  if (!(c.near_clip > 0.0f && c.far_clip > c.near_clip)) s.fail("need 0 < near_clip < far_clip");
  if (s.has("principal_point_offset_x") || s.has("principal_point_offset_y")) {
    // Blender's exporter writes a camera's shift here, in fractions of the film.
    c.principal_x = s.get_float("principal_point_offset_x", 0.0f);
    c.principal_y = s.get_float("principal_point_offset_y", 0.0f);
    if (!(std::fabs(c.principal_x) <= kMaxPrincipalOffset && std::fabs(c.principal_y) <= kMaxPrincipalOffset))
      s.fail("principal_point_offset_x and _y must be within -100 and 100 (fractions of the film)");
    if (s.type == "thinlens" && (c.principal_x != 0.0f || c.principal_y != 0.0f))
      s.fail("a thinlens sensor has no principal point offset (Mitsuba's perspective sensor has)");
  }
  // A still camera: the shutter interval matters only for motion, which rayfilm has not.
  s.accept({"shutter_open", "shutter_close"});
  if (s.type == "thinlens") {
    if (!s.has("aperture_radius")) s.fail("a thinlens sensor needs aperture_radius");
    c.lens_radius = s.get_float("aperture_radius", 0.0f);
    c.focus_distance = s.get_float("focus_distance", c.far_clip);  // Mitsuba's default
    if (!(c.lens_radius >= 0.0f)) s.fail("aperture_radius must not be negative");
    if (!(c.focus_distance > 0.0f)) s.fail("focus_distance must be positive");
  } else {
    s.accept({"focus_distance"});  // read by Mitsuba's perspective camera, and not used
  }
  // Mitsuba refuses a second one ("Only one film can be specified per sensor"), rather than
  // letting the last one win.
  const auto films = s.children_of("film"), samplers = s.children_of("sampler");
  if (films.size() > 1) films[1]->fail("a second <film> in this sensor (a sensor has one)");
  if (samplers.size() > 1) samplers[1]->fail("a second <sampler> in this sensor (a sensor has one)");
  for (auto& f : films) parse_film(*this, *f);
  for (auto& sm : samplers) parse_sampler(*this, *sm);
  s.check_used();
}

void Builder::integrator(Object& i) {
  // Mitsuba's integrators and what rayfilm renders for them. volpath and volpathmis render
  // what path does in a scene without media (rayfilm has none); prb is path's differentiable
  // twin; direct is path with two segments (its emitter_samples and bsdf_samples only change
  // the noise); moment renders its nested integrator (the moments are not written).
  static const std::map<std::string, std::string> types = {
      {"path", "pt"},      {"volpath", "pt"}, {"volpathmis", "pt"}, {"prb", "pt"},
      {"prb_basic", "pt"}, {"direct", "pt"},  {"ptracer", "lt"},    {"ibpt", "ibpt"},
      {"bdpt", "ibpt"},    {"moment", ""},    {"pssmlt", "pssmlt"}, {"mmlt", "mmlt"}};
  auto it = types.find(i.type);
  if (it == types.end())
    i.fail(
        "unsupported integrator (supported: path, volpath, volpathmis, prb, direct, ptracer, moment, ibpt, bdpt, "
        "pssmlt, mmlt)");
  RenderHints& h = m_scene.hints;
  if (i.type == "moment") {
    i.check_children({"integrator"});
    auto nested = i.children_of("integrator");
    if (nested.size() != 1) i.fail("needs one nested <integrator> (rayfilm renders it; the moments are not written)");
    warn(where(i) +
         ": <integrator type=\"moment\">: rendering its nested integrator; the second moments are not written");
    integrator(*nested[0]);
    i.check_used();
    return;
  }
  i.check_children({});
  h.integrator = it->second;
  if (i.type == "direct") {
    h.max_depth = 2;
    h.rr_depth = 1 << 30;
    i.accept({"emitter_samples", "bsdf_samples", "shading_samples"});
  } else {
    int md = i.get_int("max_depth", -1);
    if (md == 0 || md < -1) i.fail("max_depth must be -1 (unlimited) or at least 1");
    h.max_depth = md == -1 ? kUnlimitedDepth : md;
    int rr = i.get_int("rr_depth", 5);
    if (rr < 1) i.fail("rr_depth must be at least 1");
    h.rr_depth = rr;
  }
  if (i.type == "pssmlt" || i.type == "mmlt") {
    // rayfilm's extension (Mitsuba 3 has no MLT): the chains' parameters, as the CLI's options.
    float p = i.get_float("large_step_probability", 0.3f);
    if (!(p >= 0.0f && p <= 1.0f)) i.fail("large_step_probability must be between 0 and 1");
    h.large_step = p;
    int boot = i.get_int("bootstrap_samples", 0), chains = i.get_int("chains", 0);
    if (boot < 0) i.fail("bootstrap_samples must be at least 1 (0: rayfilm chooses)");
    if (chains < 0) i.fail("chains must be at least 1 (0: rayfilm chooses)");
    h.bootstrap = static_cast<uint64_t>(boot);
    h.chains = static_cast<uint32_t>(chains);
  }
  h.hide_emitters = i.get_bool("hide_emitters", false);
  // Mitsuba's time budget in seconds (-1: none), as --time: the render stops at a batch boundary.
  const float timeout = i.get_float("timeout", -1.0f);
  if (!std::isfinite(timeout)) i.fail("timeout must be a finite number of seconds (-1: none)");
  h.time_limit = timeout > 0 ? timeout : 0.0;
  // How Mitsuba splits its work into passes: not the image's expectation.
  i.accept({"samples_per_pass"});
  i.check_used();
}

}  // namespace rf::mitsuba
