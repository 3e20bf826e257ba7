#pragma once
// LayeredBxdf<W, Top, Bottom>: a dielectric interface (Top, smooth or rough) over an opaque base
// (Bottom: Lambertian for "coateddiffuse", a conductor for "coatedconductor"), with a slab of
// homogeneous medium between them: `thickness` in mean free paths (σt = 1), single-scattering
// albedo σs/σt and a Henyey–Greenstein phase function of asymmetry g. Two-sided: a pair of
// directions below the surface is mirrored above it. Reflection only (the base is opaque).
//
// The stochastic estimators of Guo, Hašan, Yan and Zhao 2018, "Position-free Monte Carlo
// simulation for arbitrary layered BSDFs" (ACM TOG 37(6)), in the form of pbrt-v4 Sec. 14.3:
//  - sample() follows one random walk: into the top (its reflection is returned as it is), then
//    through the medium (free flights, HG scattering), bouncing between base and top until it
//    leaves through the top or max_depth events have happened. Its weight f·|cos|/pdf is the
//    walk's throughput, an unbiased estimate.
//  - f() and pdf() are estimates from n_samples walks driven by an Rng seeded from the two
//    directions (deterministic, as in pbrt-v4): at every vertex inside the slab (base bounce or
//    medium scattering), the ways of leaving towards wi straight through the top, by two
//    strategies MIS-combined (power heuristic): a direction sampled from wi's side of the top,
//    and the vertex's own sampled direction. pdf() runs the walk of sample() and adds up the
//    density of its leaving at wi, so that its mean is the density sample() draws with (the χ²
//    tests rely on it; pbrt-v4 instead approximates it for MIS alone). The walk has no Russian
//    roulette, for that reason: its continuation would depend on throughput.
//  - The delta part: a smooth top's mirror reflection, and with a smooth conductor below it
//    (and a smooth top) the walks that stay specular, which all leave in the mirror direction.
//    f()/pdf() exclude it (bxdf.h); specular_f_cos() is its expected weight, in closed form
//    (the series R + T² F τ² Σ (R F τ²)^j, cut where the walk's max_depth cuts it); a specular
//    sample returns f = that weight over |cos| and pdf = its hero value over the walk's hero
//    weight, so that f·|cos|/pdf at the hero is the walk's own weight and every re-weighting at
//    other wavelengths (eye chains) has the right mean.
//  - sample() returns pdf = pdf()'s estimate for a non-specular direction (what MIS compares
//    with next-event estimation), f = weight·pdf/|cos| so that f·|cos|/pdf is the walk's weight.
//
// Not covered exactly: a smooth top over a smooth conductor with a scattering medium (albedo >
// 0): light that leaves a medium scattering event by the base's mirror and then the top is
// missed by f() and pdf() (as by pbrt-v4's estimator), though sample() produces it.
//
// pbrt-v4 compatibility (pbrt_exit_weights): with a rough top over a rough base, pbrt-v4's f()
// estimator weighs the way out along the vertex's own sampled direction with the top's density
// of wi given that direction (its arguments the other way round from the density with which the
// other way out produces it), over transmission-only densities, so the two weights do not sum to
// one and f() comes out above the walk sample() follows: ∫ f cos is 8–9 % above the albedo for
// coateddiffuse roughness 0.3, 5–7 % for 0.1, 5 % for a coat of 0.1 over a conductor of 0.3, up
// to 18 % for a coat of 0.02 over a conductor of 0.002; nothing with either layer smooth.
// pbrt-v4's images follow f() wherever they evaluate the BSDF (next-event estimation, delta
// lights above all) and sample() elsewhere. prism reproduces that by default, so that pbrt-v4
// scenes look as their authors saw them, and renders with its consistent estimator under
// `prism render --layered consistent`.
//
// Dispersion: the walk's directions depend on the top's η, so with a dispersive η sample()
// keeps the hero wavelength alone (as the dielectric does; see dielectric.h for why there), and
// f() runs one walk per wavelength at that wavelength's η.
#include <algorithm>
#include <cstdint>

#include "material/bxdf.h"
#include "material/fresnel.h"

namespace prism {

template <typename W, typename Top, typename Bottom>
struct LayeredBxdf {
  Top top;  // a DielectricBxdf<W>: its eta, rough, is_dispersive are read
  Bottom bottom;
  float thickness = 0.01f;
  SpectrumOf<W> albedo;
  float g = 0.0f;
  int max_depth = 10;
  int n_samples = 1;
  // pbrt-v4's evaluation (see below): f() weighs its two ways out of the slab as pbrt-v4's
  // LayeredBxDF::f does; sample() and pdf() are unchanged.
  bool pbrt_exit_weights = false;

  bool has_medium() const { return !albedo.is_black(); }
  bool bottom_specular() const { return bottom.flags() == BxdfFlags::specular; }
  BxdfFlags flags() const {
    if (!top.rough && bottom_specular() && !has_medium()) return BxdfFlags::specular;
    if (bottom.flags() == BxdfFlags::diffuse || has_medium()) return BxdfFlags::diffuse;
    return BxdfFlags::glossy;
  }
  bool direction_independent() const { return false; }
  SpectrumOf<W> f(const Vector3& wo, const Vector3& wi, TransportMode mode) const;
  float pdf(const Vector3& wo, const Vector3& wi) const;
  // The density multiple importance sampling weighs with. pdf() is a random estimate, and MIS
  // weights from independent estimates on the two strategies do not sum to one (the path tracer
  // came out 16% dark on a white coated ball in a furnace); any fixed function does (Veach 1997,
  // Sec. 9.2). The closer it is to the density sample() draws with, the lower the variance: a
  // walk reflects off the top first with the top's own density (exact here), and otherwise, with
  // probability about 1 − R(wo), leaves through the top spread like the base's lobe: cosine for a
  // diffuse base or a scattering slab; a glossy base's lobe seen through the top (its density at
  // the refracted directions), widened by a rough top's own lobe, half mixed with a cosine lobe.
  float mis_pdf(const Vector3& wo_in, const Vector3& wi_in) const {
    if (!bxdf::same_hemisphere(wo_in, wi_in)) return 0.0f;
    const bool flip = wo_in.z < 0.0f;
    const Vector3 wo = flip ? Vector3{wo_in.x, wo_in.y, -wo_in.z} : wo_in;
    const Vector3 wi = flip ? Vector3{wi_in.x, wi_in.y, -wi_in.z} : wi_in;
    const float eta = top.eta[0];
    const float reflected = top.pdf(wo, wi);
    const float transmitted = 1.0f - fresnel_dielectric(wo.z, eta);
    const float cosine = wi.z * bxdf::kInvPi;
    if (has_medium() || bottom.flags() == BxdfFlags::diffuse) return reflected + transmitted * cosine;
    float lobe = 0.0f;
    const Vector3 n{0.0f, 0.0f, 1.0f};
    if (const auto down_o = refract(wo, n, eta, nullptr), down_i = refract(wi, n, eta, nullptr); down_o && down_i) {
      const Vector3 up_i = -*down_i;  // leaving the base towards wi's refraction
      lobe = bottom.pdf(-*down_o, up_i) * wi.z / (eta * eta * up_i.z);
    }
    if (top.rough) lobe = std::max(lobe, reflected / std::max(1.0f - transmitted, 1e-3f));
    return reflected + transmitted * (0.5f * cosine + 0.5f * lobe);
  }
  std::optional<BsdfSample<W>> sample(const Vector3& wo, float u_lobe, std::array<float, 2> u, W& wavelengths,
                                      TransportMode mode) const;
  SpectrumOf<W> specular_f_cos(const Vector3& wo, const Vector3& wi, TransportMode mode) const;

  // The estimates of f and pdf from n_samples walks for wo, wi above the surface, with the
  // top `t` (a non-dispersive copy of the top at one η).
  struct Estimate {
    SpectrumOf<W> f;
    float pdf = 0.0f;
  };
  Estimate estimate(const Vector3& wo, const Vector3& wi, TransportMode mode, const Top& t) const;
  // The top with the η of wavelength k at every wavelength, no longer dispersive.
  Top top_at(int k) const;
  // The expected weight of the delta lobe for wo above the surface (see above).
  SpectrumOf<W> delta_weight(const Vector3& wo) const;
};

}  // namespace prism
