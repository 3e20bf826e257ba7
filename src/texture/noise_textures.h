#pragma once
// pbrt-v4's float noise textures (Sec. 10.6 of its book) over the point in texture space:
// "fbm" (fractional Brownian motion), "wrinkled" (turbulence) and "windy" (waves whose height
// is modulated by a coarser fBm, as wind over water).
#include <algorithm>
#include <cmath>
#include <iterator>

#include "texture/mapping.h"
#include "texture/noise.h"
#include "texture/rgb_texel.h"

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

// pbrt-v4's "marble" (a spectrum texture): veins from sin(y + variation·fBm), coloured along a
// cubic Bézier spline through nine greys and a blue-grey (pbrt-v4's palette, scaled by 1.5).
struct MarbleTexture {
  TextureMapping3D mapping;
  float omega = 0.5f;  // "roughness"
  int octaves = 8;
  float scale = 1.0f, variation = 0.2f;
  SpectrumKind kind = SpectrumKind::reflectance;

  Rgb colour(const TextureContext& c) const {
    const Point3 q = mapping.map(c);
    const Point3 p{scale * q.x, scale * q.y, scale * q.z};
    const float marble = p.y + variation * fractional_brownian_motion(p, omega, octaves);
    float t = 0.5f + 0.5f * std::sin(marble);
    static constexpr Rgb kColours[] = {{0.58f, 0.58f, 0.6f}, {0.58f, 0.58f, 0.6f}, {0.58f, 0.58f, 0.6f},
                                       {0.5f, 0.5f, 0.5f},   {0.6f, 0.59f, 0.58f}, {0.58f, 0.58f, 0.6f},
                                       {0.58f, 0.58f, 0.6f}, {0.2f, 0.2f, 0.33f},  {0.58f, 0.58f, 0.6f}};
    constexpr int kSegments = int(std::size(kColours)) - 3;
    const int first = std::clamp(int(std::floor(t * float(kSegments))), 0, kSegments - 1);
    t = t * float(kSegments) - float(first);
    const auto lerp = [t](const Rgb& a, const Rgb& b) {
      return Rgb{a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
    };
    // de Casteljau's evaluation of the cubic Bézier through four consecutive colours.
    const Rgb* k = &kColours[first];
    const Rgb s0 = lerp(k[0], k[1]), s1 = lerp(k[1], k[2]), s2 = lerp(k[2], k[3]);
    const Rgb r = lerp(lerp(s0, s1), lerp(s1, s2));
    return {1.5f * r.r, 1.5f * r.g, 1.5f * r.b};
  }
  template <typename W>
  SpectrumOf<W> value(const TextureContext& c, const W& w) const {
    return rgb_texel_spectrum(colour(c), kind, w);
  }
};

}  // namespace prism
