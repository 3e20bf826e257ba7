#include "scene/render_scene.h"

#include <algorithm>

#include "spectrum/cie.h"

namespace prism {

void RenderScene::finalize() {
  geometry.commit();
  const Bounds3 b = geometry.bounds();
  const float radius = b.empty() ? 1.0f : std::max(1e-3f, 0.5f * length(b.diagonal()));
  const Point3 centre = b.empty() ? Point3(0, 0, 0) : b.min + 0.5f * b.diagonal();
  infinite_lights.clear();
  for (Light& light : lights) {
    if (auto* d = std::get_if<DistantLight>(&light)) d->scene_radius = radius, d->scene_centre = centre;
    if (auto* i = std::get_if<UniformInfiniteLight>(&light)) {
      i->scene_radius = radius, i->scene_centre = centre;
      infinite_lights.push_back(int(&light - lights.data()));
    }
  }
  light_sampler = std::make_unique<LightSampler>(lights, rgb());

  // Camera wavelengths: lines get the share of the lights' emission (weighted by the CMFs' sum)
  // that lies in lines; each line in proportion to its own share.
  std::vector<CameraWavelengthSampler::WeightedLine> weighted;
  double line_share = 0.0, continuous_share = 0.0;
  if (!rgb()) {
    const auto cmf_sum = [](float l) { const Xyz c = cie_cmf(l); return c.x + c.y + c.z; };
    for (const Light& light : lights) {
      const Spectrum& s = light_spectrum(light);
      const float g = light_geometric_factor(light);
      for (const SpectralLine& line : s.lines()) {
        const float w = g * line.power * cmf_sum(line.lambda_nm);
        weighted.push_back({line.lambda_nm, w});
        line_share += w;
      }
      for (const IntegrationNode& n : cmf_integration_nodes()) continuous_share += g * n.weight * s(n.lambda_nm) * cmf_sum(n.lambda_nm);
    }
  }
  const double total = line_share + continuous_share;
  camera_wavelengths = CameraWavelengthSampler(std::move(weighted), total > 0.0 ? float(line_share / total) : 0.0f,
                                               wavelength_range());
}

}  // namespace prism
