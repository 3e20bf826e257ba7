#pragma once
// The prism command line: each subcommand registers its options and returns its action, which
// main() runs after the whole command line is parsed and the global options applied.
#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace prism::cli {

using Command = std::pair<CLI::App*, std::function<void()>>;

Command add_color_command(CLI::App& app);
Command add_demo_command(CLI::App& app);
Command add_render_command(CLI::App& app);
Command add_compare_command(CLI::App& app);
Command add_merge_command(CLI::App& app);

}  // namespace prism::cli
