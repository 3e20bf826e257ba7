// The materials' BSDFs: the sampling contract (f·|cos|/pdf), the dispersion hook on the
// wavelengths, spectral tinting by conductors, and the radiance/importance asymmetry.
#include "material/material.h"
#include "bsdf_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "material/fresnel.h"
#include "spectrum/named_spectra.h"

namespace prism {
namespace {

using testing::evaluate;
using testing::is_specular;
using testing::pdf;
using testing::sample;

constexpr float kInvPi = std::numbers::inv_pi_v<float>;

template <int N>
SampledWavelengths<N> wavelengths(const std::array<float, N>& lambda, float pdf = 1.0f / 470.0f) {
  SampledWavelengths<N> w;
  w.lambda = lambda;
  w.pdf.fill(pdf);
  return w;
}

template <typename W>
float weight(const BsdfSample<W>& s, int i) {
  return s.f[i] * std::abs(s.wi.z) / s.pdf;
}

const Vector3 kWo = normalize(Vector3(0.3f, 0.2f, 0.9f));

TEST(Material, IsSpecular) {
  EXPECT_FALSE(is_specular(DiffuseMaterial{Spectrum::constant(0.5f)}));
  EXPECT_TRUE(is_specular(ConductorMaterial{Spectrum::constant(0.2f), Spectrum::constant(3.0f), {}}));
  EXPECT_TRUE(is_specular(DielectricMaterial{Spectrum::constant(1.5f)}));
  EXPECT_FALSE(DielectricMaterial{Spectrum::constant(1.5f)}.dispersive());
  EXPECT_TRUE(DielectricMaterial{named_spectrum("glass-BK7")}.dispersive());
}

TEST(Diffuse, EvaluateIsReflectanceOverPiOnWosSide) {
  const Material m = DiffuseMaterial{Spectrum::piecewise_linear({400.0f, 700.0f}, {0.2f, 0.8f})};
  auto w = wavelengths<4>({400.0f, 500.0f, 600.0f, 700.0f});
  const Vector3 wi = normalize(Vector3(-0.5f, 0.1f, 0.4f));
  const SampledSpectrum<4> f = evaluate(m, kWo, wi, w, TransportMode::radiance);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(f[i], (0.2f + 0.2f * i) * kInvPi, 1e-6f);
  EXPECT_NEAR(pdf(m, kWo, wi, w), wi.z * kInvPi, 1e-7f);
  // Two-sided: both below is fine, opposite sides is zero.
  EXPECT_NEAR(evaluate(m, -kWo, -wi, w, TransportMode::importance)[0], 0.2f * kInvPi, 1e-6f);
  EXPECT_TRUE(evaluate(m, kWo, -wi, w, TransportMode::radiance).is_black());
  EXPECT_EQ(pdf(m, kWo, -wi, w), 0.0f);
}

TEST(Diffuse, SampleAgreesWithEvaluateAndPdf) {
  const Material m = DiffuseMaterial{Spectrum::constant(0.6f)};
  auto w = wavelengths<8>({400, 450, 500, 550, 600, 650, 700, 750});
  const auto before = w;
  for (const Vector3& wo : {kWo, -kWo}) {
    for (float u0 : {0.1f, 0.5f, 0.93f}) {
      const auto s = sample(m, wo, 0.5f, {u0, 0.37f}, w, TransportMode::radiance);
      ASSERT_TRUE(s);
      EXPECT_FALSE(s->specular);
      EXPECT_GT(s->wi.z * wo.z, 0.0f);
      EXPECT_NEAR(length(s->wi), 1.0f, 1e-5f);
      EXPECT_NEAR(s->pdf, pdf(m, wo, s->wi, w), 1e-6f);
      const auto f = evaluate(m, wo, s->wi, w, TransportMode::radiance);
      for (int i = 0; i < 8; ++i) {
        EXPECT_FLOAT_EQ(s->f[i], f[i]);
        EXPECT_NEAR(weight(*s, i), 0.6f, 1e-5f);  // the furnace identity, sample by sample
      }
    }
  }
  EXPECT_EQ(w.pdf, before.pdf);
  EXPECT_FALSE(sample(m, Vector3(1, 0, 0), 0.5f, {0.3f, 0.3f}, w, TransportMode::radiance));  // grazing wo
}

TEST(Conductor, GoldMirrorTintsEachWavelengthByItsOwnFresnel) {
  const Spectrum eta = named_spectrum("metal-Au-eta"), k = named_spectrum("metal-Au-k");
  const Material gold = ConductorMaterial{eta, k, {}};
  auto w = wavelengths<4>({450.0f, 650.0f, 550.0f, 600.0f});
  const auto before = w;
  const auto s = sample(gold, kWo, 0.5f, {0.5f, 0.5f}, w, TransportMode::radiance);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->specular);
  EXPECT_EQ(s->pdf, 1.0f);
  EXPECT_FLOAT_EQ(s->wi.x, -kWo.x);
  EXPECT_FLOAT_EQ(s->wi.y, -kWo.y);
  EXPECT_FLOAT_EQ(s->wi.z, kWo.z);
  for (int i = 0; i < 4; ++i) {
    const float lambda = w.lambda[i];
    EXPECT_NEAR(weight(*s, i), fresnel_conductor(kWo.z, {eta(lambda), k(lambda)}), 1e-6f) << lambda;
  }
  // Gold: red reflected far better than blue (about 0.95 vs 0.4 at near-normal incidence).
  EXPECT_GT(weight(*s, 1), 0.9f);
  EXPECT_LT(weight(*s, 0), 0.5f);
  EXPECT_EQ(w.pdf, before.pdf) << "a conductor is not dispersive in direction";
  EXPECT_TRUE(evaluate(gold, kWo, s->wi, w, TransportMode::radiance).is_black());
  EXPECT_EQ(pdf(gold, kWo, s->wi, w), 0.0f);
}

TEST(Dielectric, NonDispersiveKeepsAllWavelengths) {
  const Material glass = DielectricMaterial{Spectrum::constant(1.5f)};
  auto w = wavelengths<4>({450.0f, 500.0f, 600.0f, 700.0f});
  const auto before = w;
  const float r = fresnel_dielectric(kWo.z, 1.5f);
  for (float u_lobe : {0.01f, 0.99f}) {
    const auto s = sample(glass, kWo, u_lobe, {0.5f, 0.5f}, w, TransportMode::importance);
    ASSERT_TRUE(s);
    EXPECT_TRUE(s->specular);
    const bool reflected = u_lobe < r;
    EXPECT_EQ(s->wi.z > 0.0f, reflected);
    EXPECT_NEAR(s->pdf, reflected ? r : 1.0f - r, 1e-6f);
    for (int i = 0; i < 4; ++i) {
      EXPECT_GT(s->f[i], 0.0f);
      EXPECT_FLOAT_EQ(s->f[i], s->f[0]);
      EXPECT_NEAR(weight(*s, i), 1.0f, 1e-5f);  // R/R or T/T
    }
  }
  EXPECT_EQ(w.pdf, before.pdf);
  EXPECT_FALSE(w.secondaries_terminated());
}

TEST(Dielectric, DispersiveTerminatesSecondaries) {
  const Spectrum bk7 = named_spectrum("glass-BK7");
  const Material glass = DielectricMaterial{bk7};
  const float p = 1.0f / 470.0f;
  for (float u_lobe : {0.01f, 0.99f}) {  // reflection and transmission both separate wavelengths
    auto w = wavelengths<4>({450.0f, 500.0f, 600.0f, 700.0f}, p);
    const auto s = sample(glass, kWo, u_lobe, {0.5f, 0.5f}, w, TransportMode::radiance);
    ASSERT_TRUE(s);
    EXPECT_TRUE(w.secondaries_terminated());
    EXPECT_FLOAT_EQ(w.pdf[0], p / 4.0f);  // the hero now stands for all four estimators
    for (int i = 1; i < 4; ++i) {
      EXPECT_EQ(w.pdf[i], 0.0f);
      EXPECT_EQ(s->f[i], 0.0f);
    }
    EXPECT_EQ(w.lambda[0], 450.0f);
    const float n0 = bk7(450.0f), r0 = fresnel_dielectric(kWo.z, n0);
    if (u_lobe < r0) {
      EXPECT_NEAR(s->pdf, r0, 1e-6f);
      EXPECT_NEAR(weight(*s, 0), 1.0f, 1e-5f);
    } else {
      EXPECT_NEAR(s->pdf, 1.0f - r0, 1e-6f);
      const auto wt = refract(kWo, Vector3(0, 0, 1), n0, nullptr);  // the hero wavelength's direction
      ASSERT_TRUE(wt);
      EXPECT_NEAR(s->wi.x, wt->x, 1e-6f);
      EXPECT_NEAR(s->wi.y, wt->y, 1e-6f);
      EXPECT_NEAR(s->wi.z, wt->z, 1e-6f);
      EXPECT_NEAR(weight(*s, 0), 1.0f / (n0 * n0), 1e-5f);  // radiance: T/T · 1/η²
    }
    // A second dispersive event does not divide the pdf again.
    const auto again = sample(glass, s->wi, 0.5f, {0.5f, 0.5f}, w, TransportMode::radiance);
    ASSERT_TRUE(again);
    EXPECT_FLOAT_EQ(w.pdf[0], p / 4.0f);
    EXPECT_GT(again->f[0], 0.0f);
    EXPECT_EQ(again->f[1], 0.0f);
  }
  // With one wavelength there is nothing to terminate.
  auto w1 = wavelengths<1>({550.0f}, p);
  ASSERT_TRUE(sample(glass, kWo, 0.99f, {0.5f, 0.5f}, w1, TransportMode::radiance));
  EXPECT_EQ(w1.pdf[0], p);
}

// Expected throughput over the lobe choice: R·(R/R) + T·(T/T) = 1 for importance; the
// transmitted part is scaled by 1/η² for radiance, η relative to wo's side.
TEST(Dielectric, LobeWeightsConserveEnergyAndScaleRadiance) {
  const float n = 1.5f;
  const Material glass = DielectricMaterial{Spectrum::constant(n)};
  for (const Vector3& wo : {kWo, -kWo, normalize(Vector3(0.1f, 0.0f, -1.0f)), normalize(Vector3(0.9f, 0.0f, 0.1f))}) {
    auto w = wavelengths<4>({450.0f, 550.0f, 650.0f, 700.0f});
    const auto reflected = sample(glass, wo, 0.0f, {0, 0}, w, TransportMode::importance);
    const auto transmitted = sample(glass, wo, 0.999999f, {0, 0}, w, TransportMode::importance);
    const auto transmitted_radiance = sample(glass, wo, 0.999999f, {0, 0}, w, TransportMode::radiance);
    ASSERT_TRUE(reflected && transmitted && transmitted_radiance);
    EXPECT_NEAR(reflected->pdf + transmitted->pdf, 1.0f, 1e-6f);
    EXPECT_NEAR(reflected->pdf * weight(*reflected, 1) + transmitted->pdf * weight(*transmitted, 1), 1.0f, 1e-5f);
    const float eta_rel = wo.z > 0.0f ? n : 1.0f / n;
    EXPECT_NEAR(transmitted_radiance->f[2] / transmitted->f[2], 1.0f / (eta_rel * eta_rel), 1e-5f);
    EXPECT_TRUE(evaluate(glass, wo, transmitted->wi, w, TransportMode::radiance).is_black());
    EXPECT_EQ(pdf(glass, wo, transmitted->wi, w), 0.0f);
  }
  // Beyond the critical angle inside the glass, everything reflects.
  const Vector3 inside = normalize(Vector3(0.9f, 0.0f, -0.2f));
  auto w = wavelengths<4>({450.0f, 550.0f, 650.0f, 700.0f});
  const auto tir = sample(glass, inside, 0.999f, {0, 0}, w, TransportMode::radiance);
  ASSERT_TRUE(tir);
  EXPECT_LT(tir->wi.z, 0.0f);
  EXPECT_EQ(tir->pdf, 1.0f);
  EXPECT_NEAR(weight(*tir, 0), 1.0f, 1e-6f);
}

}  // namespace
}  // namespace prism
