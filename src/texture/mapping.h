#pragma once
// Texture mappings: how a surface point becomes texture coordinates, with pbrt-v4's mappings
// and parameters ("mapping" "uv" | "spherical" | "cylindrical" | "planar"; Sec. 10.2 of its book).
// 3D textures (checkerboard dimension 3, the noise textures) map the point itself into the
// texture's space.
#include <variant>

#include "geometry/transform.h"
#include "texture/texture.h"

namespace prism {

// st = (su·u + du, sv·v + dv).
struct UvMapping {
  float su = 1.0f, sv = 1.0f, du = 0.0f, dv = 0.0f;
  Point2 map(const TextureContext& c) const { return {su * c.uv.x + du, sv * c.uv.y + dv}; }
};

// st = (θ/π, φ/2π) of the direction from the texture space's origin to the point.
struct SphericalMapping {
  Transform texture_from_render;
  Point2 map(const TextureContext& c) const;
};

// st = ((π + atan2(y, x))/2π, z) of the point in texture space.
struct CylindricalMapping {
  Transform texture_from_render;
  Point2 map(const TextureContext& c) const;
};

// st = (ds + p·vs, dt + p·vt), p in texture space.
struct PlanarMapping {
  Transform texture_from_render;
  Vector3 vs{1.0f, 0.0f, 0.0f}, vt{0.0f, 1.0f, 0.0f};
  float ds = 0.0f, dt = 0.0f;
  Point2 map(const TextureContext& c) const;
};

class TextureMapping2D {
 public:
  TextureMapping2D() = default;
  template <typename M>
  TextureMapping2D(M mapping) : mapping_(std::move(mapping)) {}  // NOLINT: any of the mappings
  Point2 map(const TextureContext& c) const {
    return std::visit([&](const auto& m) { return m.map(c); }, mapping_);
  }

 private:
  std::variant<UvMapping, SphericalMapping, CylindricalMapping, PlanarMapping> mapping_;
};

// The point in the texture's own space (the CTM at the Texture statement, inverted).
struct TextureMapping3D {
  Transform texture_from_render;
  Point3 map(const TextureContext& c) const { return texture_from_render(c.p); }
};

}  // namespace prism
