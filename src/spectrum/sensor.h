#pragma once
// The film's sensor, pbrt-v4's PixelSensor (Pharr, Jakob & Humphreys, Physically Based Rendering,
// 4th ed., §5.4.2): three spectral response curves that turn a sample's radiance into the film's
// three values, and the matrix from those values to XYZ. "cie1931" is the CIE matching functions
// (its values are XYZ); a named camera's curves are measurements (data/camera_sensors.cpp), its
// values camera RGB, mapped to XYZ by a 3×3 matrix fitted on the ColorChecker's patches.
#include <string>
#include <string_view>
#include <vector>

#include "spectrum/cie.h"
#include "spectrum/color_space.h"
#include "spectrum/sampled_spectrum.h"
#include "spectrum/spectrum.h"

namespace prism {

class SensorResponse {
 public:
  // The CIE 1931 matching functions.
  static const SensorResponse& cie1931();
  // By pbrt-v4's name ("cie1931" or a camera: canon_eos_100d, …); nullptr for another.
  static const SensorResponse* named(std::string_view name);
  // "cie1931", then the cameras (pbrt-v4's list, alphabetical).
  static const std::vector<std::string>& names();
  // The position in names(): checkpoints store it.
  int index() const { return index_; }
  static const SensorResponse* from_index(int index);
  const std::string& name() const { return names()[std::size_t(index_)]; }
  bool is_cie1931() const { return index_ == 0; }

  // (r̄, ḡ, b̄)(λ), linear between 1 nm samples, zero outside 360–830 nm and outside the
  // measurements (380–720 nm for the cameras); for cie1931 the CIE functions themselves.
  Xyz operator()(float lambda_nm) const {
    if (is_cie1931()) return cie_cmf(lambda_nm);
    const float t = lambda_nm - kFirstNm;
    if (!(t >= 0.0f && t <= float(kSamples - 1))) return {};
    const std::size_t i = std::min(std::size_t(t), std::size_t(kSamples - 2));
    const float f = t - float(i);
    const float* a = &table_[3 * i];
    return {a[0] + f * (a[3] - a[0]), a[1] + f * (a[4] - a[1]), a[2] + f * (a[5] - a[2])};
  }
  // Monte Carlo estimate of ∫ L(λ) (r̄, ḡ, b̄)(λ) dλ from N wavelength samples, as
  // sampled_to_xyz for the CIE functions (pbrt-v4's ToSensorRGB before the imaging ratio).
  template <int N>
  Xyz estimate(const SampledSpectrum<N>& L, const SampledWavelengths<N>& wavelengths) const {
    if (is_cie1931()) return sampled_to_xyz(L, wavelengths);
    Xyz sum;
    for (int i = 0; i < N; ++i) {
      if (wavelengths.pdf[i] == 0.0f) continue;
      sum = sum + (L[i] / wavelengths.pdf[i]) * (*this)(wavelengths.lambda[i]);
    }
    return (1.0f / float(N)) * sum;
  }

 private:
  static constexpr float kFirstNm = 360.0f;
  static constexpr int kSamples = 471;  // 360–830 nm
  SensorResponse(int index, std::vector<float> table) : index_(index), table_(std::move(table)) {}
  static const std::vector<SensorResponse>& all();
  int index_;
  std::vector<float> table_;  // r̄, ḡ, b̄ at each nm
};

// pbrt-v4's Spectra::D(T), the sensor's illuminant for white balance at T kelvin: the CIE daylight
// illuminant of correlated colour temperature T·1.4388/1.4380 (T read as a nominal temperature,
// as in "D65": the CIE named its daylights when c₂ was 1.4380e-2 m·K; it is now 1.4388e-2), a
// blackbody below 4000 K, where the CIE defines no daylight. Throws InputError unless T > 0 and
// T·1.4388/1.4380 ≤ 25000.
Spectrum sensor_illuminant(float kelvin);

// pbrt-v4's ProjectReflectance: the sensor's values of a reflectance lit by `illuminant`, divided
// by ∫ illuminant·ḡ, so that a perfect white reflector has g = 1; sums at every nm of 360–830.
Xyz project_reflectance(const Spectrum& reflectance, const Spectrum& illuminant, const SensorResponse& sensor);

// pbrt-v4's XYZFromSensorRGB, white balance included. For cie1931: von Kries (Bradford) from the
// illuminant's white to the colour space's, or the identity without an illuminant. For a camera:
// the least-squares 3×3 M taking the camera RGB of the 24 ColorChecker patches under the
// illuminant (project_reflectance) to their XYZ under the colour space's illuminant (Y of white =
// 1) times ∫ illuminant·ȳ / ∫ illuminant·ḡ, so that radiance under the illuminant keeps the
// luminance the CIE functions give it.
Matrix3 xyz_from_sensor(const SensorResponse& sensor, const Spectrum* illuminant, const RgbColorSpace& cs);

}  // namespace prism
