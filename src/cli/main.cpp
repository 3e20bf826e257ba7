// prism: a physically based spectral renderer. Entry point and error policy: bad input prints
// one line on stderr and exits with status 2; nothing else is written.
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <vector>

#include "cli/commands.h"
#include "spectrum/wavelength_range.h"
#include "util/error.h"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) makes a write fail with EFBIG, reported as an error, instead of
  // killing the process halfway through a file.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"prism: a physically based spectral renderer built around photon mapping"};
  app.require_subcommand(1);
  std::vector<float> range;
  app.add_option("--wavelength-range", range, "Wavelength band in nm, MIN MAX (default 360 830)")
      ->expected(2)
      ->type_name("MIN MAX");
  const prism::cli::Command commands[] = {prism::cli::add_color_command(app), prism::cli::add_demo_command(app),
                                             prism::cli::add_render_command(app), prism::cli::add_compare_command(app),
                                             prism::cli::add_merge_command(app)};
  try {
    app.parse(argc, argv);
    if (!range.empty()) prism::set_wavelength_range({range[0], range[1]});
    for (const auto& [subcommand, action] : commands)
      if (subcommand->parsed()) action();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::Error& e) {
    app.exit(e);
    return 2;
  } catch (const prism::InterruptedError& e) {
    fmt::print(stderr, "prism: interrupted: {}\n", e.what());
    return 130;
  } catch (const prism::InputError& e) {
    fmt::print(stderr, "prism: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "prism: internal error: {}\n", e.what());
    return 1;
  }
  return 0;
}
