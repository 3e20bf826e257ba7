// `prism compare IMAGE.exr REFERENCE.exr`: error metrics of an image against a reference, as one
// JSON object: the paper's RMS of 8-bit sRGB values (0–255) over all pixels and channels, the
// relative MSE of the linear values, mean((a − b)² / (b² + 0.01)), and the relative difference
// of the means. With --block N, also the block error of the equal-error benchmarks
// (docs/performance.md): the image and the reference averaged over N×N blocks, the RMS over
// blocks and channels of (a − b)/b; pixels whose reference exceeds --mask-above in any channel
// (those that see an emitter) are left out of their block, and blocks without pixels are skipped.
#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

#include "cli/commands.h"
#include "film/image_io.h"
#include "util/error.h"

namespace prism::cli {
namespace {

struct BlockError {
  double relative_rms = 0.0;
  std::size_t blocks = 0;
};

BlockError block_error(const Image& a, const Image& b, int block, float mask_above) {
  double sum_sq = 0.0;
  std::size_t terms = 0, blocks = 0;
  for (int y0 = 0; y0 < b.height(); y0 += block)
    for (int x0 = 0; x0 < b.width(); x0 += block) {
      double sa[3] = {}, sb[3] = {};
      int n = 0;
      for (int y = y0; y < std::min(y0 + block, b.height()); ++y)
        for (int x = x0; x < std::min(x0 + block, b.width()); ++x) {
          const Rgb p = a.pixel(x, y), q = b.pixel(x, y);
          if (std::max({q.r, q.g, q.b}) > mask_above) continue;
          sa[0] += p.r, sa[1] += p.g, sa[2] += p.b;
          sb[0] += q.r, sb[1] += q.g, sb[2] += q.b;
          ++n;
        }
      if (n == 0) continue;
      ++blocks;
      for (int c = 0; c < 3; ++c) {
        if (!(sb[c] > 0.0)) continue;
        const double e = (sa[c] - sb[c]) / sb[c];
        sum_sq += e * e;
        ++terms;
      }
    }
  return {terms > 0 ? std::sqrt(sum_sq / double(terms)) : 0.0, blocks};
}

}  // namespace

Command add_compare_command(CLI::App& app) {
  struct Options {
    std::string image, reference;
    int block = 0;
    float mask_above = std::numeric_limits<float>::infinity();
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compare", "Error of an image against a reference (JSON): rms8, relmse, mean");
  cmd->add_option("IMAGE", o->image, "Image (.exr)")->required();
  cmd->add_option("REFERENCE", o->reference, "Reference (.exr)")->required();
  cmd->add_option("--block", o->block, "Also the relative RMS error of N×N block means (block_error)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mask-above", o->mask_above, "Leave out of the blocks pixels whose reference exceeds this");
  return {cmd, [o] {
            const Image a = read_exr(o->image), b = read_exr(o->reference);
            if (a.width() != b.width() || a.height() != b.height())
              throw InputError(fmt::format("{}: {}×{}, but the reference {} is {}×{}", o->image, a.width(), a.height(),
                                           o->reference, b.width(), b.height()));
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
            std::string block;
            if (o->block > 0) {
              const BlockError e = block_error(a, b, o->block, o->mask_above);
              block = fmt::format(", \"block_error\": {:.6f}, \"blocks\": {}", e.relative_rms, e.blocks);
            }
            fmt::print("{{\"rms8\": {:.6f}, \"relmse\": {:.8f}, \"mean\": {:.6f}{}}}\n", std::sqrt(sq8 / n), rel / n,
                       sum_b != 0.0 ? sum_a / sum_b - 1.0 : 0.0, block);
          }};
}

}  // namespace prism::cli
