#pragma once
// What every integrator's render loop obeys: it renders in passes (one sample per pixel each),
// and between passes it reports progress and stops early at a wall-clock budget or when
// interrupted (Ctrl-C), leaving the film a valid average of the passes done.
#include <atomic>
#include <cstdint>
#include <functional>

namespace prism {

struct RenderControl {
  double time_budget_seconds = 0.0;                // 0: no budget
  const std::atomic<bool>* interrupted = nullptr;  // set asynchronously (SIGINT)
  // Called after each pass with (passes done, passes planned, seconds elapsed).
  std::function<void(int, int, double)> progress;
};

struct RenderStats {
  std::atomic<std::uint64_t> camera_rays{0}, rays{0};
  int passes = 0;           // samples per pixel actually rendered
  bool stopped_early = false;
};

}  // namespace prism
