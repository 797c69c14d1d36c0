// A parallel loop over independent jobs: the multistart of `sting optimize`,
// the starts and the uncertainty of `sting identify`.
#pragma once

#include <cstddef>
#include <functional>

namespace sting {

// Runs job(0) .. job(count - 1) on `threads` threads (0: every core). An
// InterruptedError ends a job quietly; any other exception is rethrown
// after all threads have joined.
void RunParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job);

}  // namespace sting
