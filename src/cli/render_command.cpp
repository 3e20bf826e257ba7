// `prism render SCENE.pbrt`: parse, build, render with the scene's integrator, write the image.
#include <tbb/global_control.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <memory>

#include "cli/commands.h"
#include "film/image_io.h"
#include "integrator/path_integrator.h"
#include "scene/parser.h"
#include "scene/scene_builder.h"

namespace prism::cli {

Command add_render_command(CLI::App& app) {
  struct Options {
    std::string scene, output, stats;
    int threads = 0, spp = 0;
    std::uint64_t seed = 0;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("render", "Render a pbrt-v4 scene file");
  cmd->add_option("SCENE", o->scene, "Scene file (pbrt-v4 format)")->required();
  cmd->add_option("-o,--output", o->output, "Output image (.exr or .png); default: the Film's filename");
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)");
  cmd->add_option("--seed", o->seed, "Random seed");
  cmd->add_option("--spp", o->spp, "Samples per pixel (overrides the Sampler's pixelsamples)");
  cmd->add_option("--stats", o->stats, "Write statistics as JSON to this file");
  cmd->add_flag("--quiet", o->quiet, "Print no warnings or progress");
  return {cmd, [o] {
            const auto start = std::chrono::steady_clock::now();
            std::unique_ptr<tbb::global_control> threads;
            if (o->threads > 0)
              threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(o->threads));
            const SceneDescription description = parse_scene_file(o->scene);
            const auto warn = [&](const std::string& w) {
              if (!o->quiet) fmt::print(stderr, "prism: warning: {}\n", w);
            };
            const std::unique_ptr<RenderScene> scene = build_render_scene(description, warn);
            PathRenderOptions options;
            options.samples_per_pixel = o->spp > 0 ? o->spp : scene->integrator.samples_per_pixel;
            options.max_depth = scene->integrator.max_depth;
            options.seed = o->seed;
            Film film(scene->film.width, scene->film.height);
            RenderStats stats;
            render_path(*scene, options, film, stats);
            std::filesystem::path output = o->output;
            if (output.empty()) {
              output = scene->film.filename;
              if (output.is_relative()) output = description.base_folder / output;
            }
            write_image(output, film.to_image(RgbColorSpace::srgb(), scene->film.imaging_ratio()));
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (!o->quiet) fmt::print(stderr, "prism: wrote {} ({:.2f} s)\n", output.string(), seconds);
            if (!o->stats.empty()) {
              rusage usage{};
              getrusage(RUSAGE_SELF, &usage);
              const std::string json = fmt::format(
                  "{{\"integrator\": \"{}\", \"mode\": \"{}\", \"resolution\": [{}, {}], \"samples_per_pixel\": {}, "
                  "\"seed\": {}, \"camera_rays\": {}, \"rays\": {}, \"wall_seconds\": {:.6f}, \"peak_memory_bytes\": {}}}\n",
                  scene->integrator.type, scene->integrator.mode, film.width(), film.height(), options.samples_per_pixel,
                  options.seed, stats.camera_rays.load(), stats.rays.load(), seconds, std::int64_t(usage.ru_maxrss) * 1024);
              std::ofstream(o->stats) << json;
            }
          }};
}

}  // namespace prism::cli
