#pragma once
// The distributed render of independent passes (path; sppm with the global radius;
// docs/distributed.md): rank 0 hands out blocks of consecutive passes on request, every rank
// (rank 0 too) renders the blocks it is given, and each complete pass's film is added to the
// rank's exact sums (film/exact_film_sums.h). At each reduction the ranks' sums move to rank 0,
// which then holds the film of every pass complete: for a checkpoint, every `reduce_every`
// seconds, and at the end.
//
// Block sizes shrink as the passes run out (a share of what is left per rank, guided
// self-scheduling), so that a slower machine is given less work and the ranks finish together.
// A signal stops the handing out; every rank finishes its block (at most about 2 s of work, or
// one pass), so the passes done are always a prefix. The image does not depend on which rank
// rendered which pass.
#include <functional>
#include <string>

#include "distributed/cluster.h"
#include "film/exact_film_sums.h"
#include "integrator/integrator.h"

namespace prism {

struct PassSchedule {
  double reduce_every_seconds = -1.0;  // negative: reduce only at the end; 0: whenever passes were added
  // On rank 0 after each reduction, with `film` holding passes [control.first_pass, done) and
  // the integrator's state beyond the film in `state`.
  std::function<void(int done, bool last, const RenderState& state)> on_reduced;
};

// What one rank did, for the stats.
struct RankFigures {
  int passes = 0, blocks = 0;
  double render_seconds = 0.0, wait_seconds = 0.0;
  std::uint64_t bytes_sent = 0;
};

// Renders passes [control.first_pass, control.last_pass(planned)) over the cluster. `sums`
// holds, on rank 0, what the film held before (a resumed render); `control` gives the budget,
// the interruption flag, progress (rank 0) and the resumed integrator state. Returns this
// rank's figures; on rank 0, `film` holds the result and stats.passes the passes complete.
RankFigures render_independent_passes(const Cluster& cluster, Integrator& integrator, Film& film, ExactFilmSums& sums,
                                      RenderStats& stats, const RenderControl& control, const PassSchedule& schedule);

}  // namespace prism
