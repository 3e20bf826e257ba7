#pragma once
// What every integrator's render loop obeys: it renders in passes (one sample per pixel each),
// and between passes it reports progress and stops early at a wall-clock budget. When
// interrupted (a signal) it also stops within a pass, at its next unit of work (a tile of pixels,
// a chunk of photons), leaving the film a valid estimate of what was done: per-pixel averages
// of the samples taken, or a photon pass estimated from the photons traced.
#include <atomic>
#include <cstdint>
#include <functional>

namespace prism {

struct RenderStats {
  std::atomic<std::uint64_t> camera_rays{0}, rays{0};
  // Photon contributions (and other values that bypass the film) that were NaN or infinite and
  // were dropped; the film counts its own (Film::nonfinite_samples).
  std::atomic<std::uint64_t> nonfinite{0};
  int passes = 0;           // samples per pixel actually rendered
  bool stopped_early = false;
};

struct RenderControl {
  double time_budget_seconds = 0.0;                // 0: no budget
  const std::atomic<bool>* interrupted = nullptr;  // set asynchronously (SIGINT)
  // Called after each pass with (passes done, passes planned, seconds elapsed).
  std::function<void(int, int, double)> progress;

  bool stop_requested() const { return interrupted && interrupted->load(std::memory_order_relaxed); }
  // After a pass that stop_requested() cut short: records the passes complete before it.
  void stop_within_pass(int complete, RenderStats& stats) const {
    stats.passes = complete;
    stats.stopped_early = true;
  }

  // The end of a pass, for every integrator's loop: records it, reports progress, and says
  // whether to stop before the next one — when interrupted, or when the next pass, at the mean
  // pass time so far, would overrun the budget.
  bool finish_pass(int done, int planned, double seconds, RenderStats& stats) const {
    stats.passes = done;
    if (progress) progress(done, planned, seconds);
    if (done >= planned) return false;
    const bool stop = (interrupted && interrupted->load()) ||
                      (time_budget_seconds > 0.0 && seconds * (done + 1) / done > time_budget_seconds);
    stats.stopped_early = stop;
    return stop;
  }
};

}  // namespace prism
