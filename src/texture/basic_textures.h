#pragma once
// pbrt-v4's textures that combine or choose between other textures, each written once for both
// value kinds: T is FloatTexture or SpectrumTexture, and value(context, w...) takes the path's
// wavelengths only for spectra. make_float_texture / make_spectrum_texture wrap one into a node.
//
// Parameters and formulas as pbrt-v4 (Sec. 10.3–10.4 of its book; "mix" and "directionmix" as
// pbrt-v4's source): scale: tex·scale; mix: (1 − amount)·tex1 + amount·tex2; directionmix:
// a·tex1 + (1 − a)·tex2 with a = |n·dir|; checkerboard: tex1 on the squares (or cubes) whose
// integer coordinates sum to an even number, tex2 on the others; dots: pbrt-v4's jittered
// polka dots; bilerp: the bilinear blend of v00, v01, v10, v11 over (s, t).
#include <cmath>
#include <memory>

#include "texture/mapping.h"
#include "texture/noise.h"
#include "texture/texture.h"

namespace prism {

inline float lookup(const FloatTexture& t, const TextureContext& c) { return t.evaluate(c); }
template <typename W>
SpectrumOf<W> lookup(const SpectrumTexture& t, const TextureContext& c, const W& w) {
  return t.evaluate(c, w);
}

template <typename T>
struct ScaleTexture {
  T tex;
  FloatTexture scale;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    using V = decltype(lookup(tex, c, w...));
    const float s = scale.evaluate(c);
    return s == 0.0f ? V(0.0f) : lookup(tex, c, w...) * s;
  }
};

template <typename T>
struct MixTexture {
  T tex1, tex2;
  FloatTexture amount;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    using V = decltype(lookup(tex1, c, w...));
    const float a = amount.evaluate(c);
    const V t1 = a != 1.0f ? lookup(tex1, c, w...) : V(0.0f);
    const V t2 = a != 0.0f ? lookup(tex2, c, w...) : V(0.0f);
    return t1 * (1.0f - a) + t2 * a;
  }
};

template <typename T>
struct DirectionMixTexture {
  T tex1, tex2;
  Vector3 direction;  // render space, unit
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    using V = decltype(lookup(tex1, c, w...));
    const float a = abs_dot(c.n, direction);
    const V t1 = a != 0.0f ? lookup(tex1, c, w...) : V(0.0f);
    const V t2 = a != 1.0f ? lookup(tex2, c, w...) : V(0.0f);
    return t1 * a + t2 * (1.0f - a);
  }
};

template <typename T>
struct Checkerboard2DTexture {
  TextureMapping2D mapping;
  T tex1, tex2;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    const Point2 st = mapping.map(c);
    const bool even = ((long long)(std::floor(st.x)) + (long long)(std::floor(st.y))) % 2 == 0;
    return lookup(even ? tex1 : tex2, c, w...);
  }
};

template <typename T>
struct Checkerboard3DTexture {
  TextureMapping3D mapping;
  T tex1, tex2;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    const Point3 p = mapping.map(c);
    const long long sum = (long long)(std::floor(p.x)) + (long long)(std::floor(p.y)) + (long long)(std::floor(p.z));
    return lookup(sum % 2 == 0 ? tex1 : tex2, c, w...);
  }
};

// One dot of radius 0.35 in some cells of the (s, t) grid, its centre jittered by noise.
inline bool inside_polka_dot(const Point2& st) {
  const float s_cell = std::floor(st.x + 0.5f), t_cell = std::floor(st.y + 0.5f);
  if (!(perlin_noise(s_cell + 0.5f, t_cell + 0.5f) > 0.0f)) return false;
  constexpr float radius = 0.35f, max_shift = 0.5f - radius;
  const float s_centre = s_cell + max_shift * perlin_noise(s_cell + 1.5f, t_cell + 2.8f);
  const float t_centre = t_cell + max_shift * perlin_noise(s_cell + 4.5f, t_cell + 9.8f);
  const float ds = st.x - s_centre, dt = st.y - t_centre;
  return ds * ds + dt * dt < radius * radius;
}

template <typename T>
struct DotsTexture {
  TextureMapping2D mapping;
  T inside, outside;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    return lookup(inside_polka_dot(mapping.map(c)) ? inside : outside, c, w...);
  }
};

template <typename T>
struct BilerpTexture {
  TextureMapping2D mapping;
  T v00, v01, v10, v11;
  template <typename... W>
  auto value(const TextureContext& c, const W&... w) const {
    const Point2 st = mapping.map(c);
    const float s = st.x, t = st.y;
    return lookup(v00, c, w...) * ((1.0f - s) * (1.0f - t)) + lookup(v01, c, w...) * ((1.0f - s) * t) +
           lookup(v10, c, w...) * (s * (1.0f - t)) + lookup(v11, c, w...) * (s * t);
  }
};

template <typename Texture>
class FloatTextureNodeFor final : public FloatTextureNode {
 public:
  explicit FloatTextureNodeFor(Texture texture) : texture_(std::move(texture)) {}
  float evaluate(const TextureContext& c) const override { return texture_.value(c); }

 private:
  Texture texture_;
};

template <typename Texture>
class SpectrumTextureNodeFor final : public SpectrumTextureNodeOf<SpectrumTextureNodeFor<Texture>> {
 public:
  explicit SpectrumTextureNodeFor(Texture texture) : texture_(std::move(texture)) {}
  template <typename W>
  SpectrumOf<W> evaluate_at(const TextureContext& c, const W& w) const {
    return texture_.value(c, w);
  }

 private:
  Texture texture_;
};

template <typename Texture>
FloatTexture make_float_texture(Texture texture) {
  return FloatTexture(std::make_shared<const FloatTextureNodeFor<Texture>>(std::move(texture)));
}
template <typename Texture>
SpectrumTexture make_spectrum_texture(Texture texture) {
  return SpectrumTexture(std::make_shared<const SpectrumTextureNodeFor<Texture>>(std::move(texture)));
}

}  // namespace prism
