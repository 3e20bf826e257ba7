#include "integrator/photon_map_integrator.h"

#include <nanoflann.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <numbers>

#include "integrator/eye_path.h"
#include "integrator/photon_tracer.h"
#include "util/error.h"
#include "util/json.h"
#include "util/memory.h"

namespace prism {
namespace {

// Stored photons: position, surface normal, incident direction, and their wavelengths with the
// weight Φₖ/(pdfₖ·N) of each, in a shared pool.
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
    const PhotonRecord& r = h.photon;
    photons.push_back({h.hit->p, r.ng, r.wi, std::uint32_t(lambda.size()), std::uint8_t(r.count)});
    lambda.insert(lambda.end(), r.lambda, r.lambda + r.count);
    weight.insert(weight.end(), r.weight, r.weight + r.count);
    line.insert(line.end(), r.is_line, r.is_line + r.count);
  }
  void append(PhotonMap&& other) {
    const auto offset = std::uint32_t(lambda.size());
    for (StoredPhoton p : other.photons) p.first += offset, photons.push_back(p);
    lambda.insert(lambda.end(), other.lambda.begin(), other.lambda.end());
    weight.insert(weight.end(), other.weight.begin(), other.weight.end());
    line.insert(line.end(), other.line.begin(), other.line.end());
  }
  PhotonRecord record(std::uint32_t i) const {
    const StoredPhoton& p = photons[i];
    return {p.ng, p.wi, p.count, &lambda[p.first], &weight[p.first], &line[p.first]};
  }
};

// Σ over the k nearest photons of the photon kernel at vp, divided by π r² N_emitted, r the k-th
// distance (bounded by max_distance); spectral values (for Film "spectral") scaled alike.
Xyz estimate(const RenderScene& scene, const PhotonMap& map, const VisiblePoint& vp, const PhotonMapSettings& settings,
             float max_distance, SpectralValues* spectral, float scale = 1.0f) {
  if (!map.tree || map.photons.empty()) return {};
  const auto capacity = static_cast<std::size_t>(settings.nearest);
  std::vector<std::uint32_t> index(capacity);
  std::vector<float> dist2(capacity);
  nanoflann::KNNResultSet<float, std::uint32_t> result(capacity);
  result.init(index.data(), dist2.data());
  const float query[3] = {vp.p.x, vp.p.y, vp.p.z};
  map.tree->findNeighbors(result, query, nanoflann::SearchParams());
  const std::size_t found = result.size();
  if (found == 0) return {};
  float r2 = dist2[found - 1];
  if (found < capacity) r2 = max_distance * max_distance;  // too few: the search radius is the bound
  r2 = std::min(r2, max_distance * max_distance);
  if (!(r2 > 0.0f)) return {};
  const float norm = float(scale / (std::numbers::pi * double(r2) * map.emitted));
  const std::size_t first_value = spectral ? spectral->size() : 0;
  Xyz sum;
  for (std::size_t i = 0; i < found; ++i) {
    if (dist2[i] > r2) continue;
    const PhotonRecord photon = map.record(index[i]);
    with_photon_contribution(scene, photon, settings.normal_threshold, [&](auto& contribution) {
      if (const std::optional<Xyz> xyz = contribution.at(vp, settings.spectral_bandwidth, spectral)) sum = sum + *xyz;
    });
  }
  if (spectral)
    for (std::size_t i = first_value; i < spectral->size(); ++i) (*spectral)[i].value *= norm;
  return norm * sum;
}

}  // namespace

template <typename W>
void PhotonMapIntegrator::render_with(Film& film, RenderStats& stats, const RenderControl& control) {
  const RenderScene& scene = scene_;
  const PhotonMapSettings& settings = settings_;
  const int width = film.width(), height = film.height();
  if (std::uint64_t(width) * std::uint64_t(height) > std::uint64_t(std::numeric_limits<int>::max()))
    throw InputError(fmt::format("photonmap: a {}×{} film has more pixels than it can index (2³¹)", width, height));
  // Every photon that reaches a surface is stored at least once: a lower bound, checked first.
  const std::uint64_t photons = std::uint64_t(settings.photons_global) + std::uint64_t(settings.photons_caustic);
  const int lanes = scene.rgb() ? 3 : settings.photons.effective_wavelength_count();
  check_fits_in_memory(saturating_product(photons, sizeof(StoredPhoton) + std::uint64_t(lanes) * (2 * sizeof(float) + 1)),
                       fmt::format("photonmap with {} photons", photons));
  const auto start = std::chrono::steady_clock::now();
  const PhotonWavelengths wavelengths(scene, settings.photons);
  PhotonMap direct_map, indirect_map, caustic_map;

  // Pass 1: photons, in fixed chunks merged in order (deterministic for any thread count).
  const auto shoot = [&](int count, std::uint64_t pass, bool caustic_only) {
    constexpr int kChunk = 2048;
    const int chunks = int((std::int64_t(count) + kChunk - 1) / kChunk);
    std::vector<std::array<PhotonMap, 3>> parts(static_cast<std::size_t>(chunks));
    std::vector<PhotonTraceStats> part_stats(static_cast<std::size_t>(chunks));
    tbb::parallel_for(0, chunks, [&](int c) {
      if (control.stop_requested()) return;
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
      const std::int64_t end = std::min<std::int64_t>(count, std::int64_t(c + 1) * kChunk);
      for (std::int64_t i = std::int64_t(c) * kChunk; i < end; ++i)
        trace_photon(scene, settings.photons, wavelengths, settings.seed, pass, std::uint64_t(i), deposit,
                     part_stats[std::size_t(c)]);
    });
    for (int c = 0; c < chunks; ++c) {
      auto& maps = parts[std::size_t(c)];
      direct_map.append(std::move(maps[0]));
      indirect_map.append(std::move(maps[1]));
      caustic_map.append(std::move(maps[2]));
      stats_.photon_bounces += part_stats[std::size_t(c)].bounces;
      stats.rays += part_stats[std::size_t(c)].rays;
    }
  };
  shoot(settings.photons_global, 0, false);
  shoot(settings.photons_caustic, 1, true);
  if (control.stop_requested()) return control.stop_within_pass(0, stats);  // incomplete maps: nothing to render
  direct_map.emitted = indirect_map.emitted = std::max(1, settings.photons_global);
  caustic_map.emitted = std::max(1, settings.photons_caustic);
  for (PhotonMap* m : {&direct_map, &indirect_map, &caustic_map}) {
    if (control.stop_requested()) return control.stop_within_pass(0, stats);  // between the kd-tree builds
    m->build();
  }
  stats_.stored_photons = direct_map.photons.size() + indirect_map.photons.size();
  stats_.stored_caustic_photons = caustic_map.photons.size();
  stats_.photon_bytes = (stats_.stored_photons + stats_.stored_caustic_photons) * sizeof(StoredPhoton) +
                        (direct_map.lambda.size() + indirect_map.lambda.size() + caustic_map.lambda.size()) *
                            (2 * sizeof(float) + 1);

  const Bounds3 b = scene.geometry.bounds();
  const float max_distance = settings.max_distance > 0.0f ? settings.max_distance : 0.05f * 0.5f * length(b.diagonal());
  const EyeWalkOptions eye_options{settings.photons.max_depth, EmissionAfterScatter::none, -1, true, film.has_gbuffer()};

  // Pass 2: the eye pass, one sample per pixel per pass.
  for (int s = 0; s < settings.samples_per_pixel; ++s) {
    tbb::parallel_for(tbb::blocked_range<int>(0, width * height, 16), [&](const tbb::blocked_range<int>& range) {
      if (control.stop_requested()) return;
      SpectralValues spectral;
      PixelSampler sampler(scene.sampler, settings.seed, settings.samples_per_pixel);
      for (int i = range.begin(); i < range.end(); ++i) {
        const int x = i % width, y = i / width;
        sampler.start(x, y, std::uint64_t(s));
        const CameraSample<W> camera = sample_camera<W>(scene, x, y, sampler);
        EyeWalk<W> walk(scene, camera, eye_options);
        Xyz photon_light;
        spectral.clear();
        SpectralValues* sv = film.has_buckets() ? &spectral : nullptr;
        if (walk.next_vertex(sampler, stats) && walk.depth() < settings.photons.max_depth) {
          walk.radiance() += walk.direct_light(sampler, stats, false);
          const VisiblePoint vp = make_visible_point(walk);
          photon_light = photon_light + estimate(scene, caustic_map, vp, settings, max_distance, sv);
          if (!settings.final_gather) {
            photon_light = photon_light + estimate(scene, indirect_map, vp, settings, max_distance, sv);
          } else {
            const int n = settings.final_gather_samples;
            const float share = 1.0f / float(n);
            for (int g = 0; g < n; ++g) {
              EyeWalk<W> gather = walk;  // x's chain and wavelengths, continued by a BSDF ray to y
              if (!gather.scatter(sampler) || !gather.next_vertex(sampler, stats) || gather.depth() >= settings.photons.max_depth)
                continue;
              const VisiblePoint gp = make_visible_point(gather);
              photon_light = photon_light + estimate(scene, direct_map, gp, settings, max_distance, sv, share) +
                             estimate(scene, indirect_map, gp, settings, max_distance, sv, share) +
                             estimate(scene, caustic_map, gp, settings, max_distance, sv, share);
            }
          }
        }
        // The pixel filter's weight: Σ w·L / Σ w, as the path tracer's film.
        const float scale = film.add_xyz(x, y, radiance_to_xyz(walk.radiance(), walk.wavelengths()) + photon_light,
                                         camera.filter_weight);
        film.add_gbuffer(x, y, walk.gbuffer(), camera.filter_weight);
        if (sv) {
          append_spectral_values(walk.radiance(), walk.wavelengths(), spectral);
          for (const auto& [lambda, value] : spectral) film.add_spectral(x, y, film.bucket_of(lambda), scale * value);
        }
      }
    });
    stats.camera_rays += std::uint64_t(width) * std::uint64_t(height);
    if (control.stop_requested()) {
      control.stop_within_pass(s, stats);
      break;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (control.finish_pass(s + 1, settings.samples_per_pixel, seconds, stats)) break;
  }
}

void PhotonMapIntegrator::render(Film& film, RenderStats& stats, const RenderControl& control) {
  stats_ = {};
  if (scene_.rgb()) render_with<RgbChannels>(film, stats, control);
  else render_with<CameraWavelengths>(film, stats, control);
}

std::string PhotonMapIntegrator::settings_json() const {
  const PhotonMapSettings& s = settings_;
  return fmt::format(
      "\"pixelsamples\": {}, \"photons\": {}, \"causticphotons\": {}, \"nearest\": {}, \"maxdist\": {}, "
      "\"finalgather\": {}, \"finalgathersamples\": {}, \"normalthreshold\": {}, \"spectralbandwidth\": {}, "
      "\"seed\": {}, {}",
      s.samples_per_pixel, s.photons_global, s.photons_caustic, s.nearest, json_number(s.max_distance), s.final_gather,
      s.final_gather_samples, json_number(s.normal_threshold), json_number(s.spectral_bandwidth), s.seed,
      to_json(s.photons));
}

std::string PhotonMapIntegrator::stats_json() const {
  return fmt::format("\"photons\": {}, \"photon_bounces\": {}, \"stored_photons\": {}, \"stored_caustic_photons\": {}, "
                     "\"photon_bytes\": {}",
                     std::uint64_t(settings_.photons_global) + std::uint64_t(settings_.photons_caustic),
                     stats_.photon_bounces, stats_.stored_photons, stats_.stored_caustic_photons, stats_.photon_bytes);
}

std::unique_ptr<Integrator> create_photon_map_integrator(const SceneDescription& d, const RenderScene& scene,
                                                         const IntegratorOverrides& overrides) {
  const ParameterList& ip = d.integrator.params;
  const auto where = [&](const char* name) { return ip.has(name) ? ip.find(name)->where : d.integrator.where; };
  PhotonMapSettings s;
  s.photons = parse_photon_settings(d.integrator, overrides);
  s.samples_per_pixel = overrides.samples_per_pixel > 0 ? overrides.samples_per_pixel
                                                        : sampler_pixel_samples(d, s.samples_per_pixel);
  s.photons_global = ip.get_int("photons", s.photons_global);
  if (overrides.photons > 0) s.photons_global = overrides.photons;
  s.photons_caustic = ip.get_int("causticphotons", s.photons_caustic);
  s.nearest = ip.get_int("nearest", s.nearest);
  s.max_distance = ip.get_float("maxdist", s.max_distance);
  s.final_gather = ip.get_bool("finalgather", s.final_gather);
  s.final_gather_samples = ip.get_int("finalgathersamples", s.final_gather_samples);
  s.normal_threshold = ip.get_float("normalthreshold", s.normal_threshold);
  s.spectral_bandwidth = ip.get_float("spectralbandwidth", s.spectral_bandwidth);
  s.seed = overrides.seed;
  const auto require = [&](bool ok, const char* name, const char* expected) {
    if (!ok) throw InputError(where(name), fmt::format("{}: expected {}", name, expected));
  };
  require(s.photons_global >= 0, "photons", "0 or more");
  require(s.photons_caustic >= 0, "causticphotons", "0 or more");
  require(s.nearest >= 1, "nearest", "1 or more");
  require(s.final_gather_samples >= 1, "finalgathersamples", "1 or more");
  require(s.max_distance >= 0.0f, "maxdist", "0 (from the scene's size) or a positive distance");
  require(s.normal_threshold >= -1.0f && s.normal_threshold <= 1.0f, "normalthreshold", "a cosine, from -1 to 1");
  require(s.spectral_bandwidth > 0.0f, "spectralbandwidth", "a positive number");
  if (s.samples_per_pixel <= 0) throw InputError(d.sampler.where, "pixelsamples: expected a positive number");
  return std::make_unique<PhotonMapIntegrator>(scene, s);
}

}  // namespace prism
