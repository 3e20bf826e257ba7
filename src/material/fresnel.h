#pragma once
// Fresnel reflectance of smooth interfaces, and the specular directions that go with it.
// Conventions follow pbrt-v4 (Pharr, Jakob & Humphreys, 4th ed., Sec. 9.3–9.5): cos θi is
// measured against the normal on the incident side's reference hemisphere, η = n_t / n_i is the
// relative index of refraction, and every direction points away from the surface.
#include <complex>
#include <optional>

#include "geometry/vector.h"

namespace prism {

// Reflectance of the two linear polarisations: s (perpendicular to the plane of incidence) and
// p (parallel to it).
struct PolarisedReflectance {
  float s = 0.0f;
  float p = 0.0f;
  float unpolarised() const { return 0.5f * (s + p); }
};

// Dielectric–dielectric interface, exact (Born & Wolf, Principles of Optics, Sec. 1.5.2;
// pbrt-v4 Eq. 9.4–9.5). cos_theta_i < 0 means incidence from the other side: η is inverted and
// the cosine flipped. Total internal reflection gives 1 for both polarisations.
PolarisedReflectance fresnel_dielectric_polarised(float cos_theta_i, float eta);
// Unpolarised reflectance, (R_s + R_p) / 2.
float fresnel_dielectric(float cos_theta_i, float eta);

// Dielectric–conductor interface with complex relative index η = n + ik, exact (Born & Wolf
// Sec. 14.2; pbrt-v4 Sec. 9.5): the amplitude equations of a dielectric with the complex
// cos θt = √(1 − sin²θi / η²), worked out in real arithmetic. Conductors are opaque, so only
// |cos θi| matters.
float fresnel_conductor(float cos_theta_i, std::complex<float> eta);

// Mirror reflection of wo about n: −wo + 2 (wo·n) n (pbrt-v4 Eq. 9.1).
inline Vector3 reflect(const Vector3& wo, const Vector3& n) { return -wo + 2.0f * dot(wo, n) * n; }

// Snell's law, η sin θt = sin θi (pbrt-v4 Sec. 9.3, Eq. 9.2–9.3): the direction transmitted
// through an interface with unit normal n and relative index η = n_t / n_i when wi lies on n's
// side. When wi is on the other side, η is inverted and n flipped. Returns nullopt on total
// internal reflection; otherwise the relative index actually used (η or 1/η) goes to *eta_out
// when eta_out is not null.
std::optional<Vector3> refract(const Vector3& wi, const Vector3& n, float eta, float* eta_out);

}  // namespace prism
