#include "spectrum/rgb_spectrum_table.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "spectrum/cie.h"
#include "spectrum/wavelength_range.h"

namespace prism {

RgbToSpectrumTable::RgbToSpectrumTable(const RgbTableData& data, const RgbColorSpace& cs)
    : resolution_(data.resolution), z_nodes_(data.z_nodes), coefficients_(data.coefficients), color_space_(&cs) {
  if (!data.complete || resolution_ < 2) throw std::runtime_error("RGB → spectrum table: the embedded data has the wrong size");
  for (int k = 0; k + 1 < resolution_; ++k) inverse_z_steps_.push_back(1.0f / (z_nodes_[k + 1] - z_nodes_[k]));
  for (int i = 0, k = 0; i < kZBuckets; ++i) {
    while (k < resolution_ - 2 && z_nodes_[k + 1] <= float(i) / float(kZBuckets)) ++k;
    z_bucket_node_.push_back(k);
  }
  // The illuminant at 1 nm over the wavelength range divided by its Y, the normalisation and
  // the sampling of rgb_illuminant_spectrum() (Spectrum::multiplied_by also tabulates at 1 nm).
  const Spectrum& white = cs.illuminant();
  const float white_y = spectrum_to_xyz(white).y;
  const WavelengthRange& range = wavelength_range();
  const int count = int(std::floor(range.width())) + 1;
  std::vector<float> values(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) values[std::size_t(i)] = white(range.min_nm + float(i)) / white_y;
  illuminant_ = spectra::Tabulated{range.min_nm, 1.0f, std::move(values), Extrapolation::zero};
}

const RgbToSpectrumTable& RgbToSpectrumTable::srgb() {
  static const RgbToSpectrumTable table(data::srgb_sigmoid_table, RgbColorSpace::srgb());
  return table;
}

}  // namespace prism
