// Every scene shipped in scenes/ parses and builds without a warning.
#include <gtest/gtest.h>

#include <filesystem>

#include "scene/parser.h"
#include "scene/scene_builder.h"

namespace prism {
namespace {

TEST(ExampleScenes, ParseAndBuildWithoutWarnings) {
  int count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(PRISM_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".pbrt") continue;
    ++count;
    std::vector<std::string> warnings;
    EXPECT_NO_THROW(build_render_scene(parse_scene_file(entry.path()), [&](const std::string& w) { warnings.push_back(w); }))
        << entry.path();
    EXPECT_TRUE(warnings.empty()) << entry.path() << ": " << (warnings.empty() ? "" : warnings.front());
  }
  EXPECT_GE(count, 9);  // the Cornell box and the paper scenes
}

}  // namespace
}  // namespace prism
