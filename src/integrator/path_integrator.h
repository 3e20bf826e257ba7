#pragma once
// Integrator "path": the spectral reference. Unbiased path tracing with next-event estimation and
// multiple importance sampling (power heuristic) between light and BSDF sampling, Russian
// roulette after three bounces.
//
// Wavelengths: four per camera sample, stratified in the CDF of the scene's camera wavelength
// sampler (pbrt-v4's SampleVisible: u, u + ¼, … each mapped through the inverse CDF, so each is
// marginally distributed by it): the visual-importance pdf, mixed with the lights' emission lines
// when there are any, so that a low-pressure sodium lamp is seen at all. A dispersive interface
// keeps only the first (hero) wavelength. The film accumulates XYZ = ∫ L(λ) CMF(λ) dλ estimated
// from the four.
//
// RGB mode (the paper's RGB rendering): the scene builder has reduced every spectrum to three
// values, read at the pseudo-wavelengths 0, 1, 2 (R, G, B), and the same code path transports
// three components; the film takes them as linear sRGB.
//
// Determinism: each (pixel, sample) has its own random stream hashed from the seed, so the image
// is the same whatever the thread count.
#include <cstdint>

#include "film/film.h"
#include "integrator/render_control.h"
#include "scene/render_scene.h"
#include "util/random.h"

namespace prism {

inline constexpr int kPathWavelengths = 4;

struct PathRenderOptions {
  int samples_per_pixel = 16;
  std::uint64_t seed = 0;
  int max_depth = 5;
};

// Renders into `film` (which must match the scene's film size), one pass per sample per pixel.
void render_path(const RenderScene& scene, const PathRenderOptions& options, Film& film, RenderStats& stats,
                 const RenderControl& control = {});

// One radiance estimate along `ray` at the given wavelengths (exposed for tests).
template <int N>
SampledSpectrum<N> path_radiance(const RenderScene& scene, Ray ray, SampledWavelengths<N>& wavelengths, int max_depth,
                                 Rng& rng, RenderStats& stats);

}  // namespace prism
