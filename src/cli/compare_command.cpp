// `prism compare IMAGE.exr REFERENCE.exr`: error metrics of an image against a reference, as one
// JSON object: the paper's RMS of 8-bit sRGB values (0–255) over all pixels and channels, the
// relative MSE of the linear values, mean((a − b)² / (b² + 0.01)), and the relative difference
// of the means.
#include <cmath>
#include <fmt/format.h>

#include "cli/commands.h"
#include "film/image_io.h"
#include "util/error.h"

namespace prism::cli {

Command add_compare_command(CLI::App& app) {
  auto files = std::make_shared<std::array<std::string, 2>>();
  CLI::App* cmd = app.add_subcommand("compare", "Error of an image against a reference (JSON): rms8, relmse, mean");
  cmd->add_option("IMAGE", (*files)[0], "Image (.exr)")->required();
  cmd->add_option("REFERENCE", (*files)[1], "Reference (.exr)")->required();
  return {cmd, [files] {
            const Image a = read_exr((*files)[0]), b = read_exr((*files)[1]);
            if (a.width() != b.width() || a.height() != b.height())
              throw InputError(fmt::format("{}: {}×{}, but the reference {} is {}×{}", (*files)[0], a.width(), a.height(),
                                           (*files)[1], b.width(), b.height()));
            double sq8 = 0.0, rel = 0.0, sum_a = 0.0, sum_b = 0.0;
            for (std::size_t i = 0; i < a.pixels().size(); ++i) {
              const Rgb p = a.pixels()[i], q = b.pixels()[i];
              for (const auto& [x, y] : {std::pair{p.r, q.r}, std::pair{p.g, q.g}, std::pair{p.b, q.b}}) {
                const double d8 = double(srgb_to_8bit(x)) - double(srgb_to_8bit(y));
                sq8 += d8 * d8;
                rel += double(x - y) * double(x - y) / (double(y) * double(y) + 0.01);
                sum_a += x, sum_b += y;
              }
            }
            const double n = 3.0 * double(a.pixels().size());
            fmt::print("{{\"rms8\": {:.6f}, \"relmse\": {:.8f}, \"mean\": {:.6f}}}\n", std::sqrt(sq8 / n), rel / n,
                       sum_b != 0.0 ? sum_a / sum_b - 1.0 : 0.0);
          }};
}

}  // namespace prism::cli
