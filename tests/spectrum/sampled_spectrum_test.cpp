#include "spectrum/sampled_spectrum.h"

#include <gtest/gtest.h>

#include <type_traits>

namespace prism {
namespace {

static_assert(std::is_trivially_copyable_v<SampledSpectrum<16>>);
static_assert(sizeof(SampledSpectrum<8>) == 8 * sizeof(float), "no hidden members: values only");
// Strong types: a spectrum is not made from a bare number implicitly.
static_assert(!std::is_convertible_v<float, SampledSpectrum<4>>);

TEST(SampledSpectrum, ElementwiseArithmetic) {
  SampledSpectrum<4> a(std::array<float, 4>{1, 2, 3, 4}), b(2.0f);
  const auto c = a * b + a - SampledSpectrum<4>(1.0f);
  EXPECT_EQ(c[0], 2.0f);
  EXPECT_EQ(c[3], 11.0f);
  EXPECT_EQ((a / 2.0f)[1], 1.0f);
  EXPECT_EQ(c.max_value(), 11.0f);
  EXPECT_EQ(c.min_value(), 2.0f);
  EXPECT_FLOAT_EQ(a.average(), 2.5f);
  EXPECT_TRUE(SampledSpectrum<4>().is_black());
  const auto q = safe_div(a, SampledSpectrum<4>(std::array<float, 4>{1, 0, 3, 0}));
  EXPECT_EQ(q[1], 0.0f);
  EXPECT_EQ(q[2], 1.0f);
}

TEST(SampledWavelengths, KeepOnlyFirstScalesThePdf) {
  SampledWavelengths<4> w;
  w.lambda = {400, 500, 600, 700};
  w.pdf = {0.01f, 0.01f, 0.01f, 0.01f};
  EXPECT_FALSE(w.secondaries_terminated());
  w.keep_only_first();
  EXPECT_TRUE(w.secondaries_terminated());
  EXPECT_FLOAT_EQ(w.pdf[0], 0.0025f);
  w.keep_only_first();  // idempotent
  EXPECT_FLOAT_EQ(w.pdf[0], 0.0025f);
}

}  // namespace
}  // namespace prism
