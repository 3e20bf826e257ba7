#pragma once
// Image output. Every writer is atomic: it writes a temporary file in the target's folder and
// renames it over the target only when complete, so an interrupted run never leaves a truncated
// image. Errors throw InputError naming the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "film/image.h"

namespace prism {

enum class ExrPixelType { half, float32 };

// Linear RGB OpenEXR, with `extra` channels (32-bit floats) beside R, G, B when given. Returns
// how many values a half-float file clamped to ±65504, the largest half (beyond it they would be
// stored as infinities).
std::uint64_t write_exr(const std::filesystem::path& path, const Image& image, ExrPixelType type = ExrPixelType::half,
                        const ImageChannels* extra = nullptr);
// 8-bit sRGB-encoded PNG (values clamped to [0, 1]).
void write_png(const std::filesystem::path& path, const Image& image);
// By extension: .exr (as write_exr; returns its clamped count) or .png (type and extra
// unused); anything else throws InputError.
std::uint64_t write_image(const std::filesystem::path& path, const Image& image, ExrPixelType type = ExrPixelType::half,
                          const ImageChannels* extra = nullptr);

// A spectral OpenEXR following Fichet et al. 2021, "An OpenEXR Layout for Spectral Images"
// (JCGT 10(3)): channels "S0.<λ>nm" (λ with a comma as decimal separator) holding emissive
// spectral radiance, the "spectralLayoutVersion" and "emissiveUnits" attributes, and, when
// `rgb` is given, its R, G, B channels for viewers that do not read spectra.
// Returns the RGB values clamped to the half range, as write_exr.
std::uint64_t write_spectral_exr(const std::filesystem::path& path, const SpectralImage& spectral, const Image* rgb = nullptr);

// Whether `path` is an OpenEXR file holding spectra in that layout: a channel named "S0.<λ><unit>"
// (emissive) or "T.<λ><unit>" (reflective, the layout's reflectance and transmittance spectra).
// False for any other file, readable or not, so that callers fall back to their RGB reader.
bool is_spectral_exr(const std::filesystem::path& path);

// Reads such a file: its emissive S0 channels or, failing those, its reflective T channels, sorted
// by wavelength (nm; "um" channels converted), values as stored. Polarisation channels S1–S3 and
// any others (R, G, B, A, …) are left out. InputError naming the file for channels that do not
// fit the layout: an unparsable wavelength or unit, two channels at one wavelength, emissive and
// reflective spectra in one file, or subsampled channels.
SpectralImage read_spectral_exr(const std::filesystem::path& path);

// The channel names of an OpenEXR file (used by tests and tools); InputError if unreadable.
std::vector<std::string> exr_channel_names(const std::filesystem::path& path);

// Reads back an RGB OpenEXR (used by tests and tools).
Image read_exr(const std::filesystem::path& path);

}  // namespace prism
