// Analytic scenes for the path tracer: the white furnace, a point light over a Lambertian
// plane, and determinism across thread counts.
#include "integrator/path_integrator.h"

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <tbb/global_control.h>

#include <cmath>
#include <numbers>

#include "scene/parser.h"
#include "scene/scene_builder.h"

namespace prism {
namespace {

std::unique_ptr<RenderScene> build(const std::string& text) {
  return build_render_scene(parse_scene_string(text, "test.pbrt"), [](const std::string& w) { ADD_FAILURE() << w; });
}

// Mean and standard error of the pixels' Y.
std::pair<double, double> mean_luminance(const Film& film) {
  double sum = 0.0, sum2 = 0.0;
  const int n = film.width() * film.height();
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const double v = film.mean(x, y).y;
      sum += v, sum2 += v * v;
    }
  const double mean = sum / n;
  return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

// Inside a closed sphere of albedo ρ that emits Le uniformly, radiance is Le/(1 − ρ).
TEST(PathIntegrator, WhiteFurnace) {
  for (float albedo : {0.0f, 0.5f, 0.8f}) {
    const auto scene = build(fmt::format(R"(
      LookAt 0 0 0  0 0 1  0 1 0
      Camera "perspective" "float fov" 60
      Film "rgb" "integer xresolution" 16 "integer yresolution" 16
      Integrator "path" "integer maxdepth" 200
      WorldBegin
      AreaLightSource "diffuse" "spectrum L" "stdillum-E" "bool twosided" true
      Material "diffuse" "float reflectance" {}
      Shape "sphere" "float radius" 5
    )", albedo));
    Film film(16, 16);
    RenderStats stats;
    render_path(*scene, {.samples_per_pixel = 64, .seed = 1, .max_depth = 200}, film, stats);
    const auto [mean, error] = mean_luminance(film);
    const double expected = 1.0 / (1.0 - albedo);  // L normalised to Y = 1
    EXPECT_NEAR(mean, expected, 4.0 * error + 0.002 * expected) << "albedo " << albedo;
  }
}

// A point light of intensity I at height h over a Lambertian plane of reflectance ρ: the point
// below it has irradiance E = I/h² and radiance ρE/π.
TEST(PathIntegrator, PointLightOverLambertianPlane) {
  const float h = 2.0f, rho = 0.6f;
  const auto scene = build(fmt::format(R"(
    LookAt 0 0.001 5  0 0 0  0 1 0
    Camera "perspective" "float fov" 0.2
    Film "rgb" "integer xresolution" 4 "integer yresolution" 4
    Integrator "path" "integer maxdepth" 1
    WorldBegin
    LightSource "point" "spectrum I" "stdillum-E" "point3 from" [0 0 {}]
    Material "diffuse" "float reflectance" {}
    Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point3 P" [-10 -10 0  10 -10 0  10 10 0  -10 10 0]
  )", h, rho));
  Film film(4, 4);
  RenderStats stats;
  render_path(*scene, {.samples_per_pixel = 16, .seed = 2, .max_depth = 1}, film, stats);
  const auto [mean, error] = mean_luminance(film);
  const double expected = rho / std::numbers::pi / (h * h);  // cos θ ≈ 1 in the narrow view
  // The remaining noise is the wavelength sampling's (ȳ/p over four visible-importance samples).
  EXPECT_NEAR(mean, expected, 4.0 * error + 1e-4 * expected);
  EXPECT_LT(error, 0.01 * expected);
}

TEST(PathIntegrator, SameImageWithOneAndTwoThreads) {
  const std::string text = R"(
    LookAt 0 1 3  0 1 0  0 1 0
    Camera "perspective" "float fov" 50
    Film "rgb" "integer xresolution" 24 "integer yresolution" 24
    Integrator "path"
    WorldBegin
    AttributeBegin
      AreaLightSource "diffuse" "spectrum L" "stdillum-F11"
      Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point3 P" [-0.3 1.9 -0.3  0.3 1.9 -0.3  0.3 1.9 0.3  -0.3 1.9 0.3]
    AttributeEnd
    Material "dielectric" "spectrum eta" "glass-SF11"
    Shape "sphere" "float radius" 0.5
    Material "diffuse" "rgb reflectance" [0.2 0.5 0.8]
    Shape "trianglemesh" "integer indices" [0 1 2 0 2 3] "point3 P" [-5 -0.5 -5  -5 -0.5 5  5 -0.5 5  5 -0.5 -5]
  )";
  const auto scene = build(text);
  Film one(24, 24), two(24, 24);
  RenderStats stats;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    render_path(*scene, {.samples_per_pixel = 4, .seed = 7, .max_depth = 6}, one, stats);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    render_path(*scene, {.samples_per_pixel = 4, .seed = 7, .max_depth = 6}, two, stats);
  }
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 24; ++x) {
      ASSERT_EQ(one.mean(x, y).x, two.mean(x, y).x);
      ASSERT_EQ(one.mean(x, y).y, two.mean(x, y).y);
    }
}

}  // namespace
}  // namespace prism
