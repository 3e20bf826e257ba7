#pragma once
// pbrt-v4's float noise textures (Sec. 10.6 of its book) over the point in texture space:
// "fbm" (fractional Brownian motion), "wrinkled" (turbulence) and "windy" (waves whose height
// is modulated by a coarser fBm, as wind over water).
#include <cmath>

#include "texture/mapping.h"
#include "texture/noise.h"

namespace prism {

struct FbmTexture {
  TextureMapping3D mapping;
  float omega = 0.5f;  // "roughness"
  int octaves = 8;
  float value(const TextureContext& c) const { return fractional_brownian_motion(mapping.map(c), omega, octaves); }
};

struct WrinkledTexture {
  TextureMapping3D mapping;
  float omega = 0.5f;
  int octaves = 8;
  float value(const TextureContext& c) const { return turbulence(mapping.map(c), omega, octaves); }
};

struct WindyTexture {
  TextureMapping3D mapping;
  float value(const TextureContext& c) const {
    const Point3 p = mapping.map(c);
    const float wind_strength = fractional_brownian_motion({0.1f * p.x, 0.1f * p.y, 0.1f * p.z}, 0.5f, 3);
    const float wave_height = fractional_brownian_motion(p, 0.5f, 6);
    return std::abs(wind_strength) * wave_height;
  }
};

}  // namespace prism
