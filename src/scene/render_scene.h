#pragma once
// The immutable scene the integrators render: committed Embree geometry, per-geometry material
// and area light, the lights with their power-proportional sampler, the camera and the film
// settings. Built from a SceneDescription by build_render_scene() (scene_builder.h).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/camera.h"
#include "film/film.h"
#include "geometry/embree_scene.h"
#include "light/light.h"
#include "material/material.h"
#include "spectrum/wavelength_sampling.h"

namespace prism {

struct FilmSettings {
  int width = 1280, height = 720;
  std::optional<SpectralBuckets> spectral;  // Film "spectral"
  std::string filename = "pbrt.exr";
  float iso = 100.0f, exposure_time = 1.0f;
  // pbrt-v4's imaging ratio for the default sensor: exposure · ISO / 100.
  float imaging_ratio() const { return exposure_time * iso / 100.0f; }
};

// What the scene's spectra were built for: spectral transport, or the paper's RGB rendering,
// where the builder reduced every spectrum to three linear-sRGB channels (Spectrum::rgb_channels)
// and integrators carry them as RgbChannels.
enum class Transport { spectral, rgb };

struct RenderScene {
  EmbreeScene geometry;
  std::vector<Material> materials;
  std::vector<int> material_of_geometry;    // by Embree geometry id
  std::vector<int> area_light_of_geometry;  // index into lights, or −1
  std::vector<Light> lights;
  std::vector<int> infinite_lights;  // indices of the infinite lights, seen by rays that escape (set by finalize)
  std::unique_ptr<LightSampler> light_sampler;
  CameraWavelengthSampler camera_wavelengths;  // set by finalize
  std::optional<PerspectiveCamera> camera;
  FilmSettings film;
  Transport transport = Transport::spectral;
  bool rgb() const { return transport == Transport::rgb; }

  // Commits the geometry and builds the light sampler; call once everything is added.
  void finalize();
};

}  // namespace prism
