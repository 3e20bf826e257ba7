#pragma once
// How a film becomes its output files: the matrix from XYZ to the output RGB (white balance and
// colour space), the imaging ratio, the display window of a cropped film, half or full floats,
// spectral OpenEXR, the gbuffer's colour space. `prism render` makes it from the scene's film
// settings; a checkpoint keeps it, so that `prism merge` writes the same images without the scene.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "film/film.h"
#include "util/render_state.h"

namespace prism {

struct FilmOutput {
  Matrix3 output_from_xyz, gbuffer_rgb_from_xyz;
  float scale = 1.0f;  // the imaging ratio
  std::int32_t x0 = 0, y0 = 0, full_width = 1, full_height = 1;
  bool half = true;       // half-float OpenEXR
  bool spectral = false;  // .exr files hold the spectral buckets (Fichet et al. 2021's layout)

  void save_state(RenderState& state) const;
  static FilmOutput from_state(const RenderState& state);
};

// InputError unless every file is .exr or .png.
void check_output_formats(const std::vector<std::filesystem::path>& outputs);

// Writes the film's image to every file (each atomically). A half-float file that clamps values
// above 65504 is reported once through warn; returns that count for the first such file.
std::uint64_t write_film_outputs(const std::vector<std::filesystem::path>& outputs, const Film& film, const FilmOutput& output,
                                 const std::function<void(const std::string&)>& warn);

}  // namespace prism
