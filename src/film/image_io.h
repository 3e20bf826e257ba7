#pragma once
// Image output. Every writer is atomic: it writes a temporary file in the target's folder and
// renames it over the target only when complete, so an interrupted run never leaves a truncated
// image. Errors throw InputError naming the file.
#include <filesystem>

#include "film/image.h"

namespace prism {

enum class ExrPixelType { half, float32 };

// Linear RGB OpenEXR.
void write_exr(const std::filesystem::path& path, const Image& image, ExrPixelType type = ExrPixelType::half);
// 8-bit sRGB-encoded PNG (values clamped to [0, 1]).
void write_png(const std::filesystem::path& path, const Image& image);
// By extension: .exr or .png; anything else throws InputError.
void write_image(const std::filesystem::path& path, const Image& image);

// A spectral OpenEXR following Fichet et al. 2021, "An OpenEXR Layout for Spectral Images"
// (JCGT 10(3)): channels "S0.<λ>nm" (λ with a comma as decimal separator) holding emissive
// spectral radiance, the "spectralLayoutVersion" and "emissiveUnits" attributes, and, when
// `rgb` is given, its R, G, B channels for viewers that do not read spectra.
void write_spectral_exr(const std::filesystem::path& path, const SpectralImage& spectral, const Image* rgb = nullptr);

// Reads back an RGB OpenEXR (used by tests and tools).
Image read_exr(const std::filesystem::path& path);

}  // namespace prism
