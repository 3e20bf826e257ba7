#include "integrator/sppm_integrator.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "integrator/eye_chain.h"
#include "material/frame.h"
#include "util/error.h"

namespace prism {
namespace {

struct VisiblePoint {
  Point3 p;
  Normal3 ns, ng;
  Vector3 wo;  // towards the camera
  std::int32_t material;
  std::int32_t pixel;
  float beta;      // the λ-independent part of the eye throughput
  float lambda_e;  // > 0: behind dispersion, valid at this wavelength only
  float pdf_e;     // its pdf (camera convention: already divided by the camera's N)
  bool line_e;     // λₑ was drawn from a spectral line: pdf_e is a probability, matched by line photons only
  EyeChain chain;
};

// A hash grid over visible points, rebuilt per eye pass in O(points): every point is listed in
// each cell its sphere of radius r overlaps (cells are 2·r_max wide, so at most 8). The distance
// test reads a compact copy of the points' positions and r² (16 bytes each, cache-resident), so
// that only the points within their radius are loaded whole.
class VisiblePointGrid {
 public:
  template <typename RadiusOf>
  void build(const std::vector<VisiblePoint>& points, const std::vector<int>& alive, RadiusOf&& radius_of) {
    bounds_ = Bounds3{};
    float r_max = 0.0f;
    spheres_.resize(points.size());
    for (int i : alive) {
      const Point3& p = points[std::size_t(i)].p;
      const float r = radius_of(i);
      bounds_.extend(p), r_max = std::max(r_max, r);
      spheres_[std::size_t(i)] = {p.x, p.y, p.z, r * r};
    }
    cell_ = 2.0f * std::max(r_max, 1e-6f);
    reach_min_ = bounds_.min - Vector3(r_max, r_max, r_max), reach_max_ = bounds_.max + Vector3(r_max, r_max, r_max);
    const std::size_t table = std::max<std::size_t>(64, std::bit_ceil(2 * alive.size() + 1));
    mask_ = table - 1;
    start_.assign(table + 1, 0);
    // Two sweeps over the points' cells: count per slot, then fill. A point whose cells share a
    // slot (a hash collision) is listed there once, or photons would count it twice.
    const auto for_each_cell = [&](auto&& f) {
      for (int i : alive) {
        const Sphere& s = spheres_[std::size_t(i)];
        const float r = std::sqrt(s.radius_squared);
        const auto lo = cell_of({s.x - r, s.y - r, s.z - r}), hi = cell_of({s.x + r, s.y + r, s.z + r});
        std::array<std::size_t, 27> slots;  // 8, or up to 27 when rounding widens the span
        int used = 0;
        for (int z = lo[2]; z <= hi[2]; ++z)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x) {
              const std::size_t slot = hash(x, y, z);
              if (std::find(slots.begin(), slots.begin() + used, slot) != slots.begin() + used) continue;
              slots[std::size_t(used++)] = slot;
              f(slot, i);
            }
      }
    };
    for_each_cell([&](std::size_t slot, int) { ++start_[slot + 1]; });
    for (std::size_t s = 1; s <= table; ++s) start_[s] += start_[s - 1];
    items_.resize(start_[table]);
    fill_.assign(start_.begin(), start_.end() - 1);
    for_each_cell([&](std::size_t slot, int i) { items_[fill_[slot]++] = std::uint32_t(i); });
  }

  // Calls f(index) for the points within their radius of p.
  template <typename F>
  void for_each_within(const Point3& p, F&& f) const {
    if (items_.empty()) return;
    // Away from every point (and so outside the cells' integer range): nothing to find.
    if (!(p.x >= reach_min_.x && p.y >= reach_min_.y && p.z >= reach_min_.z && p.x <= reach_max_.x &&
          p.y <= reach_max_.y && p.z <= reach_max_.z))
      return;
    const auto c = cell_of(p);
    const std::size_t h = hash(c[0], c[1], c[2]);
    for (std::uint32_t k = start_[h]; k < start_[h + 1]; ++k) {
      const Sphere& s = spheres_[items_[k]];
      const float dx = s.x - p.x, dy = s.y - p.y, dz = s.z - p.z;
      if (dx * dx + dy * dy + dz * dz <= s.radius_squared) f(int(items_[k]));
    }
  }

 private:
  struct Sphere {
    float x, y, z, radius_squared;
  };
  std::array<int, 3> cell_of(const Point3& p) const {
    // ⌊v⌋ by truncation and a correction: std::floor is a library call on baseline x86-64. The
    // callers keep v well inside the int range (points within the bounds grown by r_max).
    const auto floor_int = [](float v) {
      const int i = int(v);
      return float(i) > v ? i - 1 : i;
    };
    const float inverse = 1.0f / cell_;
    return {floor_int((p.x - bounds_.min.x) * inverse), floor_int((p.y - bounds_.min.y) * inverse),
            floor_int((p.z - bounds_.min.z) * inverse)};
  }
  std::size_t hash(int x, int y, int z) const {
    return (std::size_t(std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u ^ std::uint32_t(z) * 83492791u)) & mask_;
  }
  Bounds3 bounds_;
  Point3 reach_min_, reach_max_;  // the bounds grown by the largest radius
  float cell_ = 1.0f;
  std::size_t mask_ = 0;
  std::vector<std::uint32_t> start_, items_;
  std::vector<std::uint32_t> fill_;  // scratch of build(), a member to keep its memory across passes
  std::vector<Sphere> spheres_;  // by visible point index
};

struct Deposit {
  std::uint32_t point;
  float x, y, z;
};

struct SpectralDeposit {
  std::uint32_t point;
  std::int32_t bucket;
  float value;
};

// Spectral values (λ, L/pdf) of a contribution, for Film "spectral"; null when not wanted.
using SpectralValues = std::vector<std::pair<float, float>>;

// One photon hit gathered into the visible points around it. What those points share is computed
// once per photon: per wavelength Φₖ/(pdfₖ·N) and CMF(λₖ), and the Lambertian f of the last
// diffuse material met, which depends on the wavelengths alone.
template <int N>
class PhotonGather {
 public:
  PhotonGather(const RenderScene& scene, const PhotonHit& photon) : scene_(scene), photon_(photon) {}

  // XYZ the photon adds to vp (before the 1/(π r² N_emitted) of the density estimate).
  Xyz contribution(const VisiblePoint& vp, float bandwidth, SpectralValues* spectral) {
    if (vp.lambda_e > 0.0f) return behind_dispersion(vp, bandwidth, spectral);
    if (!prepared_) prepare();
    SampledSpectrum<N> W = bsdf(vp) * vp.beta;
    if (vp.chain.length > 0)
      for (int k = 0; k < N; ++k) W[k] *= vp.chain.weight(scene_, w_.lambda[k]);
    if constexpr (N == 3)
      if (rgb_) return RgbColorSpace::srgb().xyz_from_rgb({W[0] * weight_[0], W[1] * weight_[1], W[2] * weight_[2]});
    Xyz sum;
    for (int k = 0; k < N; ++k) {
      const float value = W[k] * weight_[k];
      if (value == 0.0f) continue;
      sum = sum + value * cmf_[k];
      if (spectral) spectral->push_back({w_.lambda[k], value});
    }
    return sum;
  }

 private:
  // The per-photon terms, at the first point that needs them (most photon hits reach none).
  void prepare() {
    rgb_ = N == 3 && scene_.integrator.mode == "rgb";  // channels, not wavelengths: linear sRGB
    for (int k = 0; k < N; ++k) {
      w_.lambda[k] = photon_.lambda[k], w_.pdf[k] = photon_.pdf[k];
      weight_[k] = photon_.pdf[k] > 0.0f ? photon_.power[k] / (photon_.pdf[k] * float(N)) : 0.0f;
      if (!rgb_ && weight_[k] != 0.0f) cmf_[k] = cie_cmf(photon_.lambda[k]);
    }
    prepared_ = true;
  }

  SampledSpectrum<N> bsdf(const VisiblePoint& vp) {
    const Material& material = scene_.materials[std::size_t(vp.material)];
    if (std::holds_alternative<DiffuseMaterial>(material)) {
      // Lambertian: the same f for any two directions on one side of the surface.
      if (!(dot(vp.wo, vp.ns) * dot(photon_.wi, vp.ns) > 0.0f)) return SampledSpectrum<N>(0.0f);
      if (vp.material != diffuse_material_) {
        const Vector3 up(0.0f, 0.0f, 1.0f);
        diffuse_f_ = evaluate(material, up, up, w_, TransportMode::radiance);
        diffuse_material_ = vp.material;
      }
      return diffuse_f_;
    }
    const ShadingFrame frame = ShadingFrame::from_normal(vp.ns);
    return evaluate(material, frame.to_local(vp.wo), frame.to_local(photon_.wi), w_, TransportMode::radiance);
  }

  // Behind dispersion: photons near λₑ, box kernel 1/(2h).
  Xyz behind_dispersion(const VisiblePoint& vp, float bandwidth, SpectralValues* spectral) const {
    const Material& material = scene_.materials[std::size_t(vp.material)];
    const ShadingFrame frame = ShadingFrame::from_normal(vp.ns);
    SampledWavelengths<1> we;
    we.lambda[0] = vp.lambda_e, we.pdf[0] = 1.0f;
    const float f = evaluate(material, frame.to_local(vp.wo), frame.to_local(photon_.wi), we, TransportMode::radiance)[0];
    if (!(f > 0.0f)) return {};
    // Measures kept apart: a line λₑ meets photons of that very line (masses, no kernel); a
    // continuous λₑ meets continuous photons through the kernel (densities).
    double flux = 0.0;
    for (int k = 0; k < N; ++k) {
      if (!(photon_.pdf[k] > 0.0f)) continue;
      if (vp.line_e) {
        if (photon_.is_line[k] && photon_.lambda[k] == vp.lambda_e) flux += double(photon_.power[k]) / photon_.pdf[k];
      } else if (!photon_.is_line[k] && std::abs(photon_.lambda[k] - vp.lambda_e) < bandwidth) {
        flux += double(photon_.power[k]) / (photon_.pdf[k] * 2.0 * bandwidth);
      }
    }
    if (flux == 0.0) return {};
    flux /= N;
    const float value = float(vp.beta * f * flux / (double(vp.pdf_e) * kCameraWavelengths));
    if (spectral) spectral->push_back({vp.lambda_e, value});
    return value * cie_cmf(vp.lambda_e);
  }

  const RenderScene& scene_;
  const PhotonHit& photon_;
  bool prepared_ = false, rgb_ = false;
  SampledWavelengths<N> w_;
  std::array<float, N> weight_{};
  std::array<Xyz, N> cmf_{};
  int diffuse_material_ = -1;
  SampledSpectrum<N> diffuse_f_;
};

// Calls f(std::integral_constant<int, N>) for the photon's wavelength count N.
template <typename F>
void dispatch_count(int count, F&& f) {
  switch (count) {
    case 1: return f(std::integral_constant<int, 1>());
    case 3: return f(std::integral_constant<int, 3>());
    case 4: return f(std::integral_constant<int, 4>());
    case 8: return f(std::integral_constant<int, 8>());
    case 16: return f(std::integral_constant<int, 16>());
    case 32: return f(std::integral_constant<int, 32>());
    default: throw std::logic_error("photon with an unsupported wavelength count");
  }
}

// The camera pass for one pixel: light seen directly along the specular chain (returned as XYZ)
// and the visible point at the first non-specular surface, if any.
Xyz trace_eye_path(const RenderScene& scene, int x, int y, std::uint64_t seed, std::uint64_t pass, int max_depth,
                   VisiblePoint& vp, bool& has_vp, SpectralValues* spectral) {
  has_vp = false;
  Rng rng(hash_indices(seed, std::uint64_t(y) * std::uint64_t(scene.film.width) + std::uint64_t(x), pass));
  const bool rgb = scene.integrator.mode == "rgb";
  auto wavelengths = sample_camera_wavelengths(scene, rng.uniform());
  const float px = float(x) + rng.uniform(), py = float(y) + rng.uniform();
  Ray ray = scene.camera->generate_ray(px, py, {rng.uniform(), rng.uniform()});
  SampledSpectrum<kCameraWavelengths> beta(1.0f), L;
  vp.chain.length = 0;
  for (int depth = 0;; ++depth) {
    const std::optional<SurfaceHit> hit = scene.geometry.intersect(ray);
    const Vector3 wo = -normalize(ray.direction);
    L += beta * emission_seen(scene, hit, wo, wavelengths);
    if (!hit) break;
    const int material_index = scene.material_of_geometry[hit->geometry];
    const Material& material = scene.materials[std::size_t(material_index)];
    const ShadingFrame frame = ShadingFrame::from_normal(hit->ns);
    const Vector3 wo_local = frame.to_local(wo);
    if (!is_specular(material)) {
      vp.p = hit->p, vp.ns = hit->ns, vp.ng = hit->ng, vp.wo = wo, vp.material = material_index;
      if (wavelengths.secondaries_terminated()) {  // behind dispersion: valid at the hero only
        vp.lambda_e = wavelengths.lambda[0], vp.pdf_e = wavelengths.pdf[0], vp.beta = beta[0];
        vp.line_e = wavelengths.is_line[0];
      } else {
        vp.lambda_e = 0.0f, vp.pdf_e = 0.0f, vp.beta = 1.0f, vp.line_e = false;
      }
      has_vp = true;
      break;
    }
    if (depth == max_depth || vp.chain.full()) break;
    const float u_lobe = rng.uniform();
    const std::array<float, 2> u{rng.uniform(), rng.uniform()};
    const auto bs = sample(material, wo_local, u_lobe, u, wavelengths, TransportMode::radiance);
    if (!bs || !(bs->pdf > 0.0f)) break;
    beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
    if (beta.is_black()) break;
    vp.chain.add(material, material_index, wo_local, bs->wi, bs->pdf);
    ray = spawn_ray(*hit, frame.from_local(bs->wi));
  }
  if (spectral && !rgb)
    for (int i = 0; i < kCameraWavelengths; ++i)
      if (wavelengths.pdf[i] > 0.0f && L[i] != 0.0f)
        spectral->push_back({wavelengths.lambda[i], L[i] / (wavelengths.pdf[i] * kCameraWavelengths)});
  return camera_radiance_to_xyz(scene, L, wavelengths);
}

}  // namespace

void render_sppm(const RenderScene& scene, const SppmSettings& settings, Film& film, RenderStats& stats,
                 SppmStats& sppm_stats, const RenderControl& control) {
  const int width = film.width(), height = film.height(), pixels = width * height;
  const bool local = settings.radius_mode == "local" || settings.single_eye_pass;
  const PhotonWavelengths photon_wavelengths(scene, settings.photons);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  sppm_stats.bytes_per_visible_point = sizeof(VisiblePoint);

  const std::size_t pixel_count = static_cast<std::size_t>(pixels);
  std::vector<VisiblePoint> points(pixel_count);
  std::vector<char> has_point(pixel_count, 0);
  std::vector<Xyz> direct(pixel_count);
  // Local statistics (Hachisuka & Jensen 2009): per pixel N, R, τ, and the direct light's sum.
  std::vector<double> stat_n(pixel_count, 0.0), stat_radius(pixel_count, 0.0);
  std::vector<std::array<double, 3>> stat_tau(pixel_count, {0, 0, 0}), direct_sum(pixel_count, {0, 0, 0});
  std::uint64_t emitted_total = 0;
  // Film "spectral": per pixel and bucket, the direct light (summed over passes) and τ (local).
  const int buckets = film.bucket_count();
  const std::size_t bucket_values = pixel_count * static_cast<std::size_t>(buckets);
  std::vector<double> direct_buckets(bucket_values, 0.0), tau_buckets(bucket_values, 0.0);
  float radius = settings.initial_radius;
  VisiblePointGrid grid;
  // Per pass, kept here so that their memory is reused: the chunks' deposits and the pass's flux.
  std::vector<std::vector<Deposit>> chunk_deposits;
  std::vector<std::vector<SpectralDeposit>> chunk_spectral;
  std::vector<PhotonTraceStats> chunk_stats;
  std::vector<std::array<double, 3>> flux;
  std::vector<int> photon_hits;
  std::vector<double> flux_buckets;

  double phase_start = 0.0;
  const auto phase_seconds = [&] {
    const double now = elapsed(), d = now - phase_start;
    phase_start = now;
    return d;
  };
  for (int pass = 0; pass < settings.iterations; ++pass) {
    phase_seconds();
    // Eye pass. PPM keeps the hit points of its first pass, but light seen directly is
    // re-sampled every pass (new camera position in the pixel and new wavelengths), so that its
    // noise averages out as the photon estimate's does.
    const bool new_points = pass == 0 || !settings.single_eye_pass;
    tbb::parallel_for(tbb::blocked_range<int>(0, pixels, 64), [&](const tbb::blocked_range<int>& r) {
      VisiblePoint scratch;
      SpectralValues spectral;
      for (int i = r.begin(); i < r.end(); ++i) {
        bool has = false;
        VisiblePoint& vp = new_points ? points[std::size_t(i)] : scratch;
        spectral.clear();
        direct[std::size_t(i)] = trace_eye_path(scene, i % width, i / width, settings.seed, std::uint64_t(pass),
                                                settings.photons.max_depth, vp, has, buckets ? &spectral : nullptr);
        for (const auto& [lambda, value] : spectral)
          if (const int b = film.bucket_of(lambda); b >= 0) direct_buckets[std::size_t(i) * std::size_t(buckets) + std::size_t(b)] += value;
        if (new_points) vp.pixel = i, has_point[std::size_t(i)] = has;
      }
    });
    stats.camera_rays += std::uint64_t(pixels);
    std::vector<int> alive;
    for (int i = 0; i < pixels; ++i)
      if (has_point[std::size_t(i)]) alive.push_back(i);
    sppm_stats.visible_points += alive.size();

    if (pass == 0) {
      if (!(radius > 0.0f)) {
        // Two pixel footprints at the median visible-point distance.
        std::vector<float> distances;
        for (int i : alive) distances.push_back(distance(points[std::size_t(i)].p, scene.camera->generate_ray(float(i % width) + 0.5f, float(i / width) + 0.5f, {0.5f, 0.5f}).origin));
        const Ray a = scene.camera->generate_ray(0.5f * width, 0.5f * height, {0.5f, 0.5f});
        const Ray b = scene.camera->generate_ray(0.5f * width + 1.0f, 0.5f * height, {0.5f, 0.5f});
        const float angle = std::acos(std::clamp(dot(normalize(a.direction), normalize(b.direction)), -1.0f, 1.0f));
        float median = 1.0f;
        if (!distances.empty()) {
          std::nth_element(distances.begin(), distances.begin() + std::ptrdiff_t(distances.size() / 2), distances.end());
          median = distances[distances.size() / 2];
        }
        radius = std::max(2.0f * median * angle, 1e-5f);
      }
      sppm_stats.initial_radius = radius;
      for (double& r : stat_radius) r = radius;
    }
    const auto radius_of = [&](int i) {
      return local ? float(stat_radius[std::size_t(i)]) : radius;
    };
    const auto bandwidth_of = [&](int i) {
      return settings.spectral_bandwidth * radius_of(i) / sppm_stats.initial_radius;
    };
    sppm_stats.eye_seconds += phase_seconds();
    grid.build(points, alive, radius_of);
    sppm_stats.grid_seconds += phase_seconds();

    // Photon pass, in fixed chunks merged in order.
    constexpr int kChunk = 1024;
    const int photon_count = settings.photons_per_iteration;
    const int chunks = (photon_count + kChunk - 1) / kChunk;
    const std::size_t chunk_count = static_cast<std::size_t>(chunks);
    chunk_deposits.resize(chunk_count);
    chunk_spectral.resize(buckets ? chunk_count : 0);
    for (auto& d : chunk_deposits) d.clear();
    for (auto& d : chunk_spectral) d.clear();
    chunk_stats.assign(chunk_count, {});
    tbb::parallel_for(tbb::blocked_range<int>(0, chunks, 1), [&](const tbb::blocked_range<int>& range) {
      for (int c = range.begin(); c < range.end(); ++c) {
        std::vector<Deposit>& out = chunk_deposits[std::size_t(c)];
        SpectralValues spectral;
        const auto deposit = [&](const PhotonHit& photon) {
          dispatch_count(photon.count, [&](auto n) {
            PhotonGather<decltype(n)::value> gather(scene, photon);
            grid.for_each_within(photon.hit->p, [&](int i) {
              const VisiblePoint& vp = points[std::size_t(i)];
              if (dot(vp.ng, photon.hit->ng) < 0.5f) return;  // another surface (a thin wall, a corner)
              spectral.clear();
              const Xyz xyz = gather.contribution(vp, bandwidth_of(i), buckets ? &spectral : nullptr);
              if (xyz.x != 0.0f || xyz.y != 0.0f || xyz.z != 0.0f) out.push_back({std::uint32_t(i), xyz.x, xyz.y, xyz.z});
              for (const auto& [lambda, value] : spectral)
                if (const int b = film.bucket_of(lambda); b >= 0) chunk_spectral[std::size_t(c)].push_back({std::uint32_t(i), b, value});
            });
          });
        };
        const int end = std::min(photon_count, (c + 1) * kChunk);
        for (int k = c * kChunk; k < end; ++k)
          trace_photon(scene, settings.photons, photon_wavelengths, settings.seed, std::uint64_t(pass), std::uint64_t(k),
                       deposit, chunk_stats[std::size_t(c)]);
      }
    });
    sppm_stats.photon_seconds += phase_seconds();
    flux.assign(pixel_count, {0, 0, 0});
    photon_hits.assign(pixel_count, 0);
    flux_buckets.assign(bucket_values, 0.0);
    for (int c = 0; c < chunks; ++c) {
      for (const Deposit& d : chunk_deposits[std::size_t(c)]) {
        auto& f = flux[d.point];
        f[0] += d.x, f[1] += d.y, f[2] += d.z;
        ++photon_hits[d.point];
      }
      if (buckets)
        for (const SpectralDeposit& d : chunk_spectral[std::size_t(c)])
          flux_buckets[std::size_t(d.point) * std::size_t(buckets) + std::size_t(d.bucket)] += d.value;
      sppm_stats.photon_bounces += chunk_stats[std::size_t(c)].bounces;
      sppm_stats.deposits += chunk_stats[std::size_t(c)].deposits;
      stats.rays += chunk_stats[std::size_t(c)].rays;
    }
    sppm_stats.photons += std::uint64_t(photon_count);
    emitted_total += std::uint64_t(photon_count);

    // The pass's estimate.
    if (!local) {
      const double norm = 1.0 / (std::numbers::pi * double(radius) * radius * double(photon_count));
      for (int i = 0; i < pixels; ++i) {
        const Xyz& d = direct[std::size_t(i)];
        const auto& f = flux[std::size_t(i)];
        film.add_xyz(i % width, i / width, {float(d.x + f[0] * norm), float(d.y + f[1] * norm), float(d.z + f[2] * norm)});
        for (int b = 0; b < buckets; ++b) {
          const std::size_t j = std::size_t(i) * std::size_t(buckets) + std::size_t(b);
          film.add_spectral(i % width, i / width, b, float(direct_buckets[j] + flux_buckets[j] * norm));
          direct_buckets[j] = 0.0;
        }
      }
      sppm_stats.final_radius = radius;
      radius *= std::sqrt((float(pass + 1) + settings.alpha) / float(pass + 2));  // Knaus & Zwicker 2011, Eq. 20
    } else {
      for (int i = 0; i < pixels; ++i) {
        auto& ds = direct_sum[std::size_t(i)];
        ds[0] += direct[std::size_t(i)].x, ds[1] += direct[std::size_t(i)].y, ds[2] += direct[std::size_t(i)].z;
        const int m = photon_hits[std::size_t(i)];
        if (m == 0) continue;
        // Hachisuka & Jensen 2009: N' = N + αM, R' = R √(N'/(N + M)), τ' = (τ + Φ) R'²/R².
        const double n = stat_n[std::size_t(i)], n_new = n + settings.alpha * m;
        const double r = stat_radius[std::size_t(i)], r_new = r * std::sqrt(n_new / (n + m));
        auto& tau = stat_tau[std::size_t(i)];
        const double shrink = (r_new * r_new) / (r * r);
        for (int k = 0; k < 3; ++k) tau[k] = (tau[k] + flux[std::size_t(i)][std::size_t(k)]) * shrink;
        for (int b = 0; b < buckets; ++b) {
          const std::size_t j = std::size_t(i) * std::size_t(buckets) + std::size_t(b);
          tau_buckets[j] = (tau_buckets[j] + flux_buckets[j]) * shrink;
        }
        stat_n[std::size_t(i)] = n_new, stat_radius[std::size_t(i)] = r_new;
      }
    }
    sppm_stats.estimate_seconds += phase_seconds();
    if (control.finish_pass(pass + 1, settings.iterations, elapsed(), stats)) break;
  }
  if (local) {
    const int passes = std::max(stats.passes, 1);
    double r_sum = 0.0;
    for (int i = 0; i < pixels; ++i) {
      const auto& tau = stat_tau[std::size_t(i)];
      const auto& ds = direct_sum[std::size_t(i)];
      const double r = stat_radius[std::size_t(i)];
      r_sum += r;
      const double norm = 1.0 / (std::numbers::pi * r * r * double(emitted_total));
      film.add_xyz(i % width, i / width,
                   {float(ds[0] / passes + tau[0] * norm), float(ds[1] / passes + tau[1] * norm),
                    float(ds[2] / passes + tau[2] * norm)});
      for (int b = 0; b < buckets; ++b) {
        const std::size_t j = std::size_t(i) * std::size_t(buckets) + std::size_t(b);
        film.add_spectral(i % width, i / width, b, float(direct_buckets[j] / passes + tau_buckets[j] * norm));
      }
    }
    sppm_stats.final_radius = float(r_sum / pixels);
  }
}

}  // namespace prism
