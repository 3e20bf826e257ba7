#include "film/image.h"

#include <fmt/format.h>

#include "util/error.h"

namespace prism {

Image::Image(int width, int height) : width_(width), height_(height) {
  if (width <= 0 || height <= 0 || width > 65536 || height > 65536)
    throw InputError(fmt::format("image size {}×{}: expected 1 to 65536 pixels each way", width, height));
  pixels_.assign(std::size_t(width) * std::size_t(height), Rgb{});
}

}  // namespace prism
