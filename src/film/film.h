#pragma once
// The film: per pixel, the sum of XYZ estimates and their count (box filter), turned into
// linear RGB of a colour space on output. Each pixel is written by one worker at a time.
#include <vector>

#include "film/image.h"
#include "spectrum/cie.h"
#include "spectrum/color_space.h"

namespace prism {

class Film {
 public:
  Film(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  void add_sample(int x, int y, const Xyz& xyz);
  // The mean XYZ of each pixel, converted to the colour space's linear RGB and multiplied by scale.
  Image to_image(const RgbColorSpace& cs, float scale = 1.0f) const;
  Xyz mean(int x, int y) const;

 private:
  struct Pixel {
    double x = 0, y = 0, z = 0;
    double weight = 0;
  };
  int width_, height_;
  std::vector<Pixel> pixels_;
};

}  // namespace prism
