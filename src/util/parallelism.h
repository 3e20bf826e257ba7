#pragma once
// How many threads the caller's parallel loops run on: the task arena's concurrency, bounded by
// the process's tbb::global_control limit (prism render --threads sets one; the arena does not
// reflect it).
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>

namespace prism {

inline int worker_threads() {
  const std::size_t arena = std::size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  const std::size_t limit = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return int(std::min(arena, std::max<std::size_t>(1, limit)));
}

}  // namespace prism
