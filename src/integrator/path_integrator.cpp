#include "integrator/path_integrator.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <fmt/format.h>

#include "integrator/eye_path.h"

namespace prism {

template <typename W>
void PathIntegrator::render_pass(Film& film, RenderStats& stats, const RenderControl& control, int s) const {
  const int width = film.width(), height = film.height();
  const EyeWalkOptions options{settings_.max_depth, EmissionAfterScatter::mis, 3, false, film.has_gbuffer()};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 8, 0, width, 8), [&](const tbb::blocked_range2d<int>& tile) {
    if (control.stop_requested()) return;
    PixelSampler sampler(scene_.sampler, settings_.seed, settings_.samples_per_pixel);
    std::uint64_t rays = 0;
    for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
      for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
        sampler.start(x, y, std::uint64_t(s));
        const CameraSample<W> camera = sample_camera<W>(scene_, x, y, sampler);
        EyeWalk<W> walk(scene_, camera, options);
        while (walk.next_vertex(sampler, rays)) {
          if (walk.depth() == settings_.max_depth) break;
          walk.radiance() += walk.direct_light(sampler, rays, true);
          if (!walk.scatter(sampler)) break;
        }
        film.add_sample(x, y, walk.radiance(), walk.wavelengths(), camera.filter_weight);
        film.add_gbuffer(x, y, walk.gbuffer(), camera.filter_weight);
      }
    stats.rays.fetch_add(rays, std::memory_order_relaxed);
    stats.camera_rays.fetch_add(std::uint64_t(tile.rows().size()) * std::uint64_t(tile.cols().size()), std::memory_order_relaxed);
  });
}

void PathIntegrator::render(Film& film, RenderStats& stats, const RenderControl& control) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  // Sample s depends on (seed, pixel, s) alone, so a run may start and end at any sample.
  const int end = control.last_pass(settings_.samples_per_pixel);
  for (int s = control.first_pass; s < end; ++s) {
    if (scene_.rgb()) render_pass<RgbChannels>(film, stats, control, s);
    else render_pass<CameraWavelengths>(film, stats, control, s);
    if (control.stop_requested()) {
      control.stop_within_pass(s, stats);
      break;
    }
    if (control.finish_pass(s + 1, end, elapsed(), stats)) break;
  }
}

std::string PathIntegrator::settings_json() const {
  return fmt::format("\"pixelsamples\": {}, \"maxdepth\": {}, \"seed\": {}", settings_.samples_per_pixel,
                     settings_.max_depth, settings_.seed);
}

std::unique_ptr<Integrator> create_path_integrator(const SceneDescription& d, const RenderScene& scene,
                                                   const IntegratorOverrides& overrides) {
  PathSettings s;
  s.samples_per_pixel = overrides.samples_per_pixel > 0 ? overrides.samples_per_pixel
                                                        : sampler_pixel_samples(d, s.samples_per_pixel);
  s.max_depth = d.integrator.params.get_int("maxdepth", s.max_depth);
  s.seed = overrides.seed;
  if (s.samples_per_pixel <= 0) throw InputError(d.sampler.where, "pixelsamples: expected a positive number");
  if (s.max_depth < 0) throw InputError(d.integrator.params.find("maxdepth")->where, "maxdepth: expected 0 or more");
  return std::make_unique<PathIntegrator>(scene, s);
}

}  // namespace prism
