// Scene files: the catalog of malformed scenes (each a clear error with file and line) and
// image parity with Mitsuba 3 on the parity scenes (tests/scenes, references rendered by
// scripts/render_mitsuba_refs.py).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "chi2.h"
#include "reference.h"
#include "scene/image_io.h"
#include "scene/mitsuba/spectrum.h"
#include "scene/mitsuba_xml.h"
#include "shared/rf_camera.h"
#include "test_util.h"

using namespace rf;

namespace {

struct BadScene {
  const char* name;
  std::string body;     // inserted into a valid scene; the offending line carries <!--X-->
  const char* message;  // a part of the expected error
};

const char* kSensor =
    R"(<sensor type="perspective"><film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>)";
const char* kShape = R"(<shape type="cube"/>)";

// A valid scene around `body`. Definitions are built where something uses them, so a BSDF
// with id "b" gets a shape that uses it, and a texture "t" a BSDF that does.
std::string scene_with(const std::string& body, bool sensor = true, bool shape = true) {
  std::string users;
  if (body.find("id=\"b\"") != std::string::npos) users += "<shape type=\"rectangle\"><ref id=\"b\"/></shape>\n";
  if (body.find("id=\"t\"") != std::string::npos)
    users += "<shape type=\"rectangle\"><bsdf type=\"diffuse\"><ref name=\"reflectance\" id=\"t\"/></bsdf></shape>\n";
  return std::string("<scene version=\"3.0.0\">\n") + (sensor ? kSensor : "") + "\n" + (shape ? kShape : "") + "\n" +
         body + "\n" + users + "</scene>\n";
}

std::string write_temp(const std::string& name, const std::string& text, const std::string& ext = ".xml") {
  std::string path = ::testing::TempDir() + "/rf_scene_" + name + ext;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

int marker_line(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (line.find("<!--X-->") != std::string::npos) return n;
  return 0;
}

// Loads `text` (with the variables it uses among `vars`) and expects one SceneError line
// that starts with FILE:LINE of the marked line and contains `message`.
void expect_located_error(const std::string& name, const std::string& text, const std::string& message,
                          const std::map<std::string, std::string>& vars = {}) {
  std::string path = write_temp(name, text);
  int line = marker_line(text);
  std::map<std::string, std::string> used;
  for (const auto& [k, v] : vars)
    if (text.find("$" + k) != std::string::npos) used[k] = v;
  try {
    load_mitsuba_xml(path, used);
    ADD_FAILURE() << name << ": loaded without an error";
  } catch (const SceneError& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.find(path + ":" + std::to_string(line) + ":"), 0u) << name << ": " << msg;
    EXPECT_NE(msg.find(message), std::string::npos) << name << ": " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << name << ": one line";
  }
}

}  // namespace

// blendbsdf and a twosided of two BSDFs take their parts in the alphanumeric order of the
// parts' names, unnamed ones in the order written (Mitsuba's _arg_0, _arg_1): the blend's
// weight-1 part and the back face are the second in that order (docs/materials.md B.1, B.4).
TEST(SceneFiles, BlendAndTwoFacedPartsInMitsubasOrder) {
  const std::string body =
      "<bsdf type=\"blendbsdf\" id=\"b\">\n<float name=\"weight\" value=\"0.25\"/>\n"
      "<bsdf type=\"roughconductor\" name=\"zeta\"/>\n<bsdf type=\"diffuse\" name=\"alpha\"/>\n</bsdf>\n"
      "<shape type=\"rectangle\"><bsdf type=\"twosided\">\n<bsdf type=\"plastic\"/>\n"
      "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.1 0.2 0.3\"/></bsdf>\n</bsdf></shape>\n";
  rf::Scene s = load_mitsuba_xml(write_temp("parts_order", scene_with(body)));
  int blends = 0, faced = 0;
  for (const rf::MaterialDesc& md : s.materials) {
    if (md.type == RF_MAT_BLEND) {
      ++blends;
      EXPECT_FLOAT_EQ(md.blend_weight, 0.25f);
      EXPECT_EQ(s.materials.at(md.blend[0]).type, RF_MAT_DIFFUSE);  // "alpha" before "zeta"
      EXPECT_EQ(s.materials.at(md.blend[1]).type, RF_MAT_ROUGH_CONDUCTOR);
    }
    if (md.type == RF_MAT_TWO_FACED) {
      ++faced;
      const rf::MaterialDesc &front = s.materials.at(md.blend[0]), &back = s.materials.at(md.blend[1]);
      EXPECT_EQ(front.type, RF_MAT_PLASTIC);  // unnamed: as written
      EXPECT_EQ(back.type, RF_MAT_DIFFUSE);
      EXPECT_FLOAT_EQ(back.albedo.z, 0.3f);
      EXPECT_TRUE(front.two_sided && back.two_sided);  // the back's BSDF is mirrored onto it
    }
  }
  EXPECT_EQ(blends, 1);
  EXPECT_EQ(faced, 1);
}

TEST(SceneFiles, MalformedScenesGiveOneErrorWithFileAndLine) {
  const std::vector<BadScene> cases = {
      {"unclosed", "<shape type=\"cube\"> <!--X-->", "malformed XML"},
      {"unknown_top", "<foo/> <!--X-->", "not allowed at the top level"},
      {"unknown_attribute", "<shape type=\"cube\" color=\"red\"/> <!--X-->", "unknown attribute 'color'"},
      {"shape_type", "<shape type=\"hair\"/> <!--X-->", "unsupported shape"},
      {"bsdf_type", "<bsdf type=\"hair\" id=\"b\"/> <!--X-->", "unsupported BSDF"},
      {"unused", "<bsdf type=\"diffuse\" id=\"b\">\n<float name=\"foo\" value=\"1\"/> <!--X-->\n</bsdf>",
       "unused parameter 'foo'"},
      {"wrong_type", "<bsdf type=\"diffuse\" id=\"b\">\n<string name=\"reflectance\" value=\"red\"/> <!--X-->\n</bsdf>",
       "must be"},
      {"bad_float", "<shape type=\"sphere\">\n<float name=\"radius\" value=\"big\"/> <!--X-->\n</shape>",
       "is not a number"},
      {"bad_integer", "<integrator type=\"path\">\n<integer name=\"max_depth\" value=\"1.5\"/> <!--X-->\n</integrator>",
       "is not an integer"},
      {"bad_boolean", "<shape type=\"cube\">\n<boolean name=\"flip_normals\" value=\"yes\"/> <!--X-->\n</shape>",
       "not a boolean"},
      {"undefined_ref", "<shape type=\"cube\">\n<ref id=\"nope\"/> <!--X-->\n</shape>", "no object with id 'nope'"},
      {"duplicate_id", "<bsdf type=\"diffuse\" id=\"a\"/>\n<bsdf type=\"diffuse\" id=\"a\"/> <!--X-->",
       "defined twice"},
      {"reference_cycle", "<bsdf type=\"twosided\" id=\"b\">\n<ref id=\"b\"/> <!--X-->\n</bsdf>", "reference cycle"},
      {"undefined_variable", "<shape type=\"sphere\">\n<float name=\"radius\" value=\"$r\"/> <!--X-->\n</shape>",
       "undefined variable '$r'"},
      {"missing_mesh", "<shape type=\"obj\"> <!--X-->\n<string name=\"filename\" value=\"nope.obj\"/>\n</shape>",
       "does not exist"},
      {"mesh_format", "<shape type=\"ply\"> <!--X-->\n<string name=\"filename\" value=\"$self\"/>\n</shape>",
       "not a PLY file"},
      {"missing_include", "<include filename=\"nope.xml\"/> <!--X-->", "does not exist"},
      {"self_include", "<include filename=\"$self\"/> <!--X-->", "nested more than 15 deep"},
      {"missing_path", "<path value=\"no/such/folder\"/> <!--X-->", "folder no/such/folder does not exist"},
      {"nested_path", "<shape type=\"cube\">\n<path value=\".\"/> <!--X-->\n</shape>", "only allowed directly inside"},
      {"alias_source", "<alias id=\"nope\" as=\"b2\"/> <!--X-->", "no object with id 'nope'"},
      {"transform_op",
       "<shape type=\"cube\">\n<transform name=\"to_world\">\n<shear value=\"1\"/> <!--X-->\n</transform>\n</shape>",
       "not a transform operation"},
      {"transform_outside", "<shape type=\"cube\">\n<rotate angle=\"3\"/> <!--X-->\n</shape>",
       "belongs inside <transform>"},
      {"matrix_size",
       "<shape type=\"cube\">\n<transform name=\"to_world\">\n<matrix value=\"1 2 3\"/> "
       "<!--X-->\n</transform>\n</shape>",
       "expected 9 or 16 numbers"},
      {"lookat_degenerate",
       "<shape type=\"cube\">\n<transform name=\"to_world\">\n<lookat origin=\"1,1,1\" target=\"1,1,1\"/> <!--X-->\n"
       "</transform>\n</shape>",
       "coincide"},
      {"rotate_zero_axis",
       "<shape type=\"cube\">\n<transform name=\"to_world\">\n<rotate angle=\"30\"/> <!--X-->\n</transform>\n</shape>",
       "the axis is zero"},
      {"two_environments", "<emitter type=\"constant\"/>\n<emitter type=\"constant\"/> <!--X-->",
       "more than one environment emitter"},
      {"lonely_area_emitter", "<emitter type=\"area\"/> <!--X-->", "must be nested in a <shape>"},
      {"texture_type", "<texture type=\"noise\" id=\"t\"/> <!--X-->", "unsupported texture"},
      {"missing_bitmap",
       "<texture type=\"bitmap\" id=\"t\"> <!--X-->\n<string name=\"filename\" value=\"nope.png\"/>\n</texture>",
       "does not exist"},
      {"bitmap_format",
       "<texture type=\"bitmap\" id=\"t\"> <!--X-->\n<string name=\"filename\" value=\"$self\"/>\n</texture>",
       "not an image rayfilm reads"},
      {"texture_not_allowed",
       "<bsdf type=\"roughconductor\" id=\"b\">\n<texture type=\"checkerboard\" name=\"specular_reflectance\"/> "
       "<!--X-->\n</bsdf>",
       "not allowed inside <bsdf type=\"roughconductor\">"},
      {"principled_eta_texture",
       "<bsdf type=\"principled\" id=\"b\">\n<texture type=\"checkerboard\" name=\"eta\"/> <!--X-->\n</bsdf>",
       "'eta' is a number, not a texture"},
      {"principled_range",
       "<bsdf type=\"principled\" id=\"b\"> <!--X-->\n<float name=\"metallic\" value=\"1.5\"/>\n</bsdf>",
       "'metallic' must be between 0 and 1"},
      {"principled_eta_and_specular",
       "<bsdf type=\"principled\" id=\"b\"> <!--X-->\n<float name=\"eta\" value=\"1.3\"/>\n"
       "<float name=\"specular\" value=\"0.4\"/>\n</bsdf>",
       "give eta or specular, not both"},
      {"twosided_principled_glass",
       "<bsdf type=\"twosided\" id=\"b\">\n<bsdf type=\"principled\"> <!--X-->\n"
       "<texture type=\"checkerboard\" name=\"spec_trans\"/>\n</bsdf>\n</bsdf>",
       "twosided is for opaque BSDFs"},
      {"bumpmap_checkerboard",
       "<bsdf type=\"bumpmap\" id=\"b\">\n<texture type=\"checkerboard\" name=\"bumpmap_tex\"/> <!--X-->\n"
       "<bsdf type=\"diffuse\"/>\n</bsdf>",
       "a bump map's heights must be a bitmap"},
      {"bumpmap_two_textures",
       "<bsdf type=\"bumpmap\" id=\"b\">\n<texture type=\"bitmap\" name=\"a\"><string name=\"filename\" "
       "value=\"$png\"/>"
       "</texture>\n<texture type=\"bitmap\" name=\"c\"> <!--X-->\n<string name=\"filename\" "
       "value=\"$png\"/></texture>\n"
       "<bsdf type=\"diffuse\"/>\n</bsdf>",
       "bumpmap takes exactly one texture"},
      {"normalmap_no_texture", "<bsdf type=\"normalmap\" id=\"b\"> <!--X-->\n<bsdf type=\"diffuse\"/>\n</bsdf>",
       "needs a <texture name=\"normalmap\">"},
      {"normalmap_checkerboard",
       "<bsdf type=\"normalmap\" id=\"b\">\n<texture type=\"checkerboard\" name=\"normalmap\"/> <!--X-->\n"
       "<bsdf type=\"diffuse\"/>\n</bsdf>",
       "a normal map must be a bitmap or a constant"},
      {"map_in_map",
       "<bsdf type=\"bumpmap\" id=\"b\">\n<texture type=\"bitmap\" name=\"h\"><string name=\"filename\" "
       "value=\"$png\"/>"
       "</texture>\n<bsdf type=\"normalmap\"> <!--X-->\n<texture type=\"bitmap\" name=\"normalmap\">"
       "<string name=\"filename\" value=\"$png\"/></texture>\n<bsdf type=\"diffuse\"/>\n</bsdf>\n</bsdf>",
       "a bump or normal map inside another"},
      {"mask_in_map",
       "<bsdf type=\"normalmap\" id=\"b\">\n<texture type=\"bitmap\" name=\"normalmap\">"
       "<string name=\"filename\" value=\"$png\"/></texture>\n<bsdf type=\"mask\"> <!--X-->\n"
       "<bsdf type=\"diffuse\"/>\n</bsdf>\n</bsdf>",
       "a mask inside a map"},
      {"blend_one_bsdf", "<bsdf type=\"blendbsdf\" id=\"b\"> <!--X-->\n<bsdf type=\"diffuse\"/>\n</bsdf>",
       "needs exactly two nested <bsdf>"},
      {"blend_weight_range",
       "<bsdf type=\"blendbsdf\" id=\"b\"> <!--X-->\n<float name=\"weight\" value=\"1.2\"/>\n"
       "<bsdf type=\"diffuse\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>",
       "weight must be between 0 and 1"},
      {"mask_of_blend_of_mask",
       "<bsdf type=\"mask\" id=\"b\">\n<bsdf type=\"blendbsdf\"> <!--X-->\n<bsdf type=\"mask\">"
       "<bsdf type=\"diffuse\"/></bsdf>\n<bsdf type=\"diffuse\"/>\n</bsdf>\n</bsdf>",
       "a mask inside a mask"},
      {"twosided_three",
       "<bsdf type=\"twosided\" id=\"b\"> <!--X-->\n<bsdf type=\"diffuse\"/>\n"
       "<bsdf type=\"diffuse\"/>\n<bsdf type=\"diffuse\"/>\n</bsdf>",
       "needs one nested <bsdf>, or two"},
      {"twosided_two_glass_back",
       "<bsdf type=\"twosided\" id=\"b\">\n<bsdf type=\"diffuse\"/>\n<bsdf type=\"roughdielectric\"/> <!--X-->\n"
       "</bsdf>",
       "twosided is for opaque BSDFs"},
      {"thin_diff_trans_range",
       "<bsdf type=\"principledthin\" id=\"b\"> <!--X-->\n<float name=\"diff_trans\" value=\"2.5\"/>\n</bsdf>",
       "'diff_trans' must be between 0 and 2"},
      {"twosided_thin_transmitting",
       "<bsdf type=\"twosided\" id=\"b\">\n<bsdf type=\"principledthin\"> <!--X-->\n"
       "<float name=\"spec_trans\" value=\"0.5\"/>\n</bsdf>\n</bsdf>",
       "this principledthin transmits"},
      {"twosided_blend_glass",
       "<bsdf type=\"twosided\" id=\"b\">\n<bsdf type=\"blendbsdf\"> <!--X-->\n<bsdf type=\"dielectric\"/>\n"
       "<bsdf type=\"diffuse\"/>\n</bsdf>\n</bsdf>",
       "twosided is for opaque BSDFs"},
      {"wrap_mode",
       "<texture type=\"bitmap\" id=\"t\"> <!--X-->\n<string name=\"filename\" value=\"$png\"/>\n"
       "<string name=\"wrap_mode\" value=\"tile\"/>\n</texture>",
       "wrap_mode 'tile'"},
      {"texture_name",
       "<bsdf type=\"diffuse\" id=\"b\">\n<texture type=\"checkerboard\" name=\"reflectanse\"/> <!--X-->\n</bsdf>",
       "'reflectanse' is not a parameter that takes a texture"},
      {"anisotropic_plastic",
       "<bsdf type=\"roughplastic\" id=\"b\"> <!--X-->\n<float name=\"alpha_u\" value=\"0.1\"/>\n"
       "<float name=\"alpha_v\" value=\"0.2\"/>\n</bsdf>",
       "anisotropic roughness"},
      {"half_anisotropic",
       "<bsdf type=\"roughconductor\" id=\"b\"> <!--X-->\n<float name=\"alpha_u\" value=\"0.1\"/>\n</bsdf>",
       "give both alpha_u and alpha_v"},
      {"distribution",
       "<bsdf type=\"roughdielectric\" id=\"b\"> <!--X-->\n<string name=\"distribution\" value=\"phong\"/>\n</bsdf>",
       "unknown microfacet distribution"},
      {"mask_opacity",
       "<bsdf type=\"mask\" id=\"b\"> <!--X-->\n<float name=\"opacity\" value=\"1.5\"/>\n<bsdf "
       "type=\"diffuse\"/>\n</bsdf>",
       "opacity must be between 0 and 1"},
      {"mask_empty", "<bsdf type=\"mask\" id=\"b\"/> <!--X-->", "exactly one nested"},
      {"envmap_scaled",
       "<emitter type=\"envmap\"> <!--X-->\n<string name=\"filename\" value=\"$exr\"/>\n<transform "
       "name=\"to_world\"><scale value=\"2\"/></transform>\n</emitter>",
       "must be a rotation"},
      {"rfilter",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\">\n<rfilter type=\"mitchell\"/> <!--X-->\n</film></sensor>",
       "unsupported reconstruction filter"},
      {"gaussian_stddev",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\">\n<rfilter type=\"gaussian\"> <!--X-->\n<float "
       "name=\"stddev\" value=\"-1\"/></rfilter>\n</film></sensor>",
       "stddev must be"},
      {"crop_window_outside",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\"> <!--X-->\n<integer name=\"crop_width\" "
       "value=\"4\"/>\n<integer name=\"crop_offset_x\" value=\"766\"/>\n</film></sensor>",
       "does not lie inside the 768x576 film"},
      {"crop_window_empty",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\"> <!--X-->\n<integer name=\"crop_height\" "
       "value=\"0\"/>\n</film></sensor>",
       "does not lie inside"},
      {"crop_film_too_large",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\"> <!--X-->\n<integer name=\"width\" "
       "value=\"20000000\"/>\n<integer name=\"crop_width\" value=\"4\"/>\n</film></sensor>",
       "width and height must be between 1 and 16777216"},
      {"crop_window_too_large",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\"> <!--X-->\n<integer name=\"width\" "
       "value=\"70000\"/>\n<integer name=\"crop_width\" value=\"66000\"/>\n</film></sensor>",
       "crop_width and crop_height must be at most 65535"},
      {"principal_point_far_off",
       "<sensor type=\"perspective\"> <!--X-->\n<float name=\"principal_point_offset_y\" value=\"1e9\"/>\n</sensor>",
       "principal_point_offset_x and _y must be within -100 and 100"},
      {"thinlens_principal_point",
       "<sensor type=\"thinlens\"> <!--X-->\n<float name=\"aperture_radius\" value=\"0.1\"/>\n<float "
       "name=\"principal_point_offset_x\" value=\"0.1\"/>\n</sensor>",
       "a thinlens sensor has no principal point offset"},
      {"integrator_type", "<integrator type=\"stokes\"/> <!--X-->", "unsupported integrator"},
      {"two_integrators", "<integrator type=\"path\"/>\n<integrator type=\"path\"/> <!--X-->",
       "more than one <integrator>"},
      {"max_depth_zero",
       "<integrator type=\"path\"> <!--X-->\n<integer name=\"max_depth\" value=\"0\"/>\n</integrator>",
       "max_depth must be"},
      {"given_twice",
       "<shape type=\"sphere\">\n<float name=\"radius\" value=\"1\"/>\n<float name=\"radius\" value=\"2\"/> "
       "<!--X-->\n</shape>",
       "given twice"},
      {"negative_color",
       "<bsdf type=\"diffuse\" id=\"b\">\n<rgb name=\"reflectance\" value=\"-1, 0, 0\"/> <!--X-->\n</bsdf>",
       "must not be negative"},
      {"reflectance_above_one",
       "<bsdf type=\"diffuse\" id=\"b\">\n<rgb name=\"reflectance\" value=\"1.5, 0, 0\"/> <!--X-->\n</bsdf>",
       "between 0 and 1"},
      {"ior_name",
       "<bsdf type=\"dielectric\" id=\"b\">\n<string name=\"int_ior\" value=\"unobtainium\"/> <!--X-->\n</bsdf>",
       "unknown index of refraction"},
      {"conductor_metal",
       "<bsdf type=\"conductor\" id=\"b\"> <!--X-->\n<string name=\"material\" value=\"Unobtainium\"/>\n</bsdf>",
       "unknown conductor material"},
      {"spectrum_pairs",
       "<bsdf type=\"diffuse\" id=\"b\">\n<spectrum name=\"reflectance\" value=\"400:0.1, 700:abc\"/> "
       "<!--X-->\n</bsdf>",
       "is not a wavelength:value pair"},
      {"spectrum_order",
       "<bsdf type=\"diffuse\" id=\"b\">\n<spectrum name=\"reflectance\" value=\"500:0.1, 400:0.2\"/> "
       "<!--X-->\n</bsdf>",
       "must increase"},
      {"unknown_property_element", "<shape type=\"cube\">\n<color name=\"c\" value=\"1\"/> <!--X-->\n</shape>",
       "unknown element inside <shape>"},
      {"twosided_empty", "<bsdf type=\"twosided\" id=\"b\"/> <!--X-->", "needs one nested <bsdf>, or two"},
      {"thinlens", "<sensor type=\"thinlens\"/> <!--X-->", "needs aperture_radius"},
      {"fov_and_focal_length",
       "<sensor type=\"perspective\"> <!--X-->\n<float name=\"fov\" value=\"30\"/>\n<string name=\"focal_length\" "
       "value=\"35mm\"/>\n</sensor>",
       "give fov or focal_length"},
      {"focal_length",
       "<sensor type=\"perspective\"> <!--X-->\n<string name=\"focal_length\" value=\"long\"/>\n</sensor>",
       "focal_length 'long'"},
      {"clip_planes",
       "<sensor type=\"perspective\"> <!--X-->\n<float name=\"near_clip\" value=\"5\"/>\n<float "
       "name=\"far_clip\" value=\"1\"/>\n</sensor>",
       "near_clip < far_clip"},
      {"sensor_scale",
       "<sensor type=\"perspective\"> <!--X-->\n<transform name=\"to_world\"><scale "
       "value=\"2\"/></transform>\n</sensor>",
       "must not scale"},
      {"sensor_type", "<sensor type=\"irradiancemeter\"/> <!--X-->", "unsupported sensor"},
      {"film_size",
       "<sensor type=\"perspective\"><film type=\"hdrfilm\"> <!--X-->\n<integer name=\"width\" "
       "value=\"0\"/>\n</film></sensor>",
       "between 1 and 65535"},
      {"missing_type", "<shape/> <!--X-->", "missing attribute 'type'"},
      {"emitter_type_on_shape", "<shape type=\"cube\">\n<emitter type=\"point\"/> <!--X-->\n</shape>",
       "only area emitters"},
      {"medium",
       "<medium type=\"homogeneous\" id=\"m\"/>\n<shape type=\"cube\">\n<ref name=\"interior\" id=\"m\"/> "
       "<!--X-->\n</shape>",
       "participating media"},
      {"instance_without_group", "<shape type=\"instance\"/> <!--X-->", "needs one <shapegroup>"},
      {"stray_text", "stray words <!--X-->", "unexpected text 'stray words'"},
      {"radiance_past_float",
       "<shape type=\"sphere\"><emitter type=\"area\">\n<rgb name=\"radiance\" value=\"3e38\"/> "
       "<!--X-->\n</emitter></shape>",
       "beyond 1e30"},
      {"text_in_element", "<shape type=\"sphere\">\n2.0 <!--X-->\n</shape>", "unexpected text '2.0'"},
      {"include_directory", "<include filename=\"$dir\"/> <!--X-->", "is a directory"},
  };
  ASSERT_GE(cases.size(), 60u);
  const std::string data = std::string(RF_SOURCE_DIR) + "/tests/scenes/";
  for (const BadScene& c : cases) {
    // The sensor cases bring their own sensor.
    std::string n = c.name;
    bool own_sensor = c.body.find("<sensor") != std::string::npos;
    std::string text = scene_with(c.body, !own_sensor);
    std::string path = ::testing::TempDir() + "/rf_scene_" + n + ".xml";
    expect_located_error(
        n, text, c.message,
        {{"self", path}, {"png", data + "checker.png"}, {"exr", data + "sky.exr"}, {"dir", ::testing::TempDir()}});
  }
  // Errors that belong to the whole file.
  for (auto [body, sensor, message] : {std::tuple{"", false, "no <sensor>"}}) {
    std::string path = write_temp("no_sensor", scene_with(body, sensor));
    try {
      load_mitsuba_xml(path);
      ADD_FAILURE() << "no sensor: loaded";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
  expect_located_error("version", "<scene version=\"three\"> <!--X-->\n</scene>\n", "is not a version number");
  expect_located_error("no_version", "<scene> <!--X-->\n</scene>\n", "missing attribute 'version'");
  // tinyxml2 would read the first root and drop the rest; Mitsuba refuses a second root.
  expect_located_error("second_root",
                       scene_with("") + "<scene version=\"3.0.0\"><shape type=\"cube\"/></scene> <!--X-->\n",
                       "a second root element");
  // A -D that no attribute uses is a typo (Mitsuba refuses it too).
  std::string path = write_temp("unused_define", scene_with(""));
  try {
    load_mitsuba_xml(path, {{"sppp", "4"}});
    ADD_FAILURE() << "unused -D accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("-D sppp=4: the scene has no parameter $sppp"), std::string::npos) << e.what();
  }
}

TEST(SceneFiles, DefaultsSubstitutionAndDefines) {
  std::string text = scene_with(
      "<default name=\"r\" value=\"0.5\"/>\n<shape type=\"sphere\"><float name=\"radius\" value=\"$r\"/></shape>");
  std::string path = write_temp("defaults", text);
  Scene a = load_mitsuba_xml(path);
  Scene b = load_mitsuba_xml(path, {{"r", "2"}});
  auto extent = [](const Scene& s) {
    float m = 0;
    for (const float3& p : s.meshes.back().positions) m = std::fmax(m, std::fabs(p.x));
    return m;
  };
  EXPECT_NEAR(extent(a), 0.5f, 1e-3f);
  EXPECT_NEAR(extent(b), 2.0f, 1e-3f);  // -D overrides <default>
}

// Texture images decode to linear RGB as Mitsuba does: checker.png's texels are known from the
// script that wrote them (scripts/make_test_images.py), sRGB-decoded unless raw; the JPEG is the
// same image through a lossy codec; the EXR is read at float precision.
TEST(SceneFiles, TextureImagesDecodeToLinear) {
  const std::string dir = std::string(RF_SOURCE_DIR) + "/tests/scenes/";
  Image png = read_image(dir + "checker.png", "test", false), raw = read_image(dir + "checker.png", "test", true);
  ASSERT_EQ(png.width, 32);
  ASSERT_EQ(png.height, 32);
  const float colors[4][3] = {{0.9f, 0.2f, 0.1f}, {0.1f, 0.7f, 0.2f}, {0.2f, 0.3f, 0.9f}, {0.9f, 0.85f, 0.2f}};
  auto decode = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  for (int y : {0, 5, 13, 31})
    for (int x : {0, 9, 20, 31})
      for (int c = 0; c < 3; ++c) {
        float v = colors[((x / 8) + 2 * (y / 8)) % 4][c] * (0.55f + 0.45f * (x + y) / 62.0f);
        float byte = std::floor(v * 255.0f + 0.5f) / 255.0f;
        size_t i = 3 * (static_cast<size_t>(y) * 32 + x) + c;
        EXPECT_NEAR(raw.rgb[i], byte, 1e-6f) << x << " " << y;
        EXPECT_NEAR(png.rgb[i], decode(byte), 1e-6f) << x << " " << y;
      }
  Image jpg = read_image(dir + "checker.jpg", "test", false);
  ASSERT_EQ(jpg.width, 32);
  ASSERT_EQ(jpg.height, 32);
  // Lossy (4:2:0 chroma averaged in gamma space darkens sharp color tiles by a few percent; Mitsuba
  // decodes this file to the same values), but a decoder that skipped the sRGB curve or swapped
  // channels would be off by 0.1 or more.
  double diff = 0, mean_png[3] = {0, 0, 0}, mean_jpg[3] = {0, 0, 0};
  for (size_t i = 0; i < png.rgb.size(); ++i) {
    diff += std::fabs(jpg.rgb[i] - png.rgb[i]);
    mean_png[i % 3] += png.rgb[i] / (32 * 32);
    mean_jpg[i % 3] += jpg.rgb[i] / (32 * 32);
  }
  EXPECT_LT(diff / png.rgb.size(), 0.05);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean_jpg[c], mean_png[c], 0.03) << c;
  Image sky = read_image(dir + "sky.exr", "test", false);
  ASSERT_EQ(sky.width, 64);
  ASSERT_EQ(sky.height, 32);
  // the bottom row is ground, (0.18, 0.14, 0.10), far from the sun; float32, not half
  EXPECT_NEAR(sky.rgb[3 * (31 * 64 + 10)], 0.18f, 1e-7f);
  EXPECT_NEAR(sky.rgb[3 * (31 * 64 + 10) + 2], 0.10f, 1e-7f);
  for (const char* bad : {"cbox.xml", "nope.png"}) {
    try {
      read_image(dir + bad, "here:3", false);
      ADD_FAILURE() << bad << " read";
    } catch (const SceneError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("here:3: ", 0), 0u) << e.what();
    }
  }
  // A file that claims to be a PNG but is not.
  std::string fake = ::testing::TempDir() + "/rf_fake.png";
  std::ofstream(fake) << "not a png";
  EXPECT_THROW(read_image(fake, "here:4", false), SceneError);
}

// A black environment map is a scene without that light (Mitsuba renders it black too), not an
// error, and a bright one becomes an emitter.
TEST(SceneFiles, BlackEnvironmentMapEmitsNothing) {
  Scene s;
  TextureDesc t;
  t.width = 4;
  t.height = 3;
  t.texels.assign(4 * 3 * 3, 0.0f);
  s.textures = {t};
  s.environment.present = true;
  s.environment.texture = 0;
  s.materials = {MaterialDesc{}};
  CompiledScene black = test::compile_with_one_triangle(s);
  EXPECT_EQ(black.env_light, -1);
  EXPECT_TRUE(black.lights.empty());
  s.textures[0].texels[7] = 1.0f;
  CompiledScene lit = test::compile_with_one_triangle(s);
  ASSERT_EQ(lit.env_light, 0);
  EXPECT_EQ(lit.lights[0].type, RF_LIGHT_ENV);
}

// Each parity scene renders in rayfilm (PT, IBPT, and LT where no specular surface is seen
// directly) to Mitsuba 3's image within the noise of both: docs/testing.md, "Parity". Two
// statistics, each with its stated bound, over the scene's image:
//  - blocks (eq. T1): over blocks of 8x8 pixels (4x4 where a blur must show), the sum of
//    (rayfilm - Mitsuba)^2 / (var_rayfilm + var_mitsuba + (1 % of the block)^2) below twice the
//    chi-square 0.999 quantile: a local error (a wrong lobe on one object, a missed strategy);
//  - the image mean (eq. T2): |rayfilm - Mitsuba| / sqrt(var_rayfilm + var_mitsuba +
//    (kMeanFloor of the mean)^2) below kMeanBound: a small error everywhere (a light or a
//    reflectance a few percent off), which the blocks' 1 % floor would admit.
// rayfilm's variances come from the spread of independent renders (ParityCase::seeds) (so they hold
// for Markov chains, whose pixels are correlated within a render), Mitsuba's from its own
// variance image (NAME.var.exr, scripts/render_mitsuba_refs.py). The floors admit the
// tessellation of Mitsuba's analytic spheres and disks (rayfilm meshes them: 64x128 and 128
// segments). The power (the negative control, every case, every integrator): the same renders
// scaled by 1 + kControlBias, which is exactly the render of a scene whose emitters are that
// much brighter (radiance is linear in emission and no sampling decision depends on its
// scale), must fail; SceneFiles.ParityCatchesAReflectanceTwoPercentOff renders a biased BSDF.
struct ParityCase {
  const char* scene;
  std::vector<const char*> integrators;
  int block = 8;  // pixels per block side (dof, filters: 4, so that blur shows)
  int spp = 64;   // per seed (Metropolis: mutations per pixel)
  // independent renders: 4 where the floors dominate the blocks' denominators; 8 where rayfilm's
  // own noise does (its variance is estimated from the renders: with s seeds a block's term is
  // then F(1, s - 1)-distributed, of mean 3 for 4 seeds, near the bound's 2 per block; 1.4 for 8)
  int seeds = 4;
  // integrators that need more samples than `spp` for the power against a 2 % bias (their
  // noise on this scene is higher: light tracing through a crop, a thin sheet), and how many
  std::map<std::string, int> spp_of = {};
};
void PrintTo(const ParityCase& c, std::ostream* os) { *os << c.scene; }

namespace {

constexpr double kBlockFloor = 0.01, kMeanFloor = 0.002, kMeanBound = 4.0, kControlBias = 0.02;

// The reference's pixels (channel means) and their variances, by block and for the image.
struct ParityReference {
  int w = 0, h = 0, bx = 0, by = 0, block = 0;
  std::vector<double> mean, var;  // per block: the reference's mean and its variance
  double image_mean = 0, image_var = 0;
  template <typename F>
  std::vector<double> blocks_of(F value) const {
    std::vector<double> b(static_cast<size_t>(bx) * by, 0.0);
    for (int y = 0; y < by * block; ++y)
      for (int x = 0; x < bx * block; ++x)
        b[(y / block) * bx + x / block] += value(x, y) / (block * block);
    return b;
  }
};

ParityReference parity_reference(const std::string& scene, int block) {
  std::string name = scene;
  for (char& ch : name)
    if (ch == '/') ch = '_';
  const std::string stem = std::string(RF_SOURCE_DIR) + "/tests/data/mitsuba/" + name;
  const test::Reference ref = test::read_exr(stem + ".exr");
  const std::vector<float> var = test::read_variance_exr(stem + ".var.exr", ref.w, ref.h);
  if (var.empty()) throw std::runtime_error(stem + ".var.exr: no variance image of the reference's size");
  ParityReference r;
  r.w = ref.w, r.h = ref.h, r.block = block, r.bx = ref.w / block, r.by = ref.h / block;
  r.mean = r.blocks_of([&](int x, int y) {
    const float* p = &ref.rgb[3 * (static_cast<size_t>(y) * ref.w + x)];
    return (p[0] + p[1] + p[2]) / 3.0;
  });
  // the reference's pixels are independent (Mitsuba's independent sampler; its box filter, and
  // its wider filters only where they are the scene's: there the sum is a little low, on the
  // side that makes the test stricter): a block mean's variance is its pixels' over block^4
  r.var = r.blocks_of([&](int x, int y) { return var[static_cast<size_t>(y) * ref.w + x] / (block * block); });
  const double nb = static_cast<double>(r.mean.size());
  for (size_t k = 0; k < r.mean.size(); ++k) r.image_mean += r.mean[k] / nb, r.image_var += r.var[k] / (nb * nb);
  return r;
}

struct ParityVerdict {
  double blocks = 0, blocks_bound = 0, z = 0;
  bool pass() const { return blocks < blocks_bound && std::fabs(z) < kMeanBound; }
};

// Eqs. T1 and T2 of docs/testing.md for rayfilm's block means `runs` (one vector per seed),
// each scaled by `scale` (1: the render; 1 + kControlBias: the negative control).
ParityVerdict parity_verdict(const ParityReference& ref, const std::vector<std::vector<double>>& runs, double scale) {
  ParityVerdict v;
  const size_t nb = ref.mean.size();
  const double seeds = static_cast<double>(runs.size());
  double sum_var_mean = 0, image = 0;
  std::vector<double> image_of(runs.size(), 0.0);
  for (size_t k = 0; k < nb; ++k) {
    double mean = 0, var = 0;
    for (auto& r : runs) mean += scale * r[k] / seeds;
    for (auto& r : runs) var += (scale * r[k] - mean) * (scale * r[k] - mean) / (seeds - 1);
    const double var_mean = var / seeds, d = mean - ref.mean[k], floor = kBlockFloor * ref.mean[k];
    v.blocks += d * d / (var_mean + ref.var[k] + floor * floor + 1e-12);
    sum_var_mean += var_mean;
    image += mean / static_cast<double>(nb);
    for (size_t s = 0; s < runs.size(); ++s) image_of[s] += scale * runs[s][k] / static_cast<double>(nb);
  }
  v.blocks_bound = 2.0 * test::chi2_quantile(0.001, static_cast<int>(nb));
  // the image mean's variance: from the blocks' (as if independent) or from the spread of the
  // seeds' image means (which holds where a render's blocks are correlated, as a chain's
  // normalization correlates them), the larger
  double spread = 0;
  for (double m : image_of) spread += (m - image) * (m - image) / (seeds - 1);
  const double var_image = std::max(sum_var_mean / (static_cast<double>(nb) * nb), spread / seeds);
  const double floor = kMeanFloor * ref.image_mean;
  v.z = (image - ref.image_mean) / std::sqrt(var_image + ref.image_var + floor * floor + 1e-24);
  return v;
}

}  // namespace

// rayfilm's block means of `scene` (one vector per seed, `seeds` of them) at `spp` samples
// (mutations) per pixel on device `on`.
std::vector<std::vector<double>> parity_runs(const Scene& scene, const ParityReference& ref, const char* integrator,
                                             int spp, test::On on, int seeds = 4) {
  std::vector<std::vector<double>> runs;
  for (int s = 0; s < seeds; ++s) {
    RenderSettings rs;
    rs.integrator = &integrator_named(integrator);
    rs.samples = static_cast<uint64_t>(ref.w) * ref.h * spp;
    rs.max_depth = scene.hints.max_depth;
    rs.rr_depth = scene.hints.rr_depth;
    rs.hide_emitters = scene.hints.hide_emitters;
    rs.seed = 40 + s;
    // Markov chains: a bootstrap of one sample per mutation, so that the normalization's own
    // noise (the image mean of a chain render is the bootstrap's) is not all the test sees
    if (test::is_chain(integrator)) rs.bootstrap = rs.samples;
    auto r = test::render_scene(scene, ref.w, ref.h, rs, on);
    runs.push_back(ref.blocks_of([&](int x, int y) {
      float3 v = r.film->value(x, y);
      return (v.x + v.y + v.z) / 3.0;
    }));
  }
  return runs;
}

Scene parity_scene(const char* name) {
  return load_mitsuba_xml(std::string(RF_SOURCE_DIR) + "/tests/scenes/" + name + ".xml");
}

// The parity scene rendered at c.spp / spp_divisor on device `on` against Mitsuba's
// reference; the negative control from the same renders.
void check_parity(const ParityCase& c, test::On on, int spp_divisor = 1) {
  const ParityReference ref = parity_reference(c.scene, c.block);
  const Scene scene = parity_scene(c.scene);
  ASSERT_EQ(scene.default_width, ref.w);
  ASSERT_EQ(scene.default_height, ref.h);
  for (const char* integ : c.integrators) {
    const int spp = c.spp_of.count(integ) ? c.spp_of.at(integ) : c.spp;
    const auto runs = parity_runs(scene, ref, integ, std::max(1, spp / spp_divisor), on, c.seeds);
    const ParityVerdict v = parity_verdict(ref, runs, 1.0), control = parity_verdict(ref, runs, 1.0 + kControlBias);
    const std::string what = std::string(c.scene) + " " + integ + " on " + test::on_name(on);
    ::testing::Test::RecordProperty("parity_" + what, std::to_string(v.blocks) + " " + std::to_string(v.z));
    std::printf("parity %s: blocks %.1f (bound %.1f), mean z %.2f; control +%.0f%%: blocks %.1f, z %.2f\n",
                what.c_str(), v.blocks, v.blocks_bound, v.z, 100 * kControlBias, control.blocks, control.z);
    EXPECT_LT(v.blocks, v.blocks_bound) << what << ": the blocks (eq. T1)";
    EXPECT_LT(std::fabs(v.z), kMeanBound) << what << ": the image mean (eq. T2)";
    // the power is the release build's to show: under the sanitizers (make test-full) the
    // renders take a quarter of the samples, for the memory checks of every scene's code
    if (spp_divisor == 1)
      EXPECT_FALSE(control.pass()) << what << ": the negative control, the render " << 100 * kControlBias
                                   << " % too bright, passed: the test has no power here";
  }
}

// What the parity tests' negative control stands on: a scene whose emitters (area lights,
// point and spot lights, a directional light, the environment) are all 1 + kControlBias
// brighter renders, sample for sample, the image times 1 + kControlBias, for every integrator
// (Russian roulette, light selection and the chains' acceptance depend on ratios alone): each
// pixel within 1e-4 of k times the other, where a render 2 % off is 200 times that.
TEST(SceneFiles, BrighterEmittersScaleTheRenderExactly) {
  const float k = static_cast<float>(1.0 + kControlBias);
  for (const char* name : {"cbox", "spot", "sun", "envlit"}) {
    const Scene scene = parity_scene(name);
    Scene bright = scene;
    for (Mesh& m : bright.meshes) m.emission = m.emission * k;
    for (PointLightDesc& l : bright.point_lights) l.intensity = l.intensity * k;
    for (DirectionalLightDesc& l : bright.directional_lights) l.irradiance = l.irradiance * k;
    bright.environment.radiance = bright.environment.radiance * k;
    for (const char* integ : {"pt", "lt", "ibpt", "pssmlt", "mmlt"}) {
      SCOPED_TRACE(std::string(name) + " " + integ);
      RenderSettings rs;
      rs.integrator = &integrator_named(integ);
      rs.samples = 24 * 24 * 8;
      rs.max_depth = scene.hints.max_depth;
      rs.rr_depth = scene.hints.rr_depth;
      rs.seed = 3;
      const auto a = test::render_scene(scene, 24, 24, rs, test::On::Native);
      const auto b = test::render_scene(bright, 24, 24, rs, test::On::Native);
      ASSERT_GT(test::mean_value(*a.film), 0);
      int off = 0;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
          const float3 p = a.film->value(x, y), q = b.film->value(x, y);
          const float ma = (p.x + p.y + p.z) / 3, mb = (q.x + q.y + q.z) / 3;
          off += std::fabs(mb - k * ma) > 1e-4f * std::max(k * ma, 1e-6f);
        }
      // a chain's acceptance ratio f' k / (f k) may round otherwise than f' / f, and a chain
      // carries a decision that flipped on to its later states: a few pixels (measured: 1 of
      // 576, envlit's MMLT) may move, not the image
      const bool chain = test::is_chain(integ);
      EXPECT_LE(off, chain ? 24 * 24 / 100 : 0) << off << " pixels not scaled by " << k;
      EXPECT_NEAR(test::mean_value(*b.film), k * test::mean_value(*a.film), 2e-3 * test::mean_value(*a.film));
    }
  }
}

// The negative control through a render: the Cornell box's diffuse reflectances 2 % too high
// (a BSDF lobe scaled, which changes the paths' weights bounce by bounce, not the image by a
// factor) fail the parity test on both statistics' account, for PT and for IBPT.
TEST(SceneFiles, ParityCatchesAReflectanceTwoPercentOff) {
  const ParityReference ref = parity_reference("cbox", 8);
  Scene scene = parity_scene("cbox");
  int scaled = 0;
  for (MaterialDesc& m : scene.materials)
    if (m.type == RF_MAT_DIFFUSE && m.texture < 0) m.albedo = m.albedo * (1.0f + kControlBias), ++scaled;
  ASSERT_GE(scaled, 3) << "the box's walls";
  for (const char* integ : {"pt", "ibpt"}) {
    const ParityVerdict v = parity_verdict(ref, parity_runs(scene, ref, integ, 64, test::On::Native), 1.0);
    std::printf("parity cbox %s, reflectances +2%%: blocks %.1f (bound %.1f), mean z %.2f\n", integ, v.blocks,
                v.blocks_bound, v.z);
    EXPECT_FALSE(v.pass()) << integ << ": a 2 % brighter BSDF passed the parity test";
  }
}

// The parity scenes, on the native device (make test) and on the OpenCL device (make
// test-full); the two devices' equivalence for the same samples is Devices/SameSamples.
const std::vector<ParityCase> kParityCases = {
    ParityCase{"cbox", {"pt", "ibpt"}}, ParityCase{"mirror", {"pt", "ibpt"}, 8, 64, 4, {{"pt", 128}}},
    ParityCase{"meshes", {"pt", "lt", "ibpt"}}, ParityCase{"rough", {"pt", "lt", "ibpt"}},
    ParityCase{"point", {"pt", "lt", "ibpt"}}, ParityCase{"spot", {"pt", "lt", "ibpt"}},
    ParityCase{"sun", {"pt", "lt", "ibpt"}}, ParityCase{"dof", {"pt", "lt", "ibpt"}, 4},
    ParityCase{"teapot", {"pt", "lt", "ibpt"}}, ParityCase{"glass", {"pt", "ibpt"}},
    ParityCase{"plastic", {"pt", "ibpt"}}, ParityCase{"textured", {"pt", "lt", "ibpt"}, 8, 64, 4, {{"lt", 128}}},
    ParityCase{"envlit", {"pt", "lt", "ibpt"}}, ParityCase{"principled", {"pt", "ibpt"}},
    ParityCase{"bumped", {"pt", "lt", "ibpt"}, 8, 64, 8, {{"lt", 512}}},
    // the camera sees a null part and a smooth plastic's delta lobe: no lt
    ParityCase{"blended", {"pt", "ibpt"}}, ParityCase{"thin", {"pt", "lt", "ibpt"}, 8, 64, 4, {{"lt", 256}}},
    // a crop window and a principal point offset
    ParityCase{"framed", {"pt", "lt", "ibpt"}},
    // the real-files corpus: scenes in the styles of Mitsuba's own files
    ParityCase{"real/studio", {"pt", "lt", "ibpt"}}, ParityCase{"real/filter_tent", {"pt", "lt", "ibpt"}, 4},
    ParityCase{"real/filter_gaussian", {"pt", "lt", "ibpt"}, 4}, ParityCase{"real/masked", {"pt", "ibpt"}},
    ParityCase{"real/clipped", {"pt", "lt", "ibpt"}, 8, 64, 4, {{"pt", 128}, {"lt", 4096}}},
    ParityCase{"real/sky", {"pt", "ibpt"}},
    // difficult visibility: light through a door's gap (the Metropolis integrators' scene)
    ParityCase{"door", {"pt", "ibpt"}, 8, 128, 8, {{"pt", 512}}}};

std::string parity_name(const ::testing::TestParamInfo<ParityCase>& i) {
  std::string n = i.param.scene;
  for (char& ch : n)
    if (ch == '/') ch = '_';
  return n;
}

class Parity : public ::testing::TestWithParam<ParityCase> {};
TEST_P(Parity, MatchesMitsuba) { check_parity(GetParam(), test::On::OpenCL, test::kSanitizedSppDivisor); }
TEST_P(Parity, MatchesMitsubaOnNative) { check_parity(GetParam(), test::On::Native, test::kSanitizedSppDivisor); }
INSTANTIATE_TEST_SUITE_P(SceneFiles, Parity, ::testing::ValuesIn(kParityCases), parity_name);

// PSSMLT and MMLT against the references of four parity scenes (diffuse, several meshes,
// rough conductors, textures) on the native device (make test), and of the door too on both
// devices (make test-full: the door's chains need minutes for the power).
// MMLT's image mean is its bootstrap's normalization, noisier than PSSMLT's: more mutations
// (and so a larger bootstrap) give it the power against a 2 % bias.
const std::vector<ParityCase> kParityMltCases = {
    ParityCase{"cbox", {"pssmlt", "mmlt"}, 8, 32, 8, {{"mmlt", 96}}},
    ParityCase{"meshes", {"pssmlt", "mmlt"}, 8, 32, 8, {{"mmlt", 96}}},
    ParityCase{"rough", {"pssmlt", "mmlt"}, 8, 32, 8, {{"mmlt", 96}}},
    ParityCase{"textured", {"pssmlt", "mmlt"}, 8, 32, 8, {{"mmlt", 96}}},
    ParityCase{"door", {"pssmlt", "mmlt"}, 8, 256, 8, {{"mmlt", 1024}}}};
class ParityMlt : public ::testing::TestWithParam<ParityCase> {};
TEST_P(ParityMlt, MatchesMitsuba) { check_parity(GetParam(), test::On::OpenCL, test::kSanitizedSppDivisor); }
TEST_P(ParityMlt, MatchesMitsubaOnNative) { check_parity(GetParam(), test::On::Native, test::kSanitizedSppDivisor); }
INSTANTIATE_TEST_SUITE_P(SceneFiles, ParityMlt, ::testing::ValuesIn(kParityMltCases), parity_name);

namespace {

std::string make_dir(const std::string& name) {
  std::string d = ::testing::TempDir() + "/rf_dir_" + name;
  std::string cmd = "mkdir -p '" + d + "/fragments' '" + d + "/assets/meshes'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  return d;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kTetra = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

}  // namespace

// Mitsuba's camera without fov: a 50 mm lens on 36 x 24 mm film, measured on the diagonal
// (46.8 degrees); focal_length sets another lens.
TEST(SceneFiles, DefaultFieldOfViewIsMitsubas50mmLens) {
  for (auto [lens, mm] :
       {std::pair<const char*, double>{"", 50.0}, {"<string name=\"focal_length\" value=\"28mm\"/>", 28.0}}) {
    std::string text = std::string("<scene version=\"3.0.0\">\n<sensor type=\"perspective\">") + lens +
                       "<film type=\"hdrfilm\"><integer name=\"width\" value=\"300\"/><integer name=\"height\" "
                       "value=\"200\"/></film></sensor>\n<shape type=\"cube\"/>\n</scene>\n";
    Scene s = load_mitsuba_xml(write_temp(std::string("fov") + std::to_string(static_cast<int>(mm)), text));
    RfCamera c = make_camera(s.camera, 300, 200, s.filter);
    // the half diagonal of the image plane at distance 1 is tan(fov / 2) = sqrt(36^2 + 24^2) / (2 mm)
    double half_diag = std::sqrt(static_cast<double>(c.tan_x) * c.tan_x + static_cast<double>(c.tan_y) * c.tan_y);
    EXPECT_NEAR(half_diag, std::sqrt(36.0 * 36 + 24 * 24) / (2 * mm), 1e-5) << mm;
    EXPECT_NEAR(c.tan_x / c.tan_y, 1.5, 1e-5);
  }
}

namespace {

Scene camera_scene(const std::string& name, const std::string& sensor, const std::string& film) {
  return load_mitsuba_xml(write_temp(name,
                                     "<scene version=\"3.0.0\">\n<sensor type=\"perspective\">\n<float "
                                     "name=\"fov\" value=\"50\"/>\n<string name=\"fov_axis\" value=\"smaller\"/>\n" +
                                         sensor +
                                         "<film type=\"hdrfilm\"><integer name=\"width\" value=\"300\"/><integer "
                                         "name=\"height\" value=\"200\"/>" +
                                         film +
                                         "<rfilter type=\"box\"/></film></sensor>\n<shape "
                                         "type=\"cube\"/>\n</scene>\n"));
}

void expect_same_direction(float3 a, float3 b, const std::string& where) {
  EXPECT_NEAR(a.x, b.x, 2e-6f) << where;
  EXPECT_NEAR(a.y, b.y, 2e-6f) << where;
  EXPECT_NEAR(a.z, b.z, 2e-6f) << where;
}

}  // namespace

// A crop window is that window of the whole film (Mitsuba's hdrfilm crop_*): its pixel (x, y)
// looks where the film's pixel (x + offset) does, and a light path's connection lands there,
// with the importance of an image of the window's area (docs/estimators.md, "Camera window").
// The fov_axis "smaller" is resolved on the whole 300x200 film (y), not on the 120x80 window.
TEST(SceneFiles, CropWindowIsThatWindowOfTheFilm) {
  const std::string ppo =
      "<float name=\"principal_point_offset_x\" value=\"0.1\"/><float name=\"principal_point_offset_y\" "
      "value=\"-0.2\"/>";
  Scene whole = camera_scene("crop_whole", ppo, "");
  Scene crop = camera_scene("crop_window", ppo,
                            "<integer name=\"crop_offset_x\" value=\"30\"/><integer name=\"crop_offset_y\" "
                            "value=\"50\"/><integer name=\"crop_width\" value=\"120\"/><integer "
                            "name=\"crop_height\" value=\"80\"/>");
  EXPECT_EQ(crop.default_width, 120);
  EXPECT_EQ(crop.default_height, 80);
  const RfCamera f = make_camera(whole.camera, 300, 200, whole.filter);
  const RfCamera c = make_camera(crop.camera, 120, 80, crop.filter);
  for (float py = 0; py <= 80; py += 7.5f)
    for (float px = 0; px <= 120; px += 9.5f)
      expect_same_direction(camera_direction(&c, px, py), camera_direction(&f, px + 30, py + 50),
                            std::to_string(px) + "," + std::to_string(py));
  // --res 240x160: the window keeps its place, at twice the pixels
  const RfCamera c2 = make_camera(crop.camera, 240, 160, crop.filter);
  for (float p = 0; p <= 80; p += 10)
    expect_same_direction(camera_direction(&c2, 2 * p, 2 * p), camera_direction(&c, p, p), std::to_string(p));
  // the connection of a light path's vertex: the whole film's pixel, moved by the offset
  int inside = 0;
  for (int y = 0; y < 200; y += 3)
    for (int x = 0; x < 300; x += 3) {
      const float3 d = camera_direction(&f, x + 0.5f, y + 0.5f);
      RfCameraConnection kf = camera_connect_direction(&f, d, f4_xyz(f.pos), 0.5f);
      RfCameraConnection kc = camera_connect_direction(&c, d, f4_xyz(c.pos), 0.5f);
      ASSERT_TRUE(kf.valid);
      ASSERT_EQ(kf.px, static_cast<uint>(x));
      ASSERT_EQ(kf.py, static_cast<uint>(y));
      const bool in = x >= 30 && x < 150 && y >= 50 && y < 130;
      ASSERT_EQ(kc.valid != 0, in) << x << "," << y;
      if (!in) continue;
      ++inside;
      EXPECT_EQ(kc.px, static_cast<uint>(x - 30));
      EXPECT_EQ(kc.py, static_cast<uint>(y - 50));
      EXPECT_NEAR(kc.we / kf.we, (300.0 * 200.0) / (120.0 * 80.0), 1e-3);
    }
  EXPECT_EQ(inside, 40 * 27);
}

// Mitsuba's principal_point_offset_x/y (Blender's camera shift) moves the principal point in
// fractions of the film: film position (x, y) looks where (x + 0.1 W, y - 0.2 H) does without it.
TEST(SceneFiles, PrincipalPointOffsetShiftsTheImageByFractionsOfTheFilm) {
  Scene plain = camera_scene("ppo_plain", "", "");
  Scene shifted = camera_scene("ppo_shifted",
                               "<float name=\"principal_point_offset_x\" value=\"0.1\"/><float "
                               "name=\"principal_point_offset_y\" value=\"-0.2\"/>",
                               "");
  const RfCamera p = make_camera(plain.camera, 300, 200, plain.filter);
  const RfCamera s = make_camera(shifted.camera, 300, 200, shifted.filter);
  for (float y = 0; y <= 200; y += 12.5f)
    for (float x = 0; x <= 300; x += 12.5f)
      expect_same_direction(camera_direction(&s, x, y), camera_direction(&p, x + 30, y - 40),
                            std::to_string(x) + "," + std::to_string(y));
  // the view axis meets the image at the principal point, not at its centre
  expect_same_direction(camera_direction(&s, 120, 140), f4_xyz(s.w), "principal point");
}

// <rotate> builds Rodrigues' matrix from the axis as given (Mitsuba's, drjit's rotate): a
// non-unit axis scales as it turns. Normals follow that matrix too (Mitsuba takes a rotation
// for its own inverse transpose).
TEST(SceneFiles, RotationAboutANonUnitAxisIsMitsubas) {
  std::string text =
      "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<shape type=\"rectangle\">\n<transform "
      "name=\"to_world\"><rotate x=\"2\" y=\"0\" z=\"1\" angle=\"90\"/></transform>\n</shape>\n</scene>\n";
  Scene s = load_mitsuba_xml(write_temp("rotate", text));
  ASSERT_EQ(s.meshes.size(), 1u);
  const double k[3] = {2, 0, 1};  // c = 0, s = 1: R = k k^T + [k]x
  auto R = [&](float3 p) {
    double v[3] = {p.x, p.y, p.z}, r[3];
    const double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}};
    for (int i = 0; i < 3; ++i) {
      r[i] = 0;
      for (int j = 0; j < 3; ++j) r[i] += (k[i] * k[j] + K[i][j]) * v[j];
    }
    return float3{static_cast<float>(r[0]), static_cast<float>(r[1]), static_cast<float>(r[2])};
  };
  const float3 corners[4] = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  for (int i = 0; i < 4; ++i) {
    float3 e = R(corners[i]), p = s.meshes[0].positions[i];
    EXPECT_NEAR(p.x, e.x, 1e-5f);
    EXPECT_NEAR(p.y, e.y, 1e-5f);
    EXPECT_NEAR(p.z, e.z, 1e-5f);
  }
  // the length of the rotated x axis is not 1: the shape is scaled
  EXPECT_GT(length(s.meshes[0].positions[1] - s.meshes[0].positions[0]), 2.5f);
}

// Includes are found from the including file's folder; the assets they name are found from the
// main file's folder and its <path>s, not from the include's folder (as Mitsuba resolves them).
TEST(SceneFiles, IncludedFilesNameAssetsFromTheMainFilesSearchPath) {
  std::string d = make_dir("resolve");
  write_text(d + "/assets/meshes/tetra.obj", kTetra);
  write_text(d + "/fragments/shapes.xml",
             "<scene version=\"2.0.0\">\n<shape type=\"obj\">\n<string name=\"filename\" "
             "value=\"meshes/tetra.obj\"/>\n<ref id=\"late\"/>\n</shape>\n</scene>\n");
  write_text(d + "/main.xml",
             "<scene version=\"2.1.0\">\n<path value=\"assets\"/>\n<sensor type=\"perspective\"/>\n"
             "<include filename=\"fragments/shapes.xml\"/>\n<bsdf type=\"diffuse\" id=\"late\"/>\n</scene>\n");
  Scene s = load_mitsuba_xml(d + "/main.xml");  // and `late` is referenced before it is defined
  ASSERT_EQ(s.meshes.size(), 1u);
  EXPECT_EQ(s.meshes[0].indices.size(), 12u);
  // The same mesh next to the include only, not on the main file's search path: not found.
  std::string d2 = make_dir("resolve2");
  EXPECT_EQ(std::system(("mkdir -p '" + d2 + "/fragments/meshes'").c_str()), 0);
  write_text(d2 + "/fragments/meshes/tetra.obj", kTetra);
  write_text(d2 + "/fragments/shapes.xml",
             "<scene version=\"3.0.0\">\n<shape type=\"obj\">\n<string name=\"filename\" "
             "value=\"meshes/tetra.obj\"/>\n</shape>\n</scene>\n");
  write_text(d2 + "/main.xml",
             "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"/>\n<include filename=\"fragments/shapes.xml\"/>\n"
             "</scene>\n");
  try {
    load_mitsuba_xml(d2 + "/main.xml");
    ADD_FAILURE() << "an asset next to the include was found";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(d2 + "/fragments/shapes.xml:2:", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

// Spectra by wavelength become what Mitsuba 3.9.1's scalar_rgb makes of them
// (mi.spectrum_list_to_srgb, noted when this test was written): reflectances integrated under
// D65 and clamped to [0, 1], emission without D65; a constant emitter spectrum is Mitsuba's
// purple-ish white, a constant reflectance a grey.
TEST(SceneFiles, SpectraBecomeMitsubasRgb) {
  using mitsuba::SpectrumUse;
  auto near = [](float3 a, float3 b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
  };
  near(mitsuba::spectrum_value_to_rgb("400:0.78, 500:0.78, 600:0.78, 700:0.78", SpectrumUse::Reflectance),
       {0.776368f, 0.779809f, 0.776029f}, 2e-4f);
  near(mitsuba::spectrum_value_to_rgb("400:0, 500:8, 600:15.6, 700:18.4", SpectrumUse::Emission),
       {20.7108f, 10.8546f, 2.77115f}, 2e-3f);
  near(mitsuba::spectrum_value_to_rgb("1", SpectrumUse::Emission), {1.20479f, 0.948291f, 0.908916f}, 1e-5f);
  near(mitsuba::spectrum_value_to_rgb("0.5", SpectrumUse::Reflectance), {0.5f, 0.5f, 0.5f}, 0.0f);
}

// Definitions nothing refers to are skipped, with one warning each, even of kinds rayfilm has
// not (Mitsuba would not need them either); files of Mitsuba 0.x get Mitsuba's renames.
TEST(SceneFiles, UnusedDefinitionsAreSkippedAndOldFilesUpgraded) {
  std::string text =
      "<scene version=\"0.6.0\">\n<sensor type=\"perspective\"/>\n"
      "<texture type=\"volume\" id=\"smoke\"/>\n"
      "<bsdf type=\"diffuse\" id=\"paint\"><rgb name=\"diffuseReflectance\" value=\"0.2\"/></bsdf>\n"
      "<shape type=\"sphere\"><bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.33\"/></bsdf></shape>\n"
      "<emitter type=\"constant\"/>\n"
      "</scene>\n";
  std::string path = write_temp("upgrade", text);
  Scene s = load_mitsuba_xml(path);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0], path + ":3: <texture type=\"volume\" id=\"smoke\">: skipped, nothing refers to it");
  EXPECT_EQ(s.warnings[1], path + ":4: <bsdf type=\"diffuse\" id=\"paint\">: skipped, nothing refers to it");
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_NEAR(s.materials[0].ior, 1.33f / 1.000277f, 1e-5f);  // intIOR read as int_ior
}
