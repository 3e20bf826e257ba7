#include "scene/render_scene.h"

namespace prism {

void RenderScene::finalize() {
  geometry.commit();
  light_sampler = std::make_unique<LightSampler>(lights);
}

}  // namespace prism
