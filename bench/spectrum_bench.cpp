// Micro-benchmarks of the spectral hot path: evaluating spectra at sampled wavelengths,
// drawing wavelengths, the per-colour RGB upsampling solve (scene-load cost) and the per-texel
// RGB → spectrum table lookup (image textures).
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "spectrum/cie.h"
#include "spectrum/named_spectra.h"
#include "spectrum/rgb_spectrum_table.h"
#include "spectrum/rgb_to_spectrum.h"
#include "spectrum/wavelength_sampling.h"

namespace prism {
namespace {

template <int N>
void BM_SampleTabulated(benchmark::State& state) {
  const Spectrum d65 = named_spectrum("stdillum-D65");
  SampledWavelengths<N> w;
  for (int i = 0; i < N; ++i) w.lambda[i] = 380.0f + 400.0f * float(i) / N, w.pdf[i] = 1.0f / 400.0f;
  for (auto _ : state) {
    benchmark::DoNotOptimize(d65.sample(w));
    w.lambda[0] += 1e-3f;
  }
  state.SetItemsProcessed(state.iterations() * N);
}
BENCHMARK(BM_SampleTabulated<4>);
BENCHMARK(BM_SampleTabulated<16>);

void BM_SampleWavelengthFromSpectrum(benchmark::State& state) {
  const SpectrumWavelengthSampler sampler(named_spectrum("stdillum-F11"));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto _ : state) benchmark::DoNotOptimize(sampler.sample(u(rng)));
}
BENCHMARK(BM_SampleWavelengthFromSpectrum);

void BM_FitSigmoidPolynomial(benchmark::State& state) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (auto _ : state) benchmark::DoNotOptimize(fit_sigmoid_polynomial({u(rng), u(rng), u(rng)}, RgbColorSpace::srgb()));
}
BENCHMARK(BM_FitSigmoidPolynomial);

// A texel's RGB to its spectrum at the path's 4 wavelengths: table lookup (trilinear
// interpolation of coefficients) and sigmoid evaluation; the wavelengths move each iteration as
// a path's do. Texels cycle through 4096 colours (48 KB): with argument 0 uniformly random over
// the cube, so that nearly every lookup touches a different part of the 9 MB table (the worst
// case: cache misses), with argument 1 a random walk of small steps, as neighbouring texels of
// an image are.
template <typename RgbSpectrum>
void BM_RgbTexelToSampledSpectrum(benchmark::State& state) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f), step(-0.01f, 0.01f);
  std::vector<Rgb> texels(4096);
  Rgb walk{0.5f, 0.4f, 0.3f};
  auto wrap = [](float v) { return v < 0.0f ? v + 1.0f : (v > 1.0f ? v - 1.0f : v); };
  for (Rgb& t : texels) {
    if (state.range(0) == 0) {
      t = {u(rng), u(rng), u(rng)};
    } else {
      walk = {wrap(walk.r + step(rng)), wrap(walk.g + step(rng)), wrap(walk.b + step(rng))};
      t = walk;
    }
  }
  const RgbToSpectrumTable& table = RgbToSpectrumTable::srgb();
  SampledWavelengths<4> w;
  for (int i = 0; i < 4; ++i) w.lambda[i] = 400.0f + 100.0f * float(i), w.pdf[i] = 1.0f / 400.0f;
  std::size_t i = 0;
  for (auto _ : state) {
    const RgbSpectrum s(texels[i++ & 4095], table);
    benchmark::DoNotOptimize(s.sample(w));
    for (float& l : w.lambda) l = l < 780.0f ? l + 0.37f : l - 400.0f;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RgbTexelToSampledSpectrum<RgbAlbedoSpectrum>)->Arg(0)->Arg(1);
BENCHMARK(BM_RgbTexelToSampledSpectrum<RgbUnboundedSpectrum>)->Arg(0)->Arg(1);
BENCHMARK(BM_RgbTexelToSampledSpectrum<RgbIlluminantSpectrum>)->Arg(0)->Arg(1);

}  // namespace
}  // namespace prism
