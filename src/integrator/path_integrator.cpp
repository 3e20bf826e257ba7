#include "integrator/path_integrator.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <chrono>

#include "material/frame.h"
#include "spectrum/wavelength_sampling.h"
#include "util/random.h"

namespace prism {
namespace {

float power_heuristic(float a, float b) { return a * a / (a * a + b * b); }

}  // namespace

template <int N>
SampledSpectrum<N> path_radiance(const RenderScene& scene, Ray ray, SampledWavelengths<N>& wavelengths, int max_depth,
                                 Rng& rng, RenderStats& stats) {
  using Spec = SampledSpectrum<N>;
  Spec L, beta(1.0f);
  bool specular_bounce = true;
  float previous_pdf = 1.0f;
  Point3 previous_p;
  for (int depth = 0;; ++depth) {
    stats.rays.fetch_add(1, std::memory_order_relaxed);
    const std::optional<SurfaceHit> hit = scene.geometry.intersect(ray);
    if (!hit) {
      // Escaped: the uniform infinite light, MIS-weighted against NEE.
      if (scene.infinite_light >= 0) {
        const auto& infinite = std::get<UniformInfiniteLight>(scene.lights[std::size_t(scene.infinite_light)]);
        const Spec Le = infinite.radiance.sample_emission(wavelengths);
        const float light_pdf = scene.light_sampler->probability(std::size_t(scene.infinite_light)) * kUniformSpherePdf;
        L += beta * Le * (specular_bounce ? 1.0f : power_heuristic(previous_pdf, light_pdf));
      }
      break;
    }
    const Vector3 wo = -normalize(ray.direction);

    // Emission from an area light hit by the path, MIS-weighted against NEE.
    if (const int light_index = scene.area_light_of_geometry[hit->geometry]; light_index >= 0) {
      const auto& area = std::get<DiffuseAreaLight>(scene.lights[std::size_t(light_index)]);
      const Spec Le = emitted_radiance(area, hit->ng, wo, wavelengths);
      if (!Le.is_black()) {
        if (specular_bounce) {
          L += beta * Le;
        } else {
          const float light_pdf = scene.light_sampler->probability(std::size_t(light_index)) *
                                  area_light_pdf(area, previous_p, hit->p, hit->ng);
          L += beta * Le * power_heuristic(previous_pdf, light_pdf);
        }
      }
    }
    if (depth == max_depth) break;

    const Material& material = scene.materials[std::size_t(scene.material_of_geometry[hit->geometry])];
    const ShadingFrame frame = ShadingFrame::from_normal(hit->ns);
    const Vector3 wo_local = frame.to_local(wo);

    // Next-event estimation.
    if (!is_specular(material)) {
      const float u_light = rng.uniform();
      const std::array<float, 2> u_point{rng.uniform(), rng.uniform()};
      const float u_triangle = rng.uniform();
      if (const auto chosen = scene.light_sampler->sample(u_light)) {
        const auto& [index, probability] = *chosen;
        if (const auto ls = sample_li(scene.lights[index], hit->p, u_point, u_triangle, wavelengths)) {
          const Vector3 wi_local = frame.to_local(ls->wi);
          const Spec f = evaluate(material, wo_local, wi_local, wavelengths, TransportMode::radiance) *
                         std::abs(wi_local.z);
          if (!f.is_black()) {
            float t_max = 0.0f;
            const Ray shadow = spawn_ray_to(*hit, ls->p_light, &t_max);
            stats.rays.fetch_add(1, std::memory_order_relaxed);
            if (!scene.geometry.occluded(shadow, t_max)) {
              const float light_pdf = probability * ls->pdf;
              const float weight =
                  ls->delta ? 1.0f : power_heuristic(light_pdf, pdf(material, wo_local, wi_local, wavelengths));
              L += beta * f * ls->L * (weight / light_pdf);
            }
          }
        }
      }
    }

    // Continue the path by sampling the BSDF.
    const float u_lobe = rng.uniform();
    const std::array<float, 2> u_dir{rng.uniform(), rng.uniform()};
    const auto bs = sample(material, wo_local, u_lobe, u_dir, wavelengths, TransportMode::radiance);
    if (!bs || !(bs->pdf > 0.0f)) break;
    beta *= bs->f * (std::abs(bs->wi.z) / bs->pdf);
    if (beta.is_black()) break;
    specular_bounce = bs->specular;
    previous_pdf = bs->pdf;
    previous_p = hit->p;
    ray = spawn_ray(*hit, frame.from_local(bs->wi));

    // Russian roulette (unbiased: survivors are divided by the survival probability).
    if (depth >= 3) {
      const float survive = std::min(0.95f, beta.max_value());
      if (rng.uniform() >= survive) break;
      beta /= survive;
    }
  }
  return L;
}

template SampledSpectrum<kPathWavelengths> path_radiance<kPathWavelengths>(const RenderScene&, Ray,
                                                                            SampledWavelengths<kPathWavelengths>&,
                                                                            int, Rng&, RenderStats&);
template SampledSpectrum<3> path_radiance<3>(const RenderScene&, Ray, SampledWavelengths<3>&, int, Rng&, RenderStats&);

void render_path(const RenderScene& scene, const PathRenderOptions& options, Film& film, RenderStats& stats,
                 const RenderControl& control) {
  const PerspectiveCamera& camera = *scene.camera;
  const bool rgb_mode = scene.integrator.mode == "rgb";
  const RgbColorSpace& srgb = RgbColorSpace::srgb();
  const int width = film.width(), height = film.height();
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  for (int s = 0; s < options.samples_per_pixel; ++s) {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 8, 0, width, 8), [&](const tbb::blocked_range2d<int>& tile) {
      for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
        for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
          Rng rng(hash_indices(options.seed, std::uint64_t(y) * std::uint64_t(width) + std::uint64_t(x), std::uint64_t(s)));
          const float u_lambda = rng.uniform();
          const float px = float(x) + rng.uniform(), py = float(y) + rng.uniform();
          const Ray ray = camera.generate_ray(px, py, {rng.uniform(), rng.uniform()});
          stats.camera_rays.fetch_add(1, std::memory_order_relaxed);
          if (rgb_mode) {
            SampledWavelengths<3> channels{{0.0f, 1.0f, 2.0f}, {1.0f, 1.0f, 1.0f}};
            const SampledSpectrum<3> L = path_radiance(scene, ray, channels, options.max_depth, rng, stats);
            film.add_rgb_sample(x, y, {L[0], L[1], L[2]}, srgb);
          } else {
            auto wavelengths = scene.camera_wavelengths.sample_stratified<kPathWavelengths>(u_lambda);
            const auto L = path_radiance(scene, ray, wavelengths, options.max_depth, rng, stats);
            film.add_sample(x, y, L, wavelengths);
          }
        }
    });
    if (control.finish_pass(s + 1, options.samples_per_pixel, elapsed(), stats)) break;
  }
}

}  // namespace prism
