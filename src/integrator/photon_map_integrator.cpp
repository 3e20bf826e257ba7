#include "integrator/photon_map_integrator.h"

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <numbers>

#include "integrator/eye_chain.h"
#include "integrator/photon_tracer.h"
#include "material/frame.h"
#include "spectrum/color_space.h"
#include "util/error.h"

namespace prism {
namespace {

// Stored photons: position, surface normal, incident direction, and their wavelengths with the
// weight (1/N)·Φₖ/pdfₖ of each, in a shared pool.
struct StoredPhoton {
  Point3 p;
  Normal3 ng;
  Vector3 wi;
  std::uint32_t first;
  std::uint8_t count;
};

struct PhotonMap {
  std::vector<StoredPhoton> photons;
  std::vector<float> lambda, weight;  // pool
  std::vector<std::uint8_t> line;     // pool: the wavelength came from a spectral line
  double emitted = 1.0;

  // nanoflann's dataset interface.
  std::size_t kdtree_get_point_count() const { return photons.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return photons[i].p[int(dim)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }

  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PhotonMap>, PhotonMap, 3, std::uint32_t>;
  std::unique_ptr<Tree> tree;
  void build() {
    tree = std::make_unique<Tree>(3, *this, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree->buildIndex();
  }
  void add(const PhotonHit& h) {
    photons.push_back({h.hit->p, h.hit->ng, h.wi, std::uint32_t(lambda.size()), std::uint8_t(h.count)});
    for (int k = 0; k < h.count; ++k) {
      lambda.push_back(h.lambda[k]);
      line.push_back(h.is_line[k] ? 1 : 0);
      weight.push_back(h.pdf[k] > 0.0f ? h.power[k] / (h.pdf[k] * float(h.count)) : 0.0f);
    }
  }
  void append(PhotonMap&& other) {
    const auto offset = std::uint32_t(lambda.size());
    for (StoredPhoton p : other.photons) p.first += offset, photons.push_back(p);
    lambda.insert(lambda.end(), other.lambda.begin(), other.lambda.end());
    weight.insert(weight.end(), other.weight.begin(), other.weight.end());
    line.insert(line.end(), other.line.begin(), other.line.end());
  }
};

// A point where light is estimated: its surface, the direction to the viewer, and the eye
// throughput's wavelength-dependent parts before it (a specular chain, and for final-gather
// points the diffuse bounce at x and the chain after it).
struct ShadingPoint {
  Point3 p;
  Normal3 ns, ng;
  Vector3 wo;
  int material;
  EyeChain before;
  // Final gather: the bounce at x (its material, local frame directions, pdf) and the chain to y.
  bool gathered = false;
  int x_material = 0;
  Normal3 x_ns;
  Vector3 x_wo, x_wi;  // world
  float x_pdf = 1.0f;
  EyeChain after;
  // Behind dispersion the eye path holds for its hero wavelength λₑ only (pdf in the camera's
  // convention): photons within ±bandwidth of it count, with a box kernel (cf. sppm).
  float lambda_e = 0.0f, pdf_e = 1.0f;
  bool line_e = false;  // λₑ from a line: matched by photons of that line only, without kernel
};

constexpr float kDispersiveBandwidth = 10.0f;  // nm

bool same_side(const Normal3& a, const Normal3& b) { return dot(a, b) > 0.5f; }

// Σ over the k nearest photons of W(λ)·f(λ)·weight·CMF(λ) / (π r²), r the k-th distance (RGB
// mode: the photons' "wavelengths" are the channels, summed as linear sRGB).
using SpectralValues = std::vector<std::pair<float, float>>;  // (λ, L/pdf) for Film "spectral"

Xyz estimate(const RenderScene& scene, const PhotonMap& map, const ShadingPoint& sp, int k, float max_distance,
             SpectralValues* spectral, float scale = 1.0f) {
  if (!map.tree || map.photons.empty()) return {};
  const auto capacity = static_cast<std::size_t>(k);
  std::vector<std::uint32_t> index(capacity);
  std::vector<float> dist2(capacity);
  nanoflann::KNNResultSet<float, std::uint32_t> result(capacity);
  result.init(index.data(), dist2.data());
  const float query[3] = {sp.p.x, sp.p.y, sp.p.z};
  map.tree->findNeighbors(result, query, nanoflann::SearchParams());
  const std::size_t found = result.size();
  if (found == 0) return {};
  float r2 = dist2[found - 1];
  if (found < std::size_t(k)) r2 = max_distance * max_distance;  // too few: the search radius is the bound
  r2 = std::min(r2, max_distance * max_distance);
  if (!(r2 > 0.0f)) return {};
  const Material& material = scene.materials[std::size_t(sp.material)];
  const ShadingFrame frame = ShadingFrame::from_normal(sp.ns);
  const Vector3 wo = frame.to_local(sp.wo);
  const bool rgb = scene.integrator.mode == "rgb";
  Xyz sum;
  std::array<float, 3> rgb_sum{};
  for (std::size_t i = 0; i < found; ++i) {
    if (dist2[i] > r2) continue;
    const StoredPhoton& ph = map.photons[index[i]];
    if (!same_side(ph.ng, sp.ng)) continue;
    const Vector3 wi = frame.to_local(ph.wi);
    for (int j = 0; j < ph.count; ++j) {
      float lambda = map.lambda[ph.first + std::uint32_t(j)];
      float kernel = 1.0f;
      if (sp.lambda_e > 0.0f) {
        const bool photon_line = map.line[ph.first + std::uint32_t(j)] != 0;
        if (sp.line_e) {  // masses: the very line, no kernel
          if (!photon_line || lambda != sp.lambda_e) continue;
          kernel = 1.0f / (sp.pdf_e * float(kCameraWavelengths));
        } else {  // densities: continuous photons through the kernel
          if (photon_line || std::abs(lambda - sp.lambda_e) >= kDispersiveBandwidth) continue;
          kernel = 1.0f / (2.0f * kDispersiveBandwidth * sp.pdf_e * float(kCameraWavelengths));
        }
        lambda = sp.lambda_e;
      }
      SampledWavelengths<1> w;
      w.lambda[0] = lambda, w.pdf[0] = 1.0f;
      float value = evaluate(material, wo, wi, w, TransportMode::radiance)[0] * map.weight[ph.first + std::uint32_t(j)] * kernel;
      if (value == 0.0f) continue;
      value *= sp.before.weight(scene, lambda);
      if (sp.gathered) {
        const Material& xm = scene.materials[std::size_t(sp.x_material)];
        const ShadingFrame xf = ShadingFrame::from_normal(sp.x_ns);
        const Vector3 xi = xf.to_local(sp.x_wi);
        value *= evaluate(xm, xf.to_local(sp.x_wo), xi, w, TransportMode::radiance)[0] * std::abs(xi.z) / sp.x_pdf;
        value *= sp.after.weight(scene, lambda);
      }
      if (rgb) {
        rgb_sum[std::size_t(lambda)] += value;
        continue;
      }
      sum = sum + value * cie_cmf(lambda);
      if (spectral) spectral->push_back({lambda, value * float(scale / (std::numbers::pi * double(r2) * map.emitted))});
    }
  }
  if (rgb) sum = RgbColorSpace::srgb().xyz_from_rgb({rgb_sum[0], rgb_sum[1], rgb_sum[2]});
  return float(1.0 / (std::numbers::pi * double(r2) * map.emitted)) * sum;
}

// Follows a ray through specular surfaces (recording them) to the first non-specular one.
std::optional<SurfaceHit> to_diffuse(const RenderScene& scene, Ray ray, EyeChain& chain, SampledWavelengths<kCameraWavelengths>& w,
                                     Rng& rng, int max_depth, int* material_index, Vector3* wo_out) {
  for (int depth = 0; depth <= max_depth; ++depth) {
    const auto hit = scene.geometry.intersect(ray);
    if (!hit) return std::nullopt;
    const int mi = scene.material_of_geometry[hit->geometry];
    const Material& m = scene.materials[std::size_t(mi)];
    if (!is_specular(m)) {
      *material_index = mi;
      *wo_out = -normalize(ray.direction);
      return hit;
    }
    if (chain.full()) return std::nullopt;
    const ShadingFrame frame = ShadingFrame::from_normal(hit->ns);
    const Vector3 wo = frame.to_local(-normalize(ray.direction));
    const float u_lobe = rng.uniform();
    const auto bs = sample(m, wo, u_lobe, {rng.uniform(), rng.uniform()}, w, TransportMode::radiance);
    if (!bs || !(bs->pdf > 0.0f)) return std::nullopt;
    chain.add(m, mi, wo, bs->wi, bs->pdf);
    ray = spawn_ray(*hit, frame.from_local(bs->wi));
  }
  return std::nullopt;
}

}  // namespace

void render_photon_map(const RenderScene& scene, const PhotonMapSettings& settings, int samples_per_pixel,
                       std::uint64_t seed, Film& film, RenderStats& stats, PhotonMapStats& map_stats,
                       const RenderControl& control) {
  const auto start = std::chrono::steady_clock::now();
  const PhotonWavelengths wavelengths(scene, settings.photons);
  PhotonMap direct_map, indirect_map, caustic_map;

  // Pass 1: photons, in fixed chunks merged in order (deterministic for any thread count).
  const auto shoot = [&](int count, std::uint64_t pass, bool caustic_only) {
    constexpr int kChunk = 2048;
    const int chunks = (count + kChunk - 1) / kChunk;
    std::vector<std::array<PhotonMap, 3>> parts(static_cast<std::size_t>(chunks));
    std::vector<PhotonTraceStats> part_stats(static_cast<std::size_t>(chunks));
    tbb::parallel_for(0, chunks, [&](int c) {
      auto& maps = parts[std::size_t(c)];
      const std::function<void(const PhotonHit&)> deposit = [&](const PhotonHit& h) {
        if (caustic_only) {
          if (h.caustic) maps[2].add(h);
        } else if (h.depth == 0) {
          maps[0].add(h);
        } else if (!h.caustic) {
          maps[1].add(h);
        }
      };
      for (int i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i)
        trace_photon(scene, settings.photons, wavelengths, seed, pass, std::uint64_t(i), deposit, part_stats[std::size_t(c)]);
    });
    for (int c = 0; c < chunks; ++c) {
      auto& maps = parts[std::size_t(c)];
      direct_map.append(std::move(maps[0]));
      indirect_map.append(std::move(maps[1]));
      caustic_map.append(std::move(maps[2]));
      map_stats.photon_bounces += part_stats[std::size_t(c)].bounces;
      stats.rays += part_stats[std::size_t(c)].rays;
    }
  };
  shoot(settings.photons_global, 0, false);
  shoot(settings.photons_caustic, 1, true);
  direct_map.emitted = indirect_map.emitted = std::max(1, settings.photons_global);
  caustic_map.emitted = std::max(1, settings.photons_caustic);
  for (PhotonMap* m : {&direct_map, &indirect_map, &caustic_map}) m->build();
  map_stats.stored_photons = direct_map.photons.size() + indirect_map.photons.size();
  map_stats.stored_caustic_photons = caustic_map.photons.size();
  map_stats.photon_bytes = (map_stats.stored_photons + map_stats.stored_caustic_photons) * sizeof(StoredPhoton) +
                           (direct_map.lambda.size() + indirect_map.lambda.size() + caustic_map.lambda.size()) * 2 * sizeof(float);

  const Bounds3 b = scene.geometry.bounds();
  const float max_distance = settings.max_distance > 0.0f ? settings.max_distance : 0.05f * 0.5f * length(b.diagonal());
  const int k = std::max(1, settings.nearest);
  const int width = film.width(), height = film.height();

  // Pass 2: the eye pass, one sample per pixel per pass.
  for (int s = 0; s < samples_per_pixel; ++s) {
    tbb::parallel_for(tbb::blocked_range<int>(0, width * height, 16), [&](const tbb::blocked_range<int>& range) {
      for (int i = range.begin(); i < range.end(); ++i) {
        const int x = i % width, y = i / width;
        Rng rng(hash_indices(seed, std::uint64_t(i), std::uint64_t(s) + 1000003));
        auto w = sample_camera_wavelengths(scene, rng.uniform());
        Ray ray = scene.camera->generate_ray(float(x) + rng.uniform(), float(y) + rng.uniform(), {rng.uniform(), rng.uniform()});
        SampledSpectrum<kCameraWavelengths> beta(1.0f), L;
        Xyz photon_light;
        SpectralValues spectral;
        SpectralValues* sv = film.has_buckets() && scene.integrator.mode != "rgb" ? &spectral : nullptr;
        ShadingPoint sp;
        for (int depth = 0; depth <= settings.photons.max_depth; ++depth) {
          const auto hit = scene.geometry.intersect(ray);
          const Vector3 wo = -normalize(ray.direction);
          L += beta * emission_seen(scene, hit, wo, w);
          if (!hit) break;
          const int mi = scene.material_of_geometry[hit->geometry];
          const Material& material = scene.materials[std::size_t(mi)];
          const ShadingFrame frame = ShadingFrame::from_normal(hit->ns);
          const Vector3 wo_local = frame.to_local(wo);
          if (!is_specular(material)) {
            // Direct light by next-event estimation at the camera's wavelengths.
            if (const auto chosen = scene.light_sampler->sample(rng.uniform())) {
              const std::array<float, 2> u{rng.uniform(), rng.uniform()};
              if (const auto ls = sample_li(scene.lights[chosen->first], hit->p, u, rng.uniform(), w)) {
                const Vector3 wi = frame.to_local(ls->wi);
                const auto f = evaluate(material, wo_local, wi, w, TransportMode::radiance) * std::abs(wi.z);
                float t_max = 0.0f;
                const Ray shadow = spawn_ray_to(*hit, ls->p_light, &t_max);
                if (!f.is_black() && !scene.geometry.occluded(shadow, t_max))
                  L += beta * f * ls->L / (chosen->second * ls->pdf);
              }
            }
            sp.p = hit->p, sp.ns = hit->ns, sp.ng = hit->ng, sp.wo = wo, sp.material = mi;
            if (w.secondaries_terminated()) sp.lambda_e = w.lambda[0], sp.pdf_e = w.pdf[0], sp.line_e = w.is_line[0];
            photon_light = photon_light + estimate(scene, caustic_map, sp, k, max_distance, sv);
            if (!settings.final_gather) {
              photon_light = photon_light + estimate(scene, indirect_map, sp, k, max_distance, sv);
            } else {
              const int n = std::max(1, settings.final_gather_samples);
              for (int g = 0; g < n; ++g) {
                SampledWavelengths<kCameraWavelengths> gw = w;
                const float u_lobe = rng.uniform();
                const auto bs = sample(material, wo_local, u_lobe, {rng.uniform(), rng.uniform()}, gw, TransportMode::radiance);
                if (!bs || bs->specular || !(bs->pdf > 0.0f)) continue;
                ShadingPoint gp;
                gp.before = sp.before;
                gp.gathered = true;
                gp.x_material = mi, gp.x_ns = hit->ns, gp.x_wo = wo, gp.x_wi = frame.from_local(bs->wi), gp.x_pdf = bs->pdf;
                int gm = 0;
                const auto yh = to_diffuse(scene, spawn_ray(*hit, gp.x_wi), gp.after, gw, rng, settings.photons.max_depth, &gm, &gp.wo);
                if (!yh) continue;
                gp.p = yh->p, gp.ns = yh->ns, gp.ng = yh->ng, gp.material = gm;
                if (gw.secondaries_terminated()) gp.lambda_e = gw.lambda[0], gp.pdf_e = gw.pdf[0], gp.line_e = gw.is_line[0];
                const float share = 1.0f / float(n);
                Xyz e = estimate(scene, direct_map, gp, k, max_distance, sv, share) +
                        estimate(scene, indirect_map, gp, k, max_distance, sv, share) +
                        estimate(scene, caustic_map, gp, k, max_distance, sv, share);
                photon_light = photon_light + (1.0f / float(n)) * e;
              }
            }
            break;
          }
          if (depth == settings.photons.max_depth || sp.before.full()) break;
          const float u_lobe = rng.uniform();
          const auto bs = sample(material, wo_local, u_lobe, {rng.uniform(), rng.uniform()}, w, TransportMode::radiance);
          if (!bs || !(bs->pdf > 0.0f)) break;
          beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
          sp.before.add(material, mi, wo_local, bs->wi, bs->pdf);
          ray = spawn_ray(*hit, frame.from_local(bs->wi));
        }
        film.add_xyz(x, y, camera_radiance_to_xyz(scene, L, w) + photon_light);
        if (sv) {
          for (int j = 0; j < kCameraWavelengths; ++j)
            if (w.pdf[j] > 0.0f) film.add_spectral(x, y, film.bucket_of(w.lambda[j]), L[j] / (w.pdf[j] * kCameraWavelengths));
          for (const auto& [lambda, value] : spectral) film.add_spectral(x, y, film.bucket_of(lambda), value);
        }
      }
    });
    stats.camera_rays += std::uint64_t(width) * std::uint64_t(height);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (control.finish_pass(s + 1, samples_per_pixel, seconds, stats)) break;
  }
}

}  // namespace prism
