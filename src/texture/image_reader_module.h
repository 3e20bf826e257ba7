#pragma once
// The C interface of the image reader module (oiio_reader_module.cpp): what prism_core looks up
// with dlsym after loading the module.
#include <cstddef>

extern "C" {

struct PrismImageInfo {
  int width, height, channels;
  int alpha_channel;   // −1 when the file names none
  int integer_texels;  // 8- or 16-bit texels, to be decoded by the texture's encoding
  int probe_only;      // in: read the header only (for the memory check before reading)
  // What chooses the default encoding (texture/image_texture.cpp): OpenImageIO's name of the
  // format it read ("png", "targa", "tiff", …), and the colour space and gamma the file declares
  // ("oiio:ColorSpace", "oiio:Gamma"; empty and 0 when it declares none).
  char format[32];
  char color_space[64];
  float gamma;
};

// Reads the image at `path` as float texels (channels interleaved, row 0 at the top) into
// *texels, to be released with prism_free_image. Returns 0 with a message in `error` on failure.
using PrismReadImage = int (*)(const char* path, PrismImageInfo* info, float** texels, char* error, std::size_t error_size);
using PrismFreeImage = void (*)(float* texels);
}
