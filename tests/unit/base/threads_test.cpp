// base/threads.h: the thread count comes from the CPUs the process may use, and --threads overrides it.
#include "renderer/base/threads.h"

#include <gtest/gtest.h>
#include <sched.h>

namespace glint {
namespace {

TEST(CgroupQuota, CpuMaxRoundsTheQuotaUp) {
  EXPECT_EQ(cpus_from_cpu_max("200000 100000"), 2u);
  EXPECT_EQ(cpus_from_cpu_max("150000 100000\n"), 2u);  // 1.5 CPUs: two threads, one of them half idle
  EXPECT_EQ(cpus_from_cpu_max("50000 100000"), 1u);
}

TEST(CgroupQuota, NoLimitOrUnreadableTextIsNoQuota) {
  EXPECT_EQ(cpus_from_cpu_max("max 100000"), std::nullopt);
  EXPECT_EQ(cpus_from_cpu_max(""), std::nullopt);
  EXPECT_EQ(cpus_from_cpu_max("lots 100000"), std::nullopt);
  EXPECT_EQ(cpus_from_cfs_quota(-1, 100000), std::nullopt);  // cgroup v1's "no limit"
  EXPECT_EQ(cpus_from_cfs_quota(300000, 100000), 3u);
}

TEST(WorkerThreads, DefaultIsTheAffinityMaskAtMost) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof(set), &set), 0);
  const unsigned cpus = available_cpus();
  EXPECT_GE(cpus, 1u);
  EXPECT_LE(cpus, static_cast<unsigned>(CPU_COUNT(&set)));
  EXPECT_EQ(affinity_cpus(), static_cast<unsigned>(CPU_COUNT(&set)));
  EXPECT_EQ(worker_threads(std::nullopt), cpus);
}

TEST(WorkerThreads, ARequestedCountWins) {
  EXPECT_EQ(worker_threads(3), 3u);
  EXPECT_EQ(worker_threads(1), 1u);
}

}  // namespace
}  // namespace glint
