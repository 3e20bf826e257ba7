#include "film/film.h"

namespace prism {

Film::Film(int width, int height) : width_(width), height_(height) {
  (void)Image(width, height);  // validates the size
  pixels_.resize(std::size_t(width) * std::size_t(height));
}

void Film::add_sample(int x, int y, const Xyz& xyz) {
  Pixel& p = pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
  p.x += xyz.x, p.y += xyz.y, p.z += xyz.z;
  p.weight += 1.0;
}

Xyz Film::mean(int x, int y) const {
  const Pixel& p = pixels_[std::size_t(y) * std::size_t(width_) + std::size_t(x)];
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

}  // namespace prism
