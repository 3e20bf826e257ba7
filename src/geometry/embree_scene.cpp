#include "geometry/embree_scene.h"

#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace prism {
namespace {

// γ_n = nε/(1 − nε), the bound on n rounding errors (Higham; pbrt-v4 Sec. 6.8.1).
constexpr float gamma(int n) {
  constexpr float eps = std::numeric_limits<float>::epsilon() * 0.5f;
  return float(n) * eps / (1.0f - float(n) * eps);
}

void sphere_bounds(const RTCBoundsFunctionArguments* args) {
  const auto* s = static_cast<const Sphere*>(args->geometryUserPtr);
  RTCBounds* b = args->bounds_o;
  b->lower_x = s->centre.x - s->radius, b->lower_y = s->centre.y - s->radius, b->lower_z = s->centre.z - s->radius;
  b->upper_x = s->centre.x + s->radius, b->upper_y = s->centre.y + s->radius, b->upper_z = s->centre.z + s->radius;
}

// The nearest root of |o + t d − c|² = r² in (t_near, t_far), in double precision.
bool sphere_hit(const Sphere& s, const RTCRay& ray, double& t_hit) {
  const double ox = double(ray.org_x) - s.centre.x, oy = double(ray.org_y) - s.centre.y, oz = double(ray.org_z) - s.centre.z;
  const double dx = ray.dir_x, dy = ray.dir_y, dz = ray.dir_z;
  const double a = dx * dx + dy * dy + dz * dz;
  const double b = 2.0 * (dx * ox + dy * oy + dz * oz);
  const double c = ox * ox + oy * oy + oz * oz - double(s.radius) * double(s.radius);
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0) return false;
  const double root = std::sqrt(disc);
  const double q = b < 0.0 ? -0.5 * (b - root) : -0.5 * (b + root);  // stable quadratic roots
  double t0 = q / a, t1 = q != 0.0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  for (double t : {t0, t1})
    if (t > double(ray.tnear) && t < double(ray.tfar)) {
      t_hit = t;
      return true;
    }
  return false;
}

void sphere_intersect(const RTCIntersectFunctionNArguments* args) {
  // prism only issues single rays (rtcIntersect1), so N == 1.
  if (!args->valid[0]) return;
  auto* rayhit = reinterpret_cast<RTCRayHit*>(args->rayhit);
  const auto* s = static_cast<const Sphere*>(args->geometryUserPtr);
  double t = 0.0;
  if (!sphere_hit(*s, rayhit->ray, t)) return;
  rayhit->ray.tfar = float(t);
  const double px = rayhit->ray.org_x + t * rayhit->ray.dir_x - s->centre.x;
  const double py = rayhit->ray.org_y + t * rayhit->ray.dir_y - s->centre.y;
  const double pz = rayhit->ray.org_z + t * rayhit->ray.dir_z - s->centre.z;
  rayhit->hit.Ng_x = float(px), rayhit->hit.Ng_y = float(py), rayhit->hit.Ng_z = float(pz);
  rayhit->hit.u = rayhit->hit.v = 0.0f;
  rayhit->hit.primID = args->primID;
  rayhit->hit.geomID = args->geomID;
  rayhit->hit.instID[0] = args->context->instID[0];
}

void sphere_occluded(const RTCOccludedFunctionNArguments* args) {
  if (!args->valid[0]) return;
  auto* ray = reinterpret_cast<RTCRay*>(args->ray);
  double t = 0.0;
  if (sphere_hit(*static_cast<const Sphere*>(args->geometryUserPtr), *ray, t)) ray->tfar = -INFINITY;
}

void report_embree_error(void*, RTCError code, const char* message) {
  if (code != RTC_ERROR_NONE) throw std::runtime_error(fmt::format("Embree error {}: {}", int(code), message));
}

}  // namespace

EmbreeScene::EmbreeScene() {
  device_ = rtcNewDevice(nullptr);
  if (!device_) throw std::runtime_error("cannot create an Embree device");
  rtcSetDeviceErrorFunction(device_, report_embree_error, nullptr);
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
}

EmbreeScene::~EmbreeScene() {
  if (scene_) rtcReleaseScene(scene_);
  if (device_) rtcReleaseDevice(device_);
}

unsigned EmbreeScene::add_triangle_mesh(std::shared_ptr<const TriangleMesh> mesh) {
  Geometry g;
  g.padded_positions.reserve(mesh->positions.size() * 3 + 1);
  for (const Point3& p : mesh->positions) {
    g.padded_positions.insert(g.padded_positions.end(), {p.x, p.y, p.z});
    bounds_.extend(p);
  }
  g.padded_positions.push_back(0.0f);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, g.padded_positions.data(), 0,
                             3 * sizeof(float), mesh->positions.size());
  rtcSetSharedGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, mesh->indices.data(), 0,
                             3 * sizeof(std::uint32_t), mesh->triangle_count());
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  g.mesh = std::move(mesh);
  if (id != geometries_.size()) throw std::logic_error("Embree geometry ids out of step");
  geometries_.push_back(std::move(g));
  return id;
}

unsigned EmbreeScene::add_sphere(const Sphere& sphere) {
  Geometry g;
  g.sphere = std::make_unique<Sphere>(sphere);
  bounds_.extend(sphere.centre - Vector3(sphere.radius, sphere.radius, sphere.radius));
  bounds_.extend(sphere.centre + Vector3(sphere.radius, sphere.radius, sphere.radius));
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geometry, 1);
  rtcSetGeometryUserData(geometry, g.sphere.get());
  rtcSetGeometryBoundsFunction(geometry, sphere_bounds, nullptr);
  rtcSetGeometryIntersectFunction(geometry, sphere_intersect);
  rtcSetGeometryOccludedFunction(geometry, sphere_occluded);
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  if (id != geometries_.size()) throw std::logic_error("Embree geometry ids out of step");
  geometries_.push_back(std::move(g));
  return id;
}

void EmbreeScene::commit() { rtcCommitScene(scene_); }

const TriangleMesh* EmbreeScene::mesh(unsigned geometry) const {
  return geometry < geometries_.size() ? geometries_[geometry].mesh.get() : nullptr;
}

const Sphere* EmbreeScene::sphere(unsigned geometry) const {
  return geometry < geometries_.size() ? geometries_[geometry].sphere.get() : nullptr;
}

std::optional<SurfaceHit> EmbreeScene::intersect(const Ray& ray, float t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = ray.origin.x, rh.ray.org_y = ray.origin.y, rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x, rh.ray.dir_y = ray.direction.y, rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = t_max;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  SurfaceHit hit;
  hit.t = rh.ray.tfar;
  hit.geometry = rh.hit.geomID;
  hit.primitive = rh.hit.primID;
  const Geometry& g = geometries_[hit.geometry];
  if (g.mesh) {
    // Position from barycentrics of the stored vertices, with its error bound (pbrt-v4 Eq. 6.30).
    const TriangleMesh& m = *g.mesh;
    const std::uint32_t* tri = &m.indices[3 * std::size_t(hit.primitive)];
    const Point3 &p0 = m.positions[tri[0]], &p1 = m.positions[tri[1]], &p2 = m.positions[tri[2]];
    const float b1 = rh.hit.u, b2 = rh.hit.v, b0 = 1.0f - b1 - b2;
    hit.p = Point3(b0 * p0.x + b1 * p1.x + b2 * p2.x, b0 * p0.y + b1 * p1.y + b2 * p2.y, b0 * p0.z + b1 * p1.z + b2 * p2.z);
    const Vector3 abs_sum(std::abs(b0 * p0.x) + std::abs(b1 * p1.x) + std::abs(b2 * p2.x),
                          std::abs(b0 * p0.y) + std::abs(b1 * p1.y) + std::abs(b2 * p2.y),
                          std::abs(b0 * p0.z) + std::abs(b1 * p1.z) + std::abs(b2 * p2.z));
    hit.p_error = gamma(7) * abs_sum;
    hit.ng = normalize(Normal3(cross(p1 - p0, p2 - p0)));
    if (!m.normals.empty()) {
      const Normal3 &n0 = m.normals[tri[0]], &n1 = m.normals[tri[1]], &n2 = m.normals[tri[2]];
      const Normal3 ns = b0 * n0 + b1 * n1 + b2 * n2;
      if (dot(ns, ns) > 0.0f) {
        hit.ns = normalize(ns);
        hit.ng = face_forward(hit.ng, to_vector(hit.ns));
      } else {
        hit.ns = hit.ng;
      }
    } else {
      hit.ns = hit.ng;
    }
  } else {
    // Reproject onto the sphere so that the error is a few ulps of the position (pbrt-v4 Sec. 6.8.5).
    const Sphere& s = *g.sphere;
    const Vector3 offset = normalize(Vector3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
    hit.p = s.centre + s.radius * offset;
    hit.p_error = gamma(5) * Vector3(std::abs(hit.p.x) + std::abs(s.centre.x), std::abs(hit.p.y) + std::abs(s.centre.y),
                                     std::abs(hit.p.z) + std::abs(s.centre.z));
    hit.ng = hit.ns = s.inward_normals ? -Normal3(offset) : Normal3(offset);
  }
  return hit;
}

bool EmbreeScene::occluded(const Ray& ray, float t_max) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r{};
  r.org_x = ray.origin.x, r.org_y = ray.origin.y, r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x, r.dir_y = ray.direction.y, r.dir_z = ray.direction.z;
  r.tnear = 0.0f;
  r.tfar = t_max;
  r.mask = 0xFFFFFFFFu;
  rtcOccluded1(scene_, &context, &r);
  return r.tfar < 0.0f;
}

namespace {
Point3 offset_origin(const SurfaceHit& hit, const Vector3& w) {
  const Vector3 n = to_vector(hit.ng);
  const float d = std::abs(n.x) * hit.p_error.x + std::abs(n.y) * hit.p_error.y + std::abs(n.z) * hit.p_error.z;
  Vector3 offset = d * n;
  if (dot(w, n) < 0.0f) offset = -offset;
  Point3 o = hit.p + offset;
  // Round away from p so the offset is not lost to rounding.
  for (int i = 0; i < 3; ++i) {
    if (offset[i] > 0.0f) o[i] = std::nextafter(o[i], INFINITY);
    else if (offset[i] < 0.0f) o[i] = std::nextafter(o[i], -INFINITY);
  }
  return o;
}
}  // namespace

Ray spawn_ray(const SurfaceHit& hit, const Vector3& w) { return {offset_origin(hit, w), w}; }

Ray spawn_ray_to(const SurfaceHit& hit, const Point3& target, float* t_max) {
  const Point3 o = offset_origin(hit, target - hit.p);
  const Vector3 d = target - o;
  *t_max = 1.0f - 1e-4f;  // in units of d: stop short of the target surface
  return {o, d};
}

}  // namespace prism
