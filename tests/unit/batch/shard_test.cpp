#include "renderer/batch/shard.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "renderer/base/errors.h"

namespace glint {
namespace {

Environment environment(const std::map<std::string, std::string>& variables) {
  return [variables](const char* name) -> std::optional<std::string> {
    const auto found = variables.find(name);
    if (found == variables.end()) return std::nullopt;
    return found->second;
  };
}

const Environment nothing = environment({});

std::string refusal(std::string_view spec, std::optional<int> count, const Environment& env) {
  try {
    parse_shard(spec, count, env);
  } catch (const UsageError& error) {
    return error.what();
  }
  ADD_FAILURE() << "accepted " << spec;
  return {};
}

TEST(Shard, ExplicitShardsTakeEveryJobOnce) {
  std::multiset<std::size_t> taken;
  for (int i = 0; i < 4; ++i) {
    const Shard shard = parse_shard(fmt::format("{}/4", i), std::nullopt, nothing);
    EXPECT_EQ(shard.index, i);
    EXPECT_EQ(shard.count, 4);
    for (std::size_t job = 0; job < 41; ++job) {
      if (shard.takes(job)) taken.insert(job);
    }
  }
  EXPECT_EQ(taken.size(), 41u);
  EXPECT_EQ(std::set<std::size_t>(taken.begin(), taken.end()).size(), 41u);
  EXPECT_TRUE(parse_shard("1/4", std::nullopt, nothing).takes(5));
  EXPECT_FALSE(parse_shard("1/4", std::nullopt, nothing).takes(6));
}

TEST(Shard, BadExplicitShardsAreUsageErrors) {
  for (const char* bad : {"4/4", "-1/4", "1/0", "1", "a/b", "1/4/2", " 1/4", ""}) {
    EXPECT_THROW(parse_shard(bad, std::nullopt, nothing), UsageError) << bad;
  }
  EXPECT_EQ(refusal("1/4", 4, nothing), "--shard-count goes with --shard auto only (--shard I/N names the count)");
}

TEST(Shard, SlurmArraysGiveTheirPlaceInTheRange) {
  const Shard zero_based =
      parse_shard("auto", std::nullopt, environment({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(zero_based.index, 2);
  EXPECT_EQ(zero_based.count, 4);
  // sbatch --array=1-4 sets MIN, MAX and COUNT.
  const Shard one_based = parse_shard("auto", std::nullopt,
                                      environment({{"SLURM_ARRAY_TASK_ID", "1"},
                                                   {"SLURM_ARRAY_TASK_MIN", "1"},
                                                   {"SLURM_ARRAY_TASK_MAX", "4"},
                                                   {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(one_based.index, 0);
  EXPECT_EQ(one_based.count, 4);
  // --array=10-16:3: tasks 10, 13, 16.
  const Shard stepped = parse_shard("auto", std::nullopt,
                                    environment({{"SLURM_ARRAY_TASK_ID", "16"},
                                                 {"SLURM_ARRAY_TASK_MIN", "10"},
                                                 {"SLURM_ARRAY_TASK_MAX", "16"},
                                                 {"SLURM_ARRAY_TASK_STEP", "3"}}));
  EXPECT_EQ(stepped.index, 2);
  EXPECT_EQ(stepped.count, 3);
}

TEST(Shard, AMissingVariableIsNeverShardZero) {
  EXPECT_EQ(refusal("auto", std::nullopt, nothing),
            "--shard auto: neither SLURM_ARRAY_TASK_ID (a Slurm array task) nor JOB_COMPLETION_INDEX (a Kubernetes "
            "Indexed Job) is set");
  EXPECT_EQ(refusal("auto", std::nullopt, environment({{"SLURM_ARRAY_TASK_ID", "0"}})),
            "--shard auto: SLURM_ARRAY_TASK_COUNT is not set (a Slurm array task sets it, or SLURM_ARRAY_TASK_MIN and "
            "SLURM_ARRAY_TASK_MAX)");
  EXPECT_EQ(refusal("auto", std::nullopt, environment({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})),
            "--shard auto: SLURM_ARRAY_TASK_ID is 'x', not a whole number");
  // --array=0,3,7: three tasks over a range of eight.
  EXPECT_NE(refusal("auto", std::nullopt,
                    environment({{"SLURM_ARRAY_TASK_ID", "3"},
                                 {"SLURM_ARRAY_TASK_MIN", "0"},
                                 {"SLURM_ARRAY_TASK_MAX", "7"},
                                 {"SLURM_ARRAY_TASK_COUNT", "3"}}))
                .find("not a range"),
            std::string::npos);
  EXPECT_EQ(refusal("auto", std::nullopt, environment({{"JOB_COMPLETION_INDEX", "1"}})),
            "--shard auto in a Kubernetes Indexed Job needs --shard-count N (the Job's completions)");
  EXPECT_EQ(refusal("auto", 4, environment({{"JOB_COMPLETION_INDEX", "4"}})),
            "--shard auto (Kubernetes Indexed Job): shard 4 is outside 0 to 3");
}

TEST(Shard, KubernetesIndexedJobsNameTheirCount) {
  const Shard shard = parse_shard("auto", 5, environment({{"JOB_COMPLETION_INDEX", "3"}}));
  EXPECT_EQ(shard.index, 3);
  EXPECT_EQ(shard.count, 5);
}

}  // namespace
}  // namespace glint
