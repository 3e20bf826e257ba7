#pragma once
// The settings of the photon integrators (sppm, ppm), parsed from the scene's Integrator by the
// scene builder; see photon_tracer.h and sppm_integrator.h for what each means.
#include <cstdint>
#include <string>

#include "spectrum/wavelength_range.h"

namespace prism {

enum class WavelengthModel { single, multi, hero, hybrid };
enum class WavelengthSampling { uniform, light, lightvisual };
enum class Roulette { model_default, reflectance, max_reflectance, relative, jensen };

struct PhotonSettings {
  WavelengthModel model = WavelengthModel::single;
  WavelengthSampling sampling = WavelengthSampling::light;
  Roulette roulette = Roulette::model_default;  // see effective_roulette()
  int wavelength_count = 0;                     // multi, hero, hybrid: 4, 8, 16 or 32; 0: the model's default
  WavelengthRange band{380.0f, 780.0f};
  int max_depth = 5;
  // RGB rendering: every spectrum already reduced to R, G, B at pseudo-wavelengths 0, 1, 2 by the
  // scene builder; photons then carry those three components (the wavelength model is moot).
  bool rgb_mode = false;

  // The defaults by model. multi: reflectance roulette and 16 wavelengths (the paper's
  // traditional multi-wavelength photon). hero and hybrid: Eq. 2 and 4 wavelengths, which reach
  // a given error fastest in docs/paper-results.md (and hero's 4 are Wilkie et al.'s and pbrt-v4's).
  Roulette effective_roulette() const {
    if (roulette != Roulette::model_default) return roulette;
    return model == WavelengthModel::multi ? Roulette::reflectance : Roulette::relative;
  }
  int effective_wavelength_count() const {
    if (model == WavelengthModel::single) return 1;
    if (wavelength_count > 0) return wavelength_count;
    return model == WavelengthModel::multi ? 16 : 4;
  }
};

constexpr bool valid_wavelength_count(int n) { return n == 4 || n == 8 || n == 16 || n == 32; }

// Parses the Integrator's strings; throws InputError naming the valid values.
WavelengthModel parse_wavelength_model(const std::string& s);
WavelengthSampling parse_wavelength_sampling(const std::string& s);
Roulette parse_roulette(const std::string& s);

struct SppmSettings {
  PhotonSettings photons;
  std::string radius_mode = "global";  // global | local; ppm forces local with one eye pass
  bool single_eye_pass = false;        // ppm
  int photons_per_iteration = 100000;
  int iterations = 64;
  float initial_radius = 0.0f;     // 0: two pixel footprints at the median visible-point distance
  float alpha = 0.7f;
  float spectral_bandwidth = 10.0f;  // h₁ (nm) for visible points behind dispersion
  std::uint64_t seed = 0;
};

struct PhotonMapSettings {
  PhotonSettings photons;
  int photons_global = 200000;   // "photons"
  int photons_caustic = 200000;  // "causticphotons"
  int nearest = 50;
  float max_distance = 0.0f;     // "maxdist"; 0: 5% of the scene's bounding radius
  bool final_gather = true;
  int final_gather_samples = 16;
};

}  // namespace prism
