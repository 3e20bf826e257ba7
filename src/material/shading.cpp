#include "material/shading.h"

#include <cmath>

namespace prism {

ShadingFrame frame_from_normal_and_tangent(const Vector3& n, const Vector3& tangent) {
  ShadingFrame f;
  f.n = n;
  const Vector3 s = tangent - dot(tangent, n) * n;
  const float len2 = length_squared(s);
  if (len2 > 1e-12f * std::max(length_squared(tangent), 1e-30f) && std::isfinite(len2)) {
    f.s = s / std::sqrt(len2);
    f.t = cross(f.n, f.s);
  } else {
    coordinate_system(f.n, f.s, f.t);
  }
  return f;
}

namespace {

// Bump mapping (Blinn 1978; pbrt-v4 Sec. 10.5.1): displace the surface along the shading
// normal and differentiate by finite differences of the displacement texture in u and v.
Vector3 bumped_normal(const SurfaceHit& hit, const TextureContext& context, const FloatTexture& displacement) {
  const Vector3 n = to_vector(hit.ns);
  // pbrt-v4's step without a ray footprint.
  constexpr float du = 0.0005f, dv = 0.0005f;
  const float displace = displacement.evaluate(context);
  TextureContext shifted = context;
  shifted.p = context.p + du * hit.dpdu;
  shifted.uv = {context.uv.x + du, context.uv.y};
  const float u_displace = displacement.evaluate(shifted);
  shifted.p = context.p + dv * hit.dpdv;
  shifted.uv = {context.uv.x, context.uv.y + dv};
  const float v_displace = displacement.evaluate(shifted);
  const Vector3 dpdu = hit.dpdu + ((u_displace - displace) / du) * n;
  const Vector3 dpdv = hit.dpdv + ((v_displace - displace) / dv) * n;
  return cross(dpdu, dpdv);
}

// A tangent-space normal map (RGB = (n + 1)/2 in the frame of ∂p/∂u and the shading normal).
Vector3 mapped_normal(const SurfaceHit& hit, const TextureImage& map) {
  const Point2 st{hit.uv.x, 1.0f - hit.uv.y};
  float rgb[4];
  map.bilerp_channels(st, WrapMode::repeat, rgb);
  const Vector3 local(2.0f * rgb[0] - 1.0f, 2.0f * rgb[1] - 1.0f, 2.0f * rgb[2] - 1.0f);
  if (!(length_squared(local) > 0.0f)) return to_vector(hit.ns);
  return frame_from_normal_and_tangent(to_vector(hit.ns), hit.dpdu).from_local(normalize(local));
}

}  // namespace

SurfaceShading shade_surface(const SurfaceHit& hit, const NormalPerturbation& perturbation) {
  SurfaceShading shading;
  shading.texture = {hit.p, hit.ng, hit.uv};
  if (perturbation.none()) {
    shading.frame = frame_from_normal_and_tangent(to_vector(hit.ns), hit.dpdu);
    return shading;
  }
  Vector3 n;
  if (perturbation.normal_map) {
    n = mapped_normal(hit, *perturbation.normal_map);
  } else {
    n = bumped_normal(hit, shading.texture, perturbation.displacement);
  }
  const float len2 = length_squared(n);
  if (!(len2 > 0.0f) || !std::isfinite(len2)) {
    n = to_vector(hit.ns);
  } else {
    n = n / std::sqrt(len2);
    if (dot(n, to_vector(hit.ng)) < 0.0f) n = -n;
  }
  shading.frame = frame_from_normal_and_tangent(n, hit.dpdu);
  return shading;
}

}  // namespace prism
