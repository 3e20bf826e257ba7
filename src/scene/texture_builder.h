#pragma once
// From the scene's Texture statements to texture nodes, and from a material's parameters to
// float and spectrum textures, with pbrt-v4's names, parameters and defaults (Sec. 10 of its
// book). A parameter is a texture when given as "texture NAME" and a constant otherwise.
//
// Textures are built when first used, once per kind for spectrum textures (a reflectance and
// an emission read the same RGB image differently), and unused ones at the end (finish()), so
// that each is validated and its unused parameters reported. Names refer to the texture of that
// name and value type anywhere in the file; a texture that refers back to itself through others
// is an error naming the cycle. Images are read once, whatever the number of textures using them.
// A "spectrum" imagemap of a spectral OpenEXR is a spectral image texture
// (texture/spectral_image_texture.h).
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "scene/scene_description.h"
#include "scene/transport_spectra.h"
#include "texture/texture.h"

namespace prism {

class TextureImage;
class ImageCache;
class SpectralImageCache;

class TextureBuilder {
 public:
  using Warn = std::function<void(const std::string&)>;
  TextureBuilder(const SceneDescription& description, bool rgb_mode, Warn warn);
  ~TextureBuilder();

  // The parameter `name` of `params` as a texture: "texture NAME", a value, or `fallback`.
  FloatTexture float_parameter(const ParameterList& params, const std::string& name, float fallback);
  SpectrumTexture spectrum_parameter(const ParameterList& params, const std::string& name, SpectrumKind kind,
                                     const Spectrum& fallback);
  // The image a "string" parameter names, read linearly as pbrt-v4 asks for normal maps (so
  // sRGB for JPEG, TGA and its other stb_image formats, as pbrt-v4 gets them); null when
  // absent. An image without three colour channels is an error.
  std::shared_ptr<const TextureImage> normal_map(const ParameterList& params, const std::string& name);
  // Builds the textures nobody used (see above).
  void finish();

 private:
  FloatTexture float_texture(const std::string& name, const FileLocation& where);
  SpectrumTexture spectrum_texture(const std::string& name, SpectrumKind kind, const FileLocation& where);
  FloatTexture build_float(const TextureEntity& t);
  SpectrumTexture build_spectrum(const TextureEntity& t, SpectrumKind kind);
  // Guards against cycles while texture `index` is being built.
  struct Building;

  const SceneDescription& description_;
  bool rgb_mode_;
  Warn warn_;
  // warn_, once per message: a spectrum texture is built once per kind that uses it.
  Warn warn_once_;
  std::set<std::string> warned_;
  std::map<std::string, std::size_t> float_index_, spectrum_index_;  // name → index in description_.textures
  std::map<std::size_t, FloatTexture> floats_;
  std::map<std::pair<std::size_t, SpectrumKind>, SpectrumTexture> spectra_;
  std::vector<std::size_t> in_progress_;
  std::unique_ptr<ImageCache> images_;
  std::unique_ptr<SpectralImageCache> spectral_images_;
};

}  // namespace prism
