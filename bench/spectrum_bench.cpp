// Micro-benchmarks of the spectral hot path: evaluating spectra at sampled wavelengths,
// drawing wavelengths, and the per-colour RGB upsampling solve (scene-load cost).
#include <benchmark/benchmark.h>

#include <random>

#include "spectrum/cie.h"
#include "spectrum/named_spectra.h"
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

}  // namespace
}  // namespace prism
