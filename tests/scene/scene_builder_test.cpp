// Values that would poison a render or make no sense are errors naming the file and line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include "integrator/integrator.h"
#include "scene/parser.h"
#include "scene/scene_builder.h"
#include "../spectrum/test_support.h"

namespace prism {
namespace {

// Builds the scene (and its integrator); returns the error message, or "" when it builds.
std::string error_of(const std::string& directives, const std::string& world, const std::filesystem::path& file = "bad.pbrt") {
  try {
    const SceneDescription d = parse_scene_string(R"(
      LookAt 0 0 5  0 0 0  0 1 0
      )" + directives + R"(
      WorldBegin
      LightSource "point" "point3 from" [0 0 2]
      )" + world, file);
    const auto scene = build_render_scene(d, [](const std::string&) {});
    create_integrator(d, *scene, [](const std::string&) {});
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

const std::string kCamera = R"(Camera "perspective")";
const std::string kSphere = R"(Shape "sphere" "float radius" 1)";

TEST(SceneBuilder, BadValuesAreErrorsWithTheirLocation) {
  struct Case {
    std::string directives, world, expected;
  } cases[] = {
      {kCamera, "Material \"dielectric\" \"float eta\" 0\n" + kSphere, "bad.pbrt:6:29: dielectric \"eta\""},
      {kCamera, "Material \"dielectric\" \"spectrum eta\" [400 1.5 700 -0.5]\n" + kSphere, "bad.pbrt:6:29: dielectric \"eta\""},
      {R"(Camera "perspective" "float fov" 0)", kSphere, "bad.pbrt:3:28: camera \"fov\""},
      {R"(Camera "perspective" "float fov" 180)", kSphere, "camera \"fov\""},
      {R"(Camera "perspective" "float lensradius" -0.1)", kSphere, "bad.pbrt:3:28: camera \"lensradius\""},
      {kCamera, R"(Shape "sphere" "float radius" -1)", "bad.pbrt:6:22: sphere \"radius\""},
      {kCamera + "\nIntegrator \"sppm\" \"integer maxdepth\" -1", kSphere, "maxdepth: expected 0 or more"},
      {kCamera + "\nIntegrator \"photonmap\" \"integer maxdepth\" -2", kSphere, "maxdepth: expected 0 or more"},
      {kCamera + "\nSampler \"independent\" \"integer pixelsamples\" 0", kSphere, "pixelsamples"},
      {kCamera + "\nIntegrator \"sppm\" \"float spectralbandwidth\" 0", kSphere, "spectralbandwidth"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.directives, c.world);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.directives << " / " << c.world << ": \"" << e << "\"";
  }
  EXPECT_EQ(error_of(kCamera, "Material \"dielectric\" \"spectrum eta\" \"glass-BK7\"\n" + kSphere), "");
}

// NaN or infinite vertices (a binary PLY reads them as they are) would corrupt the geometry and
// the scene bounds that distant and infinite lights are sized by.
TEST(SceneBuilder, NonFiniteVerticesAreErrors) {
  std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float vertices[9] = {0, 0, 0, 1, 0, 0, 0, nan, 0};
  ply.append(reinterpret_cast<const char*>(vertices), sizeof(vertices));
  const unsigned char count = 3;
  const int indices[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(&count), 1);
  ply.append(reinterpret_cast<const char*>(indices), sizeof(indices));
  const prism::testing::TemporaryFile file("nan.ply", ply);
  const std::string e = error_of(kCamera, "Shape \"plymesh\" \"string filename\" \"" + file.path().string() + "\"");
  EXPECT_NE(e.find("plymesh: vertex 2 is not finite"), std::string::npos) << e;
}

TEST(SceneBuilder, ObjNormalIndicesOutOfRangeAreErrors) {
  const prism::testing::TemporaryFile file("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//7\n");
  const std::string e = error_of(kCamera, "Shape \"objmesh\" \"string filename\" \"" + file.path().string() + "\"");
  EXPECT_NE(e.find("out of range"), std::string::npos) << e;
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

// pbrt-v4 accepts singular transforms (a Scale 0 hides an object in an animation's frames): the
// object has no area and is not hit. Only where the inverse is needed is it an error.
TEST(SceneBuilder, SingularTransformsAreAcceptedWhereNothingNeedsTheirInverse) {
  const std::string mesh = R"(Shape "trianglemesh" "point3 P" [-1 -1 0 1 -1 0 0 1 0] "integer indices" [0 1 2]
                                "normal N" [0 0 1 0 0 1 0 0 1])";
  EXPECT_EQ(error_of(kCamera, "AttributeBegin Scale 0 0 0 " + mesh + " " + kSphere + " AttributeEnd"), "");
  EXPECT_EQ(error_of(kCamera, "AttributeBegin ConcatTransform [1 0 0 0 0 0 0 0 0 0 1 0 0 0 0 1] " + kSphere + " AttributeEnd"), "");
  EXPECT_EQ(error_of("Scale 1 0 1 " + kCamera, kSphere), "bad.pbrt:3:19: Camera: the camera transform is singular");
  const SceneDescription d = parse_scene_string(R"(LookAt 0 0 5  0 0 0  0 1 0 Camera "perspective" WorldBegin
    LightSource "point" "point3 from" [0 0 2]
    AttributeBegin Scale 0 1 1 )" + kSphere + R"( AttributeEnd
    )" + kSphere, "singular.pbrt");
  const auto scene = build_render_scene(d, [](const std::string& w) { ADD_FAILURE() << w; });
  EXPECT_EQ(scene->geometry.shape_count(), 1u);  // the flattened sphere is not there
}

// pbrt-v4 resolves relative file names against the main file's folder, also inside included
// files; prism does, and falls back to the including file's folder.
TEST(SceneBuilder, RelativePathsResolveAgainstTheMainFileFolderFirst) {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "prism-relative-paths";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "geometry");
  const auto write = [](const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; };
  write(root / "spd.spd", "400 1\n700 1\n");
  write(root / "geometry" / "spd.spd", "400 2\n700 2\n");
  write(root / "geometry" / "only-here.spd", "400 3\n700 3\n");
  // geometry/shapes.pbrt names "spd.spd" (found beside the main file, as pbrt-v4 does) and
  // "only-here.spd" (not there: found beside the including file).
  write(root / "geometry" / "shapes.pbrt", R"(LightSource "point" "spectrum I" "spd.spd"
    LightSource "point" "spectrum I" "only-here.spd")");
  write(root / "main.pbrt", R"(LookAt 0 0 5  0 0 0  0 1 0 Camera "perspective" WorldBegin Include "geometry/shapes.pbrt")");
  const SceneDescription d = parse_scene_file(root / "main.pbrt");
  ASSERT_EQ(d.lights.size(), 2u);
  EXPECT_FLOAT_EQ((*d.lights[0].params.get_spectrum("I", SpectrumKind::illuminant))(550.0f), 1.0f);
  EXPECT_FLOAT_EQ((*d.lights[1].params.get_spectrum("I", SpectrumKind::illuminant))(550.0f), 3.0f);
}

}  // namespace
}  // namespace prism
