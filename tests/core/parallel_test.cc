// The worker count of --jobs 0 against the affinity mask the process may run
// on (taskset, a Slurm allocation, a container's cpuset): pinned to one CPU,
// the parallel loop runs its jobs on one thread.
#include <gtest/gtest.h>
#include <sched.h>

#include <mutex>
#include <set>
#include <thread>

#include "sting/core/parallel.h"

namespace sting {
namespace {

// Pins the calling thread to its first allowed CPU for its lifetime (the
// threads it starts inherit the mask).
class PinnedToOneCpu {
 public:
  PinnedToOneCpu() {
    CPU_ZERO(&saved_);
    EXPECT_EQ(::sched_getaffinity(0, sizeof saved_, &saved_), 0);
    int first = 0;
    while (!CPU_ISSET(first, &saved_)) ++first;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(first, &one);
    EXPECT_EQ(::sched_setaffinity(0, sizeof one, &one), 0);
  }
  ~PinnedToOneCpu() { ::sched_setaffinity(0, sizeof saved_, &saved_); }

 private:
  cpu_set_t saved_;
};

TEST(Parallel, JobsZeroIsTheAffinityMask) {
  cpu_set_t mask;
  CPU_ZERO(&mask);
  ASSERT_EQ(::sched_getaffinity(0, sizeof mask, &mask), 0);
  EXPECT_EQ(AvailableCpus(), CPU_COUNT(&mask));
  EXPECT_EQ(WorkerCount(3), 3);
  {
    const PinnedToOneCpu pinned;
    EXPECT_EQ(AvailableCpus(), 1);
    EXPECT_EQ(WorkerCount(0), 1);
    std::mutex m;
    std::set<std::thread::id> ids;
    RunParallel(8, 0, [&](std::size_t) {
      std::lock_guard<std::mutex> lock(m);
      ids.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(ids.size(), 1u);
  }
  EXPECT_EQ(AvailableCpus(), CPU_COUNT(&mask));
}

}  // namespace
}  // namespace sting
