#pragma once
// Integrator "path": the spectral reference. Unbiased path tracing with next-event estimation and
// multiple importance sampling (power heuristic) between light and BSDF sampling, Russian
// roulette after three bounces.
//
// Wavelengths: four per camera sample, stratified in the visual-importance CDF (pbrt-v4's
// SampleVisible: u, u + ¼, … each mapped through the inverse CDF, so each is marginally
// ∝ the visual pdf); a dispersive interface keeps only the first (hero) wavelength. The film
// accumulates XYZ = ∫ L(λ) CMF(λ) dλ estimated from the four.
//
// Determinism: each (pixel, sample) has its own random stream hashed from the seed, so the image
// is the same whatever the thread count.
#include <atomic>
#include <cstdint>

#include "film/film.h"
#include "scene/render_scene.h"

namespace prism {

inline constexpr int kPathWavelengths = 4;

struct RenderStats {
  std::atomic<std::uint64_t> camera_rays{0}, rays{0};
  int samples_per_pixel = 0;
};

struct PathRenderOptions {
  int samples_per_pixel = 16;
  std::uint64_t seed = 0;
  int max_depth = 5;
};

// Renders the whole image into `film` (which must match the scene's film size).
void render_path(const RenderScene& scene, const PathRenderOptions& options, Film& film, RenderStats& stats);

// One radiance estimate along `ray` at the given wavelengths (exposed for tests).
SampledSpectrum<kPathWavelengths> path_radiance(const RenderScene& scene, Ray ray,
                                                SampledWavelengths<kPathWavelengths>& wavelengths, int max_depth,
                                                class Rng& rng, RenderStats& stats);

}  // namespace prism
