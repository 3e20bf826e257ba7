#include "film/film.h"

#include <cmath>
#include <fmt/format.h>

#include "util/error.h"
#include "util/memory.h"

namespace prism {

Film::Film(int width, int height, std::optional<SpectralBuckets> buckets) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize)
    throw InputError(fmt::format("image size {}×{}: expected 1 to {} pixels each way", width, height, kMaxImageSize));
  if (buckets && (buckets->count < 1 || buckets->count > 1000 || !(buckets->lambda_max > buckets->lambda_min)))
    throw InputError(fmt::format("spectral film: expected 1–1000 buckets over an increasing band, got {} over {}–{} nm",
                                 buckets->count, buckets->lambda_min, buckets->lambda_max));
  // The sums, the buckets, and the image made from them at the end.
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  const std::uint64_t per_pixel = sizeof(Pixel) + sizeof(Rgb) + (buckets ? std::uint64_t(buckets->count) * 2 * sizeof(float) : 0);
  check_fits_in_memory(pixels * per_pixel, fmt::format("a {}×{} film", width, height));
  pixels_.resize(std::size_t(pixels));
  if (buckets) {
    bucket_count_ = buckets->count;
    bucket_min_ = buckets->lambda_min;
    bucket_width_ = (buckets->lambda_max - buckets->lambda_min) / float(buckets->count);
    buckets_.assign(pixels_.size() * std::size_t(bucket_count_), 0.0f);
  }
}

void Film::add_xyz(int x, int y, const Xyz& xyz) {
  Pixel& p = pixels_[index(x, y)];
  p.weight += 1.0;
  if (!is_finite(xyz)) {
    nonfinite_.fetch_add(1, std::memory_order_relaxed);  // counted as a zero sample
    return;
  }
  p.x += xyz.x, p.y += xyz.y, p.z += xyz.z;
}

bool Film::empty() const {
  for (const Pixel& p : pixels_)
    if (p.weight > 0.0) return false;
  return true;
}

int Film::bucket_of(float lambda) const {
  if (bucket_count_ == 0) return -1;
  const int b = int(std::floor((lambda - bucket_min_) / bucket_width_));
  return b >= 0 && b < bucket_count_ ? b : -1;
}

void Film::add_spectral(int x, int y, int b, float value) {
  if (b < 0 || b >= bucket_count_) return;
  if (!std::isfinite(value)) {
    nonfinite_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  buckets_[index(x, y) * std::size_t(bucket_count_) + std::size_t(b)] += value;
}

Xyz Film::mean(int x, int y) const {
  const Pixel& p = pixels_[index(x, y)];
  if (p.weight == 0.0) return {};
  return {float(p.x / p.weight), float(p.y / p.weight), float(p.z / p.weight)};
}

Image Film::to_image(const RgbColorSpace& cs, float scale) const {
  Image image(width_, height_);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const Rgb c = cs.rgb_from_xyz(mean(x, y));
      image.set_pixel(x, y, {c.r * scale, c.g * scale, c.b * scale});
    }
  return image;
}

SpectralImage Film::to_spectral_image(float scale) const {
  SpectralImage out;
  out.width = width_, out.height = height_;
  for (int b = 0; b < bucket_count_; ++b) {
    out.lambda_nm.push_back(bucket_min_ + bucket_width_ * (float(b) + 0.5f));
    std::vector<float> plane(pixels_.size());
    for (std::size_t i = 0; i < pixels_.size(); ++i) {
      const double w = pixels_[i].weight;
      plane[i] = w > 0.0 ? float(buckets_[i * std::size_t(bucket_count_) + std::size_t(b)] / (w * bucket_width_)) * scale : 0.0f;
    }
    out.channels.push_back(std::move(plane));
  }
  return out;
}

}  // namespace prism
