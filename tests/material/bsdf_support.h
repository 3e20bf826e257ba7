#pragma once
// The material tests work in the local shading frame: a material's Bsdf built with the identity
// frame, so that world and local directions coincide.
#include "material/material.h"

namespace prism::testing {

template <typename W>
Bsdf<W> local_bsdf(const Material& m, const W& w) {
  return make_bsdf(m, TextureContext{}, ShadingFrame::identity(), w);
}
template <typename W>
SpectrumOf<W> evaluate(const Material& m, const Vector3& wo, const Vector3& wi, const W& w, TransportMode mode) {
  return local_bsdf(m, w).f(wo, wi, mode);
}
template <typename W>
float pdf(const Material& m, const Vector3& wo, const Vector3& wi, const W& w) {
  return local_bsdf(m, w).pdf(wo, wi);
}
template <typename W>
std::optional<BsdfSample<W>> sample(const Material& m, const Vector3& wo, float u_lobe, std::array<float, 2> u, W& w,
                                    TransportMode mode) {
  return local_bsdf(m, w).sample(wo, u_lobe, u, w, mode);
}
inline bool is_specular(const Material& m) {
  SampledWavelengths<1> w;
  w.lambda[0] = 550.0f, w.pdf[0] = 1.0f;
  return local_bsdf(m, w).is_specular();
}

}  // namespace prism::testing
