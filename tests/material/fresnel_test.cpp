// Fresnel reflectance, Snell refraction and the shading frame, against closed forms and values
// computed independently in double (complex) arithmetic.
#include "material/fresnel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "material/frame.h"
#include "spectrum/named_spectra.h"

namespace prism {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(FresnelDielectric, NormalIncidence) {
  for (float n : {1.33f, 1.5f, 1.7f, 2.4f}) {
    const float expected = ((n - 1.0f) / (n + 1.0f)) * ((n - 1.0f) / (n + 1.0f));
    EXPECT_NEAR(fresnel_dielectric(1.0f, n), expected, 1e-6f) << n;
    // From the dense side the normal-incidence reflectance is the same.
    EXPECT_NEAR(fresnel_dielectric(-1.0f, n), expected, 1e-6f) << n;
    EXPECT_NEAR(fresnel_dielectric(1.0f, 1.0f / n), expected, 1e-6f) << n;
  }
  EXPECT_NEAR(fresnel_dielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  EXPECT_EQ(fresnel_dielectric(0.7f, 1.0f), 0.0f);  // index matched: no interface
}

TEST(FresnelDielectric, BrewsterAngle) {
  for (double n : {1.33, 1.5, 1.9}) {
    const float cos_brewster = float(std::cos(std::atan(n)));  // tan θ_B = n
    const PolarisedReflectance r = fresnel_dielectric_polarised(cos_brewster, float(n));
    EXPECT_NEAR(r.p, 0.0f, 1e-7f) << n;
    // θi + θt = 90° there, so R_s = sin²(θi − θt) = cos²(2θ_B) = ((n² − 1)/(n² + 1))².
    const double rs = std::pow((n * n - 1.0) / (n * n + 1.0), 2.0);
    EXPECT_NEAR(r.s, rs, 1e-6) << n;
    EXPECT_NEAR(fresnel_dielectric(cos_brewster, float(n)), 0.5 * rs, 1e-6) << n;
    // Inside the glass, Brewster's angle is atan(1/n).
    EXPECT_NEAR(fresnel_dielectric_polarised(-float(std::cos(std::atan(1.0 / n))), float(n)).p, 0.0f, 1e-7f);
  }
}

TEST(FresnelDielectric, TotalInternalReflection) {
  const float n = 1.5f;
  const float critical = std::asin(1.0f / n);
  // Incident from inside (cos < 0), beyond the critical angle: everything is reflected.
  for (float theta : {critical + 0.01f, 1.0f, 1.3f, 1.57f}) {
    EXPECT_EQ(fresnel_dielectric(-std::cos(theta), n), 1.0f) << theta;
    EXPECT_EQ(fresnel_dielectric(std::cos(theta), 1.0f / n), 1.0f) << theta;
  }
  EXPECT_LT(fresnel_dielectric(-std::cos(critical - 0.01f), n), 1.0f);
  EXPECT_FALSE(refract(Vector3(std::sin(1.0f), 0.0f, -std::cos(1.0f)), Vector3(0, 0, 1), n, nullptr));
}

// R + T = 1, with T from the transmission amplitudes t_s, t_p and the beam-area factor
// η cos θt / cos θi (Born & Wolf Eq. 1.5.21–1.5.31), not as 1 − R.
TEST(FresnelDielectric, EnergyConservation) {
  for (double eta : {1.5, 1.0 / 1.5, 2.4}) {
    for (int j = 0; j <= 40; ++j) {
      const double cos_i = std::max(1e-3, j / 40.0);
      const double sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
      if (sin2_t >= 1.0) continue;
      const double cos_t = std::sqrt(1.0 - sin2_t);
      const double ts = 2.0 * cos_i / (cos_i + eta * cos_t), tp = 2.0 * cos_i / (eta * cos_i + cos_t);
      const double t = 0.5 * (eta * cos_t / cos_i) * (ts * ts + tp * tp);
      EXPECT_NEAR(fresnel_dielectric(float(cos_i), float(eta)) + t, 1.0, 2e-6) << eta << " " << cos_i;
    }
  }
}

// Born & Wolf Sec. 14.2 written with η² and w = √(η² − sin²θi) (no complex cos θt), in double:
// r_s = (cos θi − w)/(cos θi + w), r_p = (η² cos θi − w)/(η² cos θi + w).
double conductor_reference(double cos_i, std::complex<double> eta) {
  const std::complex<double> eta2 = eta * eta;
  const std::complex<double> w = std::sqrt(eta2 - (1.0 - cos_i * cos_i));
  const std::complex<double> rs = (cos_i - w) / (cos_i + w), rp = (eta2 * cos_i - w) / (eta2 * cos_i + w);
  return 0.5 * (std::norm(rs) + std::norm(rp));
}

TEST(FresnelConductor, GoldAt600nm) {
  const std::complex<float> gold(0.25f, 3.0f);  // Au near 600 nm
  // Normal incidence: ((n − 1)² + k²) / ((n + 1)² + k²) = 9.5625 / 10.5625.
  EXPECT_NEAR(fresnel_conductor(1.0f, gold), 9.5625 / 10.5625, 1e-6);
  EXPECT_NEAR(fresnel_conductor(1.0f, gold), 0.9053, 1e-4);
  for (double theta_deg : {0.0, 20.0, 45.0, 60.0, 75.0, 85.0, 89.0}) {
    const double cos_i = std::cos(theta_deg * kPi / 180.0);
    EXPECT_NEAR(fresnel_conductor(float(cos_i), gold), conductor_reference(cos_i, {0.25, 3.0}), 2e-6) << theta_deg;
    EXPECT_EQ(fresnel_conductor(-float(cos_i), gold), fresnel_conductor(float(cos_i), gold));
  }
  EXPECT_NEAR(fresnel_conductor(0.0f, gold), 1.0f, 1e-6f);  // grazing
}

TEST(FresnelConductor, ReducesToDielectricWithoutAbsorption) {
  for (float cos_i : {1.0f, 0.8f, 0.5f, 0.2f})
    EXPECT_NEAR(fresnel_conductor(cos_i, {1.5f, 0.0f}), fresnel_dielectric(cos_i, 1.5f), 1e-6f);
}

TEST(Refract, SnellBK7Dispersion) {
  const Spectrum bk7 = named_spectrum("glass-BK7");
  // SCHOTT N-BK7 catalogue indices at the F, d and C lines.
  const struct { float lambda, n_catalogue; } lines[] = {{486.1f, 1.52238f}, {587.6f, 1.51680f}, {656.3f, 1.51432f}};
  const double theta_i = kPi / 4.0;
  const Vector3 wi(float(std::sin(theta_i)), 0.0f, float(std::cos(theta_i)));  // towards the incoming light
  double previous = 0.0;
  for (const auto& line : lines) {
    const float n = bk7(line.lambda);
    EXPECT_NEAR(n, line.n_catalogue, 3e-5f) << line.lambda;
    float eta_out = 0.0f;
    const auto wt = refract(wi, Vector3(0, 0, 1), n, &eta_out);
    ASSERT_TRUE(wt);
    EXPECT_EQ(eta_out, n);
    EXPECT_NEAR(length(*wt), 1.0f, 1e-6f);
    EXPECT_LT(wt->z, 0.0f);
    EXPECT_LT(wt->x, 0.0f);  // continues across the normal
    const double theta_t = std::acos(-double(wt->z));
    EXPECT_NEAR(theta_t, std::asin(std::sin(theta_i) / double(n)), 2e-6) << line.lambda;
    EXPECT_GT(theta_t, previous) << "blue bends more than red";
    previous = theta_t;
  }
}

TEST(Refract, FromInsideInvertsEta) {
  const Vector3 wi = normalize(Vector3(0.3f, -0.2f, -0.9f));
  float eta_out = 0.0f;
  const auto wt = refract(wi, Vector3(0, 0, 1), 1.5f, &eta_out);
  ASSERT_TRUE(wt);
  EXPECT_FLOAT_EQ(eta_out, 1.0f / 1.5f);
  EXPECT_GT(wt->z, 0.0f);
  // Tangential components: sin θt = η sin θi, in the opposite azimuth.
  EXPECT_NEAR(wt->x, -1.5f * wi.x, 1e-6f);
  EXPECT_NEAR(wt->y, -1.5f * wi.y, 1e-6f);
  // And refracting back recovers wi.
  const auto back = refract(*wt, Vector3(0, 0, 1), 1.5f, nullptr);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->x, wi.x, 1e-6f);
  EXPECT_NEAR(back->y, wi.y, 1e-6f);
  EXPECT_NEAR(back->z, wi.z, 1e-6f);
}

TEST(Reflect, MirrorsAboutTheNormal) {
  const Vector3 wo = normalize(Vector3(0.3f, -0.4f, 0.8f));
  const Vector3 r = reflect(wo, Vector3(0, 0, 1));
  EXPECT_FLOAT_EQ(r.x, -wo.x);
  EXPECT_FLOAT_EQ(r.y, -wo.y);
  EXPECT_FLOAT_EQ(r.z, wo.z);
}

TEST(ShadingFrame, OrthonormalAndRoundTrips) {
  const Normal3 normals[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0.3f, -0.5f, 0.2f}, {-2.0f, 1.0f, -0.1f}};
  const Vector3 v(0.2f, -0.7f, 0.4f);
  for (const Normal3& normal : normals) {
    const ShadingFrame f = ShadingFrame::from_normal(normal);
    EXPECT_NEAR(length(f.s), 1.0f, 1e-6f);
    EXPECT_NEAR(length(f.t), 1.0f, 1e-6f);
    EXPECT_NEAR(length(f.n), 1.0f, 1e-6f);
    EXPECT_NEAR(dot(f.s, f.t), 0.0f, 1e-6f);
    EXPECT_NEAR(dot(f.s, f.n), 0.0f, 1e-6f);
    EXPECT_NEAR(dot(f.t, f.n), 0.0f, 1e-6f);
    const Vector3 c = cross(f.s, f.t);  // right-handed
    EXPECT_NEAR(dot(c, f.n), 1.0f, 1e-6f);
    const Vector3 n_local = f.to_local(normalize(to_vector(normal)));
    EXPECT_NEAR(n_local.z, 1.0f, 1e-6f);
    EXPECT_NEAR(n_local.x, 0.0f, 1e-6f);
    const Vector3 back = f.from_local(f.to_local(v));
    EXPECT_NEAR(back.x, v.x, 1e-6f);
    EXPECT_NEAR(back.y, v.y, 1e-6f);
    EXPECT_NEAR(back.z, v.z, 1e-6f);
  }
}

}  // namespace
}  // namespace prism
