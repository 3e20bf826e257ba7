#include "spectrum/spectrum.h"

#include <gtest/gtest.h>

#include "spectrum/cie.h"
#include "util/error.h"

namespace prism {
namespace {

TEST(Spectrum, TabulatedInterpolatesAndExtrapolates) {
  const Spectrum zero = Spectrum::tabulated(400.0f, 10.0f, {1.0f, 3.0f, 5.0f});
  EXPECT_FLOAT_EQ(zero(405.0f), 2.0f);
  EXPECT_FLOAT_EQ(zero(420.0f), 5.0f);
  EXPECT_EQ(zero(399.0f), 0.0f);
  EXPECT_EQ(zero(421.0f), 0.0f);
  const Spectrum clamp = Spectrum::tabulated(400.0f, 10.0f, {1.0f, 3.0f, 5.0f}, Extrapolation::clamp);
  EXPECT_EQ(clamp(300.0f), 1.0f);
  EXPECT_EQ(clamp(900.0f), 5.0f);
}

TEST(Spectrum, PiecewiseLinearInterpolates) {
  const Spectrum s = Spectrum::piecewise_linear({400.0f, 410.0f, 450.0f}, {0.0f, 1.0f, 0.0f});
  EXPECT_FLOAT_EQ(s(405.0f), 0.5f);
  EXPECT_FLOAT_EQ(s(430.0f), 0.5f);
  EXPECT_FLOAT_EQ(s(450.0f), 0.0f);
  EXPECT_EQ(s(460.0f), 0.0f);
  EXPECT_FLOAT_EQ(s.max_value(), 1.0f);
}

TEST(Spectrum, RejectsBadTabulations) {
  EXPECT_THROW(Spectrum::piecewise_linear({400.0f, 400.0f}, {1.0f, 1.0f}), InputError);
  EXPECT_THROW(Spectrum::piecewise_linear({400.0f}, {1.0f}), InputError);
  EXPECT_THROW(Spectrum::tabulated(400.0f, 0.0f, {1.0f, 2.0f}), InputError);
  EXPECT_THROW(Spectrum::blackbody(-5.0f), InputError);
}

TEST(Spectrum, SampleMatchesPointEvaluation) {
  const Spectrum s = Spectrum::blackbody(3000.0f);
  SampledWavelengths<8> w;
  for (int i = 0; i < 8; ++i) w.lambda[i] = 380.0f + 50.0f * float(i), w.pdf[i] = 1.0f;
  const SampledSpectrum<8> v = s.scaled(2.0f).sample(w);
  for (int i = 0; i < 8; ++i) EXPECT_FLOAT_EQ(v[i], 2.0f * s(w.lambda[i]));
}

TEST(Spectrum, BlackbodyPeaksAtOneAtWiensWavelength) {
  const Spectrum s = Spectrum::blackbody(5000.0f);
  const float peak = 2.897771955e6f / 5000.0f;
  EXPECT_NEAR(s(peak), 1.0f, 1e-5f);
  EXPECT_LT(s(peak - 20.0f), 1.0f);
  EXPECT_LT(s(peak + 20.0f), 1.0f);
}

TEST(Spectrum, ProductKeepsLinesWeighted) {
  const Spectrum lamp(spectra::Constant{1.0f}, 1.0f, {{500.0f, 2.0f}});
  const Spectrum filter = Spectrum::tabulated(400.0f, 200.0f, {0.0f, 1.0f});  // 0.5 at 500 nm
  const Spectrum product = lamp.multiplied_by(filter);
  ASSERT_EQ(product.lines().size(), 1u);
  EXPECT_FLOAT_EQ(product.lines()[0].power, 1.0f);
  EXPECT_FLOAT_EQ(product(500.0f), 0.5f);
}

}  // namespace
}  // namespace prism
