#pragma once
// Material "coatedconductor" (pbrt-v4's CoatedConductorMaterial): a dielectric coating
// (interface.eta, interface.*roughness) over a conductor (conductor.eta and conductor.k, or
// `reflectance` in pbrt-v4's artist mode; conductor.*roughness), with the medium slab of
// "coateddiffuse" between them; the layered random walk of layered.h. The conductor's η + ik is
// relative to the coating: divided by the coating's η (as pbrt-v4 does). Defaults are pbrt-v4's.
//
// Flags: specular when coating and conductor are both smooth and the slab holds no medium (every
// walk leaves in the mirror direction); diffuse with a scattering medium; glossy otherwise.
#include <optional>

#include "material/conductor.h"
#include "material/dielectric.h"
#include "material/layered.h"
#include "spectrum/named_spectra.h"

namespace prism {

template <typename W>
using CoatedConductorBxdf = LayeredBxdf<W, DielectricBxdf<W>, ConductorBxdf<W>>;

struct CoatedConductorMaterial {
  Roughness interface_roughness;
  Spectrum interface_eta = Spectrum::constant(1.5f);
  FloatTexture thickness = 0.01f;
  FloatTexture g = 0.0f;
  SpectrumTexture albedo = Spectrum::constant(0.0f);
  int max_depth = 10;
  int n_samples = 1;
  bool pbrt_exit_weights = false;  // f() as pbrt-v4 evaluates it (layered.h)
  // The conductor, as ConductorMaterial (its reflectance: artist mode).
  ConductorMaterial conductor{named_spectrum("metal-Cu-eta"), named_spectrum("metal-Cu-k"), Roughness{}};

  bool dispersive() const { return DielectricMaterial{interface_eta}.dispersive(); }
  bool textured() const {
    return interface_roughness.textured() || !thickness.is_constant() || !g.is_constant() || !albedo.is_constant() ||
           conductor.textured();
  }
  template <typename W>
  using Bxdf = CoatedConductorBxdf<W>;
  template <typename W>
  CoatedConductorBxdf<W> bxdf(const TextureContext& texture, const W& wavelengths) const;
};

}  // namespace prism
