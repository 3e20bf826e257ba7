#pragma once
// Integrators "sppm" and "ppm": progressive photon mapping with photons that carry their own
// wavelengths (photon_tracer.h).
//
// Photon wavelength policy (STYLE.md §4, DESIGN-NOTES §1–3): photons keep the wavelengths the
// model gave them; a visible point stores its eye path so that its throughput can be evaluated
// at any photon wavelength: the specular chain from the camera (material, cos θ, lobe and lobe
// probability per vertex; Fresnel is recomputed per photon wavelength, so a point seen in a gold
// mirror is tinted by gold's Fresnel at each photon's wavelength, exactly), and the BSDF at the
// point itself. Photons add XYZ = Σ W(λ) f(λ) Φ(λ) CMF(λ) / pdf(λ) to the visible point.
//
// Seen through dispersive glass, an eye path is valid for one wavelength only: it collapses to
// its hero wavelength λₑ, and a photon of wavelength λ contributes with a spectral box kernel
// 1/(2h) for |λ − λₑ| < h, h shrinking with the radius (h ∝ r), a further dimension of the
// density estimate that stays consistent (DESIGN-NOTES §3, second option).
//
// Radius: "global" (the default of sppm) is Knaus & Zwicker 2011's probabilistic PPM: pass i
// uses r_i² = r₁² Π_{k<i} (k + α)/(k + 1), every pass is an independent estimate, and the image
// is their mean — passes can run anywhere and be merged by summing. "local" is Hachisuka &
// Jensen 2009's per-pixel statistics (N, R, τ), and "ppm" is Hachisuka et al. 2008: one eye pass,
// fixed hit points, the same statistics. Light seen directly (emitters on the camera's specular
// chain) is added by the eye pass at the camera's wavelengths; all other light comes by photons.
//
// Determinism: photons are traced in fixed chunks whose deposits are merged in chunk order, so
// images do not depend on the thread count.
#include <cstdint>
#include <string>

#include "film/film.h"
#include "integrator/photon_tracer.h"
#include "integrator/render_control.h"
#include "scene/render_scene.h"

namespace prism {

struct SppmStats {
  std::uint64_t photons = 0, photon_bounces = 0, deposits = 0, visible_points = 0;
  std::size_t bytes_per_visible_point = 0;
  float initial_radius = 0.0f, final_radius = 0.0f;
  // Wall time of each phase, summed over passes: eye pass, visible-point grid, photon tracing with
  // the gather into visible points (one loop: a photon deposits as it goes), and the merge of the
  // deposits with the pass's estimate.
  double eye_seconds = 0.0, grid_seconds = 0.0, photon_seconds = 0.0, estimate_seconds = 0.0;
};

// Renders into film; progress and stopping as RenderControl says.
void render_sppm(const RenderScene& scene, const SppmSettings& settings, Film& film, RenderStats& stats,
                 SppmStats& sppm_stats, const RenderControl& control = {});

}  // namespace prism
