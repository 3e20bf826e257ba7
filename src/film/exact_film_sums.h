#pragma once
// A film's sums in 128-bit fixed point (docs/distributed.md): the distributed render of
// independent passes adds each pass's film here, rounded to multiples of 2⁻⁶⁴, so that the sum
// is exact and does not depend on how passes were grouped — which rank rendered which pass, or
// in which order the ranks' sums were added. The image is then the same bits for any number of
// ranks and any schedule, and differs from a single process's double-precision sums by their
// rounding (relative 1e-15, and 1e-7 for spectral buckets, which one process sums as floats;
// the fixed point's resolution of 2⁻⁶⁴ is absolute).
#include <vector>

#include "distributed/cluster.h"
#include "film/film.h"
#include "util/render_state.h"

namespace prism {

class ExactFilmSums {
 public:
  // Sums for films configured like `film` (its size and spectral buckets), all zero. A film
  // with a gbuffer is refused (its variances are not sums): InputError.
  explicit ExactFilmSums(const Film& film);
  // Adds the film's sums and counters (in parallel). A value the fixed point cannot hold (2⁶²
  // or more in one pass: no radiance a scene makes) counts as non-finite, as the film counts a
  // NaN or an infinity, and adds nothing.
  void add(const Film& film);
  // The same, then clears the film (one sweep over its memory).
  void add_and_clear(Film& film);
  // Sets the film's sums and counters to these (rounded to the film's precision).
  void write_to(Film& film) const;
  // All values, for a reduction over ranks.
  std::vector<Int128>& values() { return values_; }
  // Checkpoints: the section "film.exact_sums".
  void save_state(RenderState& state) const;
  void restore_state(const RenderState& state);

 private:
  template <bool clear, typename F>
  void sweep(F& film);
  std::size_t pixels_, buckets_;
  std::vector<Int128> values_;  // per pixel x, y, z, weight; then the buckets; then two counters
};

}  // namespace prism
