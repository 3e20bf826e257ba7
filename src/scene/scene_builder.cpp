#include "scene/scene_builder.h"

#include <cmath>
#include <fmt/format.h>

#include "scene/ply.h"
#include "spectrum/cie.h"
#include "spectrum/color_space.h"
#include "spectrum/named_spectra.h"

namespace prism {
namespace {

using Warn = std::function<void(const std::string&)>;

void report_unused(const EntityBase& e, const Warn& warn) {
  e.params.report_unused([&](const FileLocation& where, const std::string& message) {
    warn(fmt::format("{}: {} (of \"{}\")", where.to_string(), message, e.type));
  });
}

[[noreturn]] void unsupported(const EntityBase& e, const char* kind, const char* supported) {
  throw InputError(e.where, fmt::format("unsupported {} \"{}\": expected one of {}", kind, e.type, supported));
}

// pbrt-v4's light normalisation: a spectrum given as "spectrum"/"blackbody" is divided by its
// luminance ∫ s ȳ dλ, so that scale 1 means 1 nit; an "rgb" emission already has its white at
// Y = 1 (rgb_illuminant_spectrum), which is pbrt's normalisation of its illuminant part.
Spectrum emission(const ParameterList& params, const char* name) {
  const Parameter* p = params.find(name);
  Spectrum s = p ? *params.get_spectrum(name, SpectrumKind::illuminant) : RgbColorSpace::srgb().illuminant();
  if (p && p->type == ParameterType::rgb) return s;
  const float y = spectrum_to_xyz(s).y;
  if (!(y > 0.0f)) throw InputError(p ? p->where : FileLocation{}, fmt::format("\"{}\": emission with no luminance", name));
  return s.scaled(1.0f / y);
}

Material make_material(const MaterialEntity& m, const Warn& warn) {
  Material material;
  if (m.type == "diffuse") {
    material = DiffuseMaterial{m.params.get_spectrum("reflectance", SpectrumKind::reflectance).value_or(Spectrum::constant(0.5f))};
  } else if (m.type == "conductor") {
    if (m.params.get_float("roughness", 0.0f) > 0.0f || m.params.get_float("uroughness", 0.0f) > 0.0f ||
        m.params.get_float("vroughness", 0.0f) > 0.0f)
      warn(fmt::format("{}: conductor roughness is not supported yet; rendered smooth", m.where.to_string()));
    material = ConductorMaterial{m.params.get_spectrum("eta", SpectrumKind::unbounded).value_or(named_spectrum("metal-Cu-eta")),
                                 m.params.get_spectrum("k", SpectrumKind::unbounded).value_or(named_spectrum("metal-Cu-k"))};
  } else if (m.type == "dielectric") {
    if (m.params.get_float("roughness", 0.0f) > 0.0f)
      warn(fmt::format("{}: dielectric roughness is not supported yet; rendered smooth", m.where.to_string()));
    material = DielectricMaterial{m.params.get_spectrum("eta", SpectrumKind::unbounded).value_or(Spectrum::constant(1.5f))};
  } else {
    unsupported(m, "material", "diffuse, conductor, dielectric");
  }
  report_unused(m, warn);
  return material;
}

std::shared_ptr<TriangleMesh> make_mesh(const ShapeEntity& shape, const Transform& render_from_object,
                                        const std::filesystem::path& base_folder) {
  TriangleMeshData data;
  if (shape.type == "trianglemesh") {
    data.p = shape.params.get_point3s("P");
    data.n = shape.params.get_normals("N");
    data.indices = shape.params.get_ints("indices");
    shape.params.get_point2s("uv");
    if (data.indices.empty() && data.p.size() == 3) data.indices = {0, 1, 2};
  } else {
    const std::string filename = shape.params.get_string("filename", "");
    if (filename.empty()) throw InputError(shape.where, "plymesh: expected a \"string filename\"");
    const Parameter* p = shape.params.find("filename");
    std::filesystem::path path(filename);
    if (path.is_relative()) path = std::filesystem::path(p->where.file).parent_path() / path;
    if (!std::filesystem::exists(path)) throw InputError(p->where, fmt::format("plymesh: no such file {}", path.string()));
    data = read_ply(path);
  }
  if (data.p.empty() || data.indices.empty() || data.indices.size() % 3 != 0)
    throw InputError(shape.where, fmt::format("{}: expected \"point3 P\" and a multiple of 3 \"integer indices\"", shape.type));
  if (!data.n.empty() && data.n.size() != data.p.size())
    throw InputError(shape.where, fmt::format("{}: expected one normal per vertex", shape.type));
  auto mesh = std::make_shared<TriangleMesh>();
  for (const Point3& p : data.p) mesh->positions.push_back(render_from_object(p));
  for (const Normal3& n : data.n) mesh->normals.push_back(normalize(render_from_object(n)));
  const bool flip = shape.reverse_orientation != render_from_object.swaps_handedness();
  for (std::size_t i = 0; i < data.indices.size(); i += 3) {
    for (std::size_t k = 0; k < 3; ++k)
      if (data.indices[i + k] < 0 || std::size_t(data.indices[i + k]) >= data.p.size())
        throw InputError(shape.where, fmt::format("{}: vertex index {} out of range", shape.type, data.indices[i + k]));
    mesh->indices.push_back(std::uint32_t(data.indices[i]));
    mesh->indices.push_back(std::uint32_t(data.indices[flip ? i + 2 : i + 1]));
    mesh->indices.push_back(std::uint32_t(data.indices[flip ? i + 1 : i + 2]));
  }
  return mesh;
}

void add_shape(RenderScene& scene, const SceneDescription& d, const ShapeEntity& shape, const Transform& render_from_object,
               const std::vector<int>& material_index, const Warn& warn) {
  unsigned geometry = 0;
  if (shape.type == "sphere") {
    const float radius = shape.params.get_float("radius", 1.0f);
    const Vector3 ex = render_from_object(Vector3(1, 0, 0)), ey = render_from_object(Vector3(0, 1, 0)),
                  ez = render_from_object(Vector3(0, 0, 1));
    const float sx = length(ex), sy = length(ey), sz = length(ez);
    if (std::abs(sx - sy) > 1e-4f * sx || std::abs(sx - sz) > 1e-4f * sx)
      throw InputError(shape.where, "sphere: non-uniform scaling is not supported");
    for (const char* p : {"zmin", "zmax", "phimax"})
      if (shape.params.has(p)) {
        shape.params.get_float(p, 0.0f);  // read, so that it is reported here rather than as unused
        warn(fmt::format("{}: sphere \"{}\" is not supported; a full sphere is rendered", shape.where.to_string(), p));
      }
    geometry = scene.geometry.add_sphere(
        {render_from_object(Point3(0, 0, 0)), radius * sx, shape.reverse_orientation != render_from_object.swaps_handedness()});
  } else if (shape.type == "trianglemesh" || shape.type == "plymesh") {
    geometry = scene.geometry.add_triangle_mesh(make_mesh(shape, render_from_object, d.base_folder));
  } else {
    unsupported(shape, "shape", "sphere, trianglemesh, plymesh");
  }
  report_unused(shape, warn);
  scene.material_of_geometry.push_back(material_index[std::size_t(std::max(shape.material, 0))]);
  scene.area_light_of_geometry.push_back(-1);
  if (shape.area_light >= 0) {
    const AreaLightEntity& a = d.area_lights[std::size_t(shape.area_light)];
    if (a.type != "diffuse") unsupported(a, "area light", "diffuse");
    if (a.params.has("power")) throw InputError(a.params.find("power")->where, "area light \"power\" is not supported yet; use \"scale\"");
    const Spectrum L = emission(a.params, "L").scaled(a.params.get_float("scale", 1.0f));
    const bool two_sided = a.params.get_bool("twosided", false);
    report_unused(a, warn);
    scene.area_light_of_geometry.back() = int(scene.lights.size());
    scene.lights.push_back(make_area_light(L, two_sided, geometry, scene.geometry));
  }
}

}  // namespace

std::unique_ptr<RenderScene> build_render_scene(const SceneDescription& d, const Warn& warn) {
  for (const std::string& w : d.warnings) warn(w);
  auto scene = std::make_unique<RenderScene>();

  // Film and sampler.
  if (d.film.type != "rgb" && d.film.type != "spectral")
    unsupported(d.film, "film", "rgb, spectral");
  scene->film.width = d.film.params.get_int("xresolution", 1280);
  scene->film.height = d.film.params.get_int("yresolution", 720);
  scene->film.filename = d.film.params.get_string("filename", "pbrt.exr");
  scene->film.iso = d.film.params.get_float("iso", 100.0f);
  if (scene->film.width <= 0 || scene->film.height <= 0)
    throw InputError(d.film.where, "film: expected positive xresolution and yresolution");
  report_unused(d.film, warn);
  scene->integrator.samples_per_pixel = d.sampler.params.get_int("pixelsamples", 16);
  report_unused(d.sampler, warn);

  // Integrator.
  if (d.integrator.type == "volpath" || d.integrator.type == "path") {
    // Without an Integrator directive pbrt-v4 uses volpath: the same as path when there are no media.
    if (d.integrator.type == "volpath" && !d.integrator.where.file.empty()) warn(fmt::format("{}: integrator \"volpath\" rendered by \"path\" (no media yet)", d.integrator.where.to_string()));
    scene->integrator.type = "path";
  } else {
    unsupported(d.integrator, "integrator", "path");
  }
  scene->integrator.max_depth = d.integrator.params.get_int("maxdepth", 5);
  scene->integrator.mode = d.integrator.params.get_string("mode", "spectral");
  if (scene->integrator.mode != "spectral")
    throw InputError(d.integrator.params.find("mode")->where, "integrator mode \"rgb\" is not implemented yet; expected \"spectral\"");
  report_unused(d.integrator, warn);

  // Camera.
  if (!d.camera) throw InputError(FileLocation{d.base_folder.string()}, "the scene has no Camera");
  if (d.camera->type != "perspective") unsupported(*d.camera, "camera", "perspective");
  PerspectiveCameraSettings cs;
  cs.fov_degrees = d.camera->params.get_float("fov", 90.0f);
  cs.lens_radius = d.camera->params.get_float("lensradius", 0.0f);
  cs.focal_distance = d.camera->params.get_float("focaldistance", 1e6f);
  if (const auto w = d.camera->params.get_floats("screenwindow"); w.size() == 4) cs.screen_window = {w[0], w[1], w[2], w[3]};
  report_unused(*d.camera, warn);
  scene->camera.emplace(d.camera->camera_from_world, cs, scene->film.width, scene->film.height);

  // Materials, shapes (with their area lights), instances, lights.
  std::vector<int> material_index;
  for (const MaterialEntity& m : d.materials) {
    material_index.push_back(int(scene->materials.size()));
    scene->materials.push_back(make_material(m, warn));
  }
  for (const ShapeEntity& shape : d.shapes) add_shape(*scene, d, shape, shape.render_from_object, material_index, warn);
  for (const InstanceUse& use : d.instance_uses)
    for (const InstanceDefinition& def : d.instances)
      if (def.name == use.name)
        for (const ShapeEntity& shape : def.shapes)
          add_shape(*scene, d, shape, use.render_from_instance * shape.render_from_object, material_index, warn);
  for (const LightEntity& l : d.lights) {
    if (l.type != "point") unsupported(l, "light", "point (and area lights through AreaLightSource)");
    if (l.params.has("power")) throw InputError(l.params.find("power")->where, "light \"power\" is not supported yet; use \"scale\"");
    const Spectrum I = emission(l.params, "I").scaled(l.params.get_float("scale", 1.0f));
    const Point3 from = l.params.get_point3("from", Point3(0, 0, 0));
    report_unused(l, warn);
    scene->lights.push_back(PointLight{l.render_from_light(from), I});
  }
  scene->finalize();
  return scene;
}

}  // namespace prism
