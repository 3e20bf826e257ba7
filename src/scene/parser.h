#pragma once
// The pbrt-v4 scene-file parser: text in, SceneDescription out (no geometry is built here).
// docs/scene-format.md lists what is supported, what is accepted with a warning and what is
// refused. Errors are InputError with "file:line:column: message"; warnings for legal but
// unsupported input go to SceneDescription::warnings as "file:line: message".
#include <filesystem>
#include <string_view>

#include "scene/scene_description.h"

namespace prism {

// Parses the file and everything it Includes or Imports (paths relative to the including file).
SceneDescription parse_scene_file(const std::filesystem::path& path);

// Parses `text` as though it were the file `pretend_file` (used in locations, and its folder
// resolves Include, Import and spectrum file names).
SceneDescription parse_scene_string(std::string_view text, const std::filesystem::path& pretend_file);

}  // namespace prism
