#include "film/exact_film_sums.h"

#include <cmath>

#include "util/error.h"

namespace prism {
namespace {

constexpr double kScale = 0x1p64, kLimit = 0x1p62;

Int128 fixed(double v) {
  if (!(std::abs(v) < kLimit))
    throw InputError("a film sum beyond 2⁶² (or not finite) does not fit the distributed render's exact sums");
  return Int128(std::nearbyint(v * kScale));
}

double to_double(Int128 q) { return double(q) / kScale; }

}  // namespace

ExactFilmSums::ExactFilmSums(const Film& film)
    : pixels_(film.pixels_.size()), buckets_(film.buckets_.size()), values_(4 * pixels_ + buckets_ + 2, 0) {
  if (film.has_gbuffer())
    throw InputError("Film \"gbuffer\" keeps per-pixel variances, which ranks cannot sum: render it in one process");
}

void ExactFilmSums::add(const Film& film) {
  Int128* v = values_.data();
  for (const Film::Pixel& p : film.pixels_) {
    v[0] += fixed(p.x), v[1] += fixed(p.y), v[2] += fixed(p.z), v[3] += fixed(p.weight);
    v += 4;
  }
  for (const float b : film.buckets_) *v++ += fixed(b);
  v[0] += Int128(film.nonfinite_.load()), v[1] += Int128(film.clamped_.load());
}

void ExactFilmSums::write_to(Film& film) const {
  const Int128* v = values_.data();
  for (Film::Pixel& p : film.pixels_) {
    p = {to_double(v[0]), to_double(v[1]), to_double(v[2]), to_double(v[3])};
    v += 4;
  }
  for (float& b : film.buckets_) b = float(to_double(*v++));
  film.nonfinite_.n.store(std::uint64_t(v[0]));
  film.clamped_.n.store(std::uint64_t(v[1]));
}

void ExactFilmSums::save_state(RenderState& state) const { state.save("film.exact_sums", values_); }

void ExactFilmSums::restore_state(const RenderState& state) { state.restore("film.exact_sums", values_); }

}  // namespace prism
