#pragma once
// The film: per pixel, the sum of XYZ estimates and their count (box filter), turned into linear
// RGB of a colour space on output; optionally, spectral buckets (Film "spectral") holding the
// mean spectral radiance over each band. Each pixel is written by one worker at a time.
#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

#include "film/image.h"
#include "spectrum/cie.h"
#include "spectrum/color_space.h"

namespace prism {

struct SpectralBuckets {
  int count = 16;
  float lambda_min = 360.0f, lambda_max = 830.0f;
};

inline constexpr int kMaxImageSize = 65536;  // pixels each way

class Film {
 public:
  Film(int width, int height, std::optional<SpectralBuckets> buckets = std::nullopt);
  int width() const { return width_; }
  int height() const { return height_; }

  // One camera sample's radiance at its wavelengths: adds its XYZ estimate (and, with buckets,
  // L(λᵢ)/pdf(λᵢ)/N to the bucket of each λᵢ, which estimates ∫ L over the bucket).
  template <int N>
  void add_sample(int x, int y, const SampledSpectrum<N>& L, const SampledWavelengths<N>& wavelengths) {
    add_xyz(x, y, sampled_to_xyz(L, wavelengths));
    if (bucket_count_ == 0) return;
    for (int i = 0; i < N; ++i)
      if (wavelengths.pdf[i] > 0.0f) add_spectral(x, y, bucket_of(wavelengths.lambda[i]), L[i] / (wavelengths.pdf[i] * float(N)));
  }
  // RGB transport: the sample's channels are linear sRGB.
  void add_sample(int x, int y, const SampledSpectrum<3>& L, const RgbChannels&) {
    add_xyz(x, y, RgbColorSpace::srgb().xyz_from_rgb({L[0], L[1], L[2]}));
  }
  // A sample's XYZ. A non-finite sample (NaN or infinite) counts as zero — one bad value would
  // spoil the pixel's sum for good — and is counted (nonfinite_samples).
  void add_xyz(int x, int y, const Xyz& xyz);
  std::uint64_t nonfinite_samples() const { return nonfinite_.load(); }
  // No sample has been added.
  bool empty() const;

  Xyz mean(int x, int y) const;
  // The mean XYZ of each pixel as the colour space's linear RGB, multiplied by scale.
  Image to_image(const RgbColorSpace& cs, float scale = 1.0f) const;
  bool has_buckets() const { return bucket_count_ > 0; }
  int bucket_count() const { return bucket_count_; }
  // The bucket holding λ, or −1 outside them.
  int bucket_of(float lambda) const;
  // Adds an estimate of ∫ L over bucket b (value = L(λ)/pdf(λ) for a sample in it); the pixel's
  // sample count advances only with add_xyz, so call this alongside it. b < 0 is ignored.
  void add_spectral(int x, int y, int b, float value);
  // Mean spectral radiance per bucket (per nm), multiplied by scale, at the buckets' centres.
  SpectralImage to_spectral_image(float scale = 1.0f) const;

 private:
  struct Pixel {
    double x = 0, y = 0, z = 0;
    double weight = 0;
  };
  std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width_) + std::size_t(x); }
  int width_, height_;
  std::vector<Pixel> pixels_;
  int bucket_count_ = 0;
  float bucket_min_ = 0.0f, bucket_width_ = 1.0f;
  std::vector<float> buckets_;  // bucket_count_ per pixel
  struct Counter {  // an atomic count that copies (films are returned by value)
    std::atomic<std::uint64_t> n{0};
    Counter() = default;
    Counter(const Counter& other) : n(other.n.load()) {}
    Counter& operator=(const Counter& other) {
      n.store(other.n.load());
      return *this;
    }
    std::uint64_t load() const { return n.load(); }
    void fetch_add(std::uint64_t v, std::memory_order order) { n.fetch_add(v, order); }
  } nonfinite_;
};

}  // namespace prism
