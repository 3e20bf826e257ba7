#pragma once
// From what the scene file says (SceneDescription) to what is rendered (RenderScene): one
// explicit factory per kind — shapes, materials, lights, camera, film, integrator — each of which
// reads the parameters it supports, fails with the file location on what it cannot do, and
// reports the parameters it did not read as warnings.
#include <functional>
#include <string>

#include "scene/render_scene.h"
#include "scene/scene_description.h"

namespace prism {

// What the command line may override in a scene (empty or zero: the scene's own value).
struct SceneOverrides {
  std::string mode;        // "spectral" or "rgb": replaces the Integrator's "string mode"
  int width = 0, height = 0;  // the Film's resolution
};

// warn receives "file:line: message" lines (the description's own warnings first).
std::unique_ptr<RenderScene> build_render_scene(const SceneDescription& description,
                                                const std::function<void(const std::string&)>& warn,
                                                const SceneOverrides& overrides);
inline std::unique_ptr<RenderScene> build_render_scene(const SceneDescription& description,
                                                       const std::function<void(const std::string&)>& warn,
                                                       const std::string& mode_override = "") {
  return build_render_scene(description, warn, SceneOverrides{mode_override, 0, 0});
}

}  // namespace prism
