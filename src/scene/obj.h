#pragma once
// OBJ meshes (prism's "objmesh" shape) through Debian's tinyobjloader; faces are triangulated.
#include <filesystem>

#include "scene/ply.h"

namespace prism {

// Throws InputError naming the file and what tinyobjloader reported.
TriangleMeshData read_obj(const std::filesystem::path& path);

}  // namespace prism
