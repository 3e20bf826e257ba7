#include "material/fresnel.h"

#include <algorithm>
#include <cmath>

namespace prism {

PolarisedReflectance fresnel_dielectric_polarised(float cos_theta_i, float eta) {
  cos_theta_i = std::clamp(cos_theta_i, -1.0f, 1.0f);
  if (cos_theta_i < 0.0f) {  // incident from the far side: swap the media
    eta = 1.0f / eta;
    cos_theta_i = -cos_theta_i;
  }
  // Snell: sin²θt = sin²θi / η².
  const float sin2_theta_i = std::max(0.0f, 1.0f - cos_theta_i * cos_theta_i);
  const float sin2_theta_t = sin2_theta_i / (eta * eta);
  if (sin2_theta_t >= 1.0f) return {1.0f, 1.0f};  // total internal reflection
  const float cos_theta_t = std::sqrt(1.0f - sin2_theta_t);
  // Fresnel amplitude coefficients (Born & Wolf Eq. 1.5.20, divided through by n_i):
  //   r_s = (cos θi − η cos θt) / (cos θi + η cos θt),  r_p = (η cos θi − cos θt) / (η cos θi + cos θt).
  const float r_s = (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
  const float r_p = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
  return {r_s * r_s, r_p * r_p};
}

float fresnel_dielectric(float cos_theta_i, float eta) {
  return fresnel_dielectric_polarised(cos_theta_i, eta).unpolarised();
}

float fresnel_conductor(float cos_theta_i, std::complex<float> eta) {
  using complex = std::complex<float>;
  cos_theta_i = std::min(std::abs(cos_theta_i), 1.0f);
  const float sin2_theta_i = 1.0f - cos_theta_i * cos_theta_i;
  // Complex Snell: sin²θt = sin²θi / η²; the principal square root picks the wave that decays
  // into the metal (Im cos θt > 0 for k > 0).
  const complex sin2_theta_t = sin2_theta_i / (eta * eta);
  const complex cos_theta_t = std::sqrt(complex(1.0f) - sin2_theta_t);
  const complex r_s = (cos_theta_i - eta * cos_theta_t) / (cos_theta_i + eta * cos_theta_t);
  const complex r_p = (eta * cos_theta_i - cos_theta_t) / (eta * cos_theta_i + cos_theta_t);
  return 0.5f * (std::norm(r_s) + std::norm(r_p));  // |r|² per polarisation, averaged
}

std::optional<Vector3> refract(const Vector3& wi, const Vector3& n, float eta, float* eta_out) {
  float cos_theta_i = dot(n, wi);
  Vector3 normal = n;
  if (cos_theta_i < 0.0f) {  // wi on the far side: swap the media
    eta = 1.0f / eta;
    cos_theta_i = -cos_theta_i;
    normal = -normal;
  }
  const float sin2_theta_i = std::max(0.0f, 1.0f - cos_theta_i * cos_theta_i);
  const float sin2_theta_t = sin2_theta_i / (eta * eta);
  if (sin2_theta_t >= 1.0f) return std::nullopt;
  const float cos_theta_t = std::sqrt(1.0f - sin2_theta_t);
  // pbrt-v4 Eq. 9.3: wt = −wi/η + (cos θi/η − cos θt) n.
  if (eta_out) *eta_out = eta;
  return -wi / eta + (cos_theta_i / eta - cos_theta_t) * normal;
}

}  // namespace prism
