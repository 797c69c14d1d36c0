// A parallel loop over independent jobs: the multistart of `sting optimize`,
// the starts and the uncertainty of `sting identify`.
#pragma once

#include <cstddef>
#include <functional>

namespace sting {

// The CPUs this process may run on: its affinity mask (taskset, a Slurm
// allocation, a container's cpuset), at least 1; the hardware's count where
// the mask cannot be read.
int AvailableCpus();

// The workers a --jobs N gives: N, or AvailableCpus() for 0.
int WorkerCount(int jobs);

// Runs job(0) .. job(count - 1) on `threads` threads (0: AvailableCpus()). An
// InterruptedError ends a job quietly; any other exception is rethrown
// after all threads have joined.
void RunParallel(std::size_t count, int threads, const std::function<void(std::size_t)>& job);

}  // namespace sting
