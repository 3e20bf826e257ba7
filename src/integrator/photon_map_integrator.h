#pragma once
// Integrator "photonmap": Jensen's two-pass photon mapping (Jensen 1996; "Realistic Image
// Synthesis Using Photon Mapping", 2001), spectral: photons keep their wavelengths (see
// photon_tracer.h) and are stored with them.
//
// Pass 1 traces `photons` photons into the global maps and `causticphotons` into the caustic
// map (only L S+ D paths kept), each a kd-tree (Debian's nanoflann). Pass 2 renders: along the
// camera's specular chain emission is added; at the first diffuse or glossy point x, direct light
// by next-event estimation, caustics from the caustic map, and indirect light either from the
// indirect map at x, or — with "bool finalgather" — by gathering: "integer finalgathersamples"
// BSDF rays from x, through specular surfaces, to points y whose light (direct, caustic and
// indirect maps there) is estimated from photons. Density estimates use the k = "nearest"
// nearest photons within "maxdist" (a radius from the scene size when not given) on surfaces
// facing the same way, weighted by the eye throughput evaluated at each photon's wavelength.
//
// The estimate is consistent only as the photon counts grow: it is the classic biased method,
// kept for comparison with the progressive ones.
#include "film/film.h"
#include "integrator/photon_settings.h"
#include "integrator/render_control.h"
#include "scene/render_scene.h"

namespace prism {

struct PhotonMapStats {
  std::uint64_t stored_photons = 0, stored_caustic_photons = 0, photon_bounces = 0;
  std::size_t photon_bytes = 0;
};

void render_photon_map(const RenderScene& scene, const PhotonMapSettings& settings, int samples_per_pixel,
                       std::uint64_t seed, Film& film, RenderStats& stats, PhotonMapStats& map_stats,
                       const RenderControl& control = {});

}  // namespace prism
