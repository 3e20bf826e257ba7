// Photon mapping throughput on the demo Cornell box (glass and gold spheres): photon tracing per
// wavelength model, bare Embree rtcIntersect1 on the very rays those photons traced, and a whole
// sppm pass (tracing + gathering into visible points), on one and on all threads.
//
// Figures: photons_per_second, bounces_per_second; BM_BareEmbree's rays_per_second is the
// baseline for bounces_per_second (the ratio the issue asks for).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "integrator/photon_tracer.h"
#include "integrator/sppm_integrator.h"
#include "scene/parser.h"
#include "scene/scene_builder.h"

namespace prism {
namespace {

const RenderScene& cornell_box() {
  static const auto scene =
      build_render_scene(parse_scene_file(PRISM_SOURCE_DIR "/scenes/cornell-box.pbrt"), [](const std::string&) {});
  return *scene;
}

PhotonSettings settings_for(WavelengthModel model) {
  PhotonSettings s;
  s.model = model;
  s.roulette = model == WavelengthModel::multi ? Roulette::reflectance : Roulette::relative;
  s.max_depth = 8;
  return s;
}

constexpr int kPhotons = 20000;

void BM_PhotonTrace(benchmark::State& state) {
  const RenderScene& scene = cornell_box();
  const PhotonSettings settings = settings_for(WavelengthModel(state.range(0)));
  const PhotonWavelengths wavelengths(scene, settings);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  std::uint64_t pass = 0, bounces = 0;
  const std::function<void(const PhotonHit&)> no_deposit = [](const PhotonHit&) {};
  for (auto _ : state) {
    std::vector<PhotonTraceStats> stats(kPhotons / 1000);
    tbb::parallel_for(0, kPhotons / 1000, [&](int chunk) {
      for (int i = chunk * 1000; i < (chunk + 1) * 1000; ++i)
        trace_photon(scene, settings, wavelengths, 1, pass, std::uint64_t(i), no_deposit, stats[std::size_t(chunk)]);
    });
    for (const auto& s : stats) bounces += s.bounces;
    ++pass;
  }
  state.counters["photons_per_second"] = benchmark::Counter(double(kPhotons) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bounces_per_second"] = benchmark::Counter(double(bounces), benchmark::Counter::kIsRate);
}
// (model, threads): single, multi, hero, hybrid
BENCHMARK(BM_PhotonTrace)->ArgsProduct({{0, 1, 2, 3}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_BareEmbree(benchmark::State& state) {
  const RenderScene& scene = cornell_box();
  const PhotonSettings settings = settings_for(WavelengthModel::single);
  const PhotonWavelengths wavelengths(scene, settings);
  std::vector<Ray> rays;
  PhotonTraceStats record;
  record.recorded_rays = &rays;
  for (int i = 0; i < kPhotons; ++i)
    trace_photon(scene, settings, wavelengths, 1, 0, std::uint64_t(i), [](const PhotonHit&) {}, record);
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(0)));
  std::uint64_t hits = 0;
  for (auto _ : state) {
    std::atomic<std::uint64_t> h{0};
    tbb::parallel_for(std::size_t(0), rays.size(), std::size_t(1024), [&](std::size_t begin) {
      std::uint64_t local = 0;
      for (std::size_t i = begin; i < std::min(rays.size(), begin + 1024); ++i) local += scene.geometry.intersect_bare(rays[i]);
      h += local;
    });
    hits += h;
  }
  benchmark::DoNotOptimize(hits);
  state.counters["rays_per_second"] = benchmark::Counter(double(rays.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// A whole sppm pass at 128×128: eye pass, grid, photons with their deposits.
void BM_SppmPass(benchmark::State& state) {
  const RenderScene& scene = cornell_box();
  SppmSettings settings;
  settings.photons = settings_for(WavelengthModel(state.range(0)));
  settings.photons_per_iteration = kPhotons;
  settings.iterations = 1;
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
  std::uint64_t bounces = 0;
  for (auto _ : state) {
    Film film(scene.film.width, scene.film.height);
    RenderStats stats;
    SppmStats sppm;
    render_sppm(scene, settings, film, stats, sppm);
    bounces += sppm.photon_bounces;
  }
  state.counters["photons_per_second"] = benchmark::Counter(double(kPhotons) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["bounces_per_second"] = benchmark::Counter(double(bounces), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SppmPass)->ArgsProduct({{0, 1, 2, 3}, {1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace prism
