#include "material/coated_conductor.h"

#include <algorithm>

#include "material/instantiate.h"
#include "material/layered_impl.h"

namespace prism {

template <typename W>
CoatedConductorBxdf<W> CoatedConductorMaterial::bxdf(const W& wavelengths) const {
  const DielectricMaterial coat{interface_eta, interface_alpha_x, interface_alpha_y};
  DielectricBxdf<W> top = coat.bxdf(wavelengths);
  for (int i = 0; i < W::size; ++i)
    if (top.eta[i] == 0.0f) top.eta[i] = 1.0f;
  ConductorBxdf<W> base = conductor.bxdf(wavelengths);
  // Relative to the coating, at each wavelength (the walk's directions use the hero's η; a
  // dispersive coating keeps the hero alone).
  for (int i = 0; i < W::size; ++i) base.eta[i] /= top.eta[i], base.k[i] /= top.eta[i];
  SpectrumOf<W> a = albedo.sample(wavelengths);
  for (int i = 0; i < W::size; ++i) a[i] = std::clamp(a[i], 0.0f, 1.0f);
  return {top, base, std::max(thickness, 1e-7f), a, g, std::max(max_depth, 1), std::max(n_samples, 1)};
}

#define PRISM_COATED_CONDUCTOR(W)                                                \
  template struct LayeredBxdf<W, DielectricBxdf<W>, ConductorBxdf<W>>;          \
  template CoatedConductorBxdf<W> CoatedConductorMaterial::bxdf<W>(const W&) const;
PRISM_FOR_EACH_TRANSPORT(PRISM_COATED_CONDUCTOR)

}  // namespace prism
