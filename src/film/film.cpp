#include "film/film.h"

#include <cmath>
#include <fmt/format.h>

#include "util/error.h"

namespace prism {

Film::Film(int width, int height, std::optional<SpectralBuckets> buckets) : width_(width), height_(height) {
  (void)Image(width, height);  // validates the size
  pixels_.resize(std::size_t(width) * std::size_t(height));
  if (buckets) {
    if (buckets->count < 1 || buckets->count > 1000 || !(buckets->lambda_max > buckets->lambda_min))
      throw InputError(fmt::format("spectral film: expected 1–1000 buckets over an increasing band, got {} over {}–{} nm",
                                   buckets->count, buckets->lambda_min, buckets->lambda_max));
    bucket_count_ = buckets->count;
    bucket_min_ = buckets->lambda_min;
    bucket_width_ = (buckets->lambda_max - buckets->lambda_min) / float(buckets->count);
    buckets_.assign(pixels_.size() * std::size_t(bucket_count_), 0.0f);
  }
}

void Film::add_xyz(int x, int y, const Xyz& xyz) {
  Pixel& p = pixels_[index(x, y)];
  p.x += xyz.x, p.y += xyz.y, p.z += xyz.z;
  p.weight += 1.0;
}

int Film::bucket_of(float lambda) const {
  if (bucket_count_ == 0) return -1;
  const int b = int(std::floor((lambda - bucket_min_) / bucket_width_));
  return b >= 0 && b < bucket_count_ ? b : -1;
}

void Film::add_spectral(int x, int y, int b, float value) {
  if (b < 0 || b >= bucket_count_) return;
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
