#include "jobs/shard.h"

#include <gtest/gtest.h>

#include <map>

#include "core/error.h"

namespace skinbake {
namespace {

EnvironmentLookup environment(std::map<std::string, std::string> values) {
  return [values](const std::string& name) -> std::optional<std::string> {
    auto it = values.find(name);
    if (it == values.end()) return std::nullopt;
    return it->second;
  };
}

TEST(Shard, ChunksAreContiguousCoverEverythingOnceAndDifferByAtMostOne) {
  for (int total = 1; total <= 40; ++total)
    for (int count = 1; count <= total; ++count) {
      int next = 0, shortest = total, longest = 0;
      for (int index = 0; index < count; ++index) {
        const Chunk chunk = shard_chunk(total, Shard{index, count});
        EXPECT_EQ(chunk.first, next) << total << " " << count << " " << index;
        next += chunk.count;
        shortest = std::min(shortest, chunk.count);
        longest = std::max(longest, chunk.count);
      }
      EXPECT_EQ(next, total);
      EXPECT_LE(longest - shortest, 1);
      EXPECT_GE(shortest, 1);
    }
  // 10 frames in 4: 3, 3, 2, 2.
  EXPECT_EQ(shard_chunk(10, Shard{1, 4}).first, 3);
  EXPECT_EQ(shard_chunk(10, Shard{3, 4}).first, 8);
  EXPECT_EQ(shard_chunk(10, Shard{3, 4}).count, 2);
  EXPECT_EQ(shard_chunk(3, Shard{3, 4}).count, 0);  // more shards than frames: an empty one
}

TEST(Shard, ExplicitSpecsParseAndBadOnesAreRefused) {
  const EnvironmentLookup none = environment({});
  EXPECT_FALSE(resolve_shard("", 0, none).sharded());
  const Shard s = resolve_shard("2/5", 0, none);
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/4", "1/0", "1", "a/b", "1/4x", " 1/4", "1/", "/4", "auto2"})
    EXPECT_THROW(resolve_shard(bad, 0, none), InputError) << bad;
  EXPECT_THROW(resolve_shard("1/4", 4, none), InputError);  // --shard-count is for auto
  EXPECT_THROW(resolve_shard("", 4, none), InputError);
}

TEST(Shard, AutoReadsASlurmArrayRelativeToItsMinimumAndStep) {
  // sbatch --array=10-13: task 12 is shard 2 of 4.
  Shard s = resolve_shard("auto", 0,
                          environment({{"SLURM_ARRAY_TASK_ID", "12"},
                                       {"SLURM_ARRAY_TASK_MIN", "10"},
                                       {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  // --array=0-6:2 is 0, 2, 4, 6: task 4 is shard 2 of 4.
  s = resolve_shard("auto", 0,
                    environment({{"SLURM_ARRAY_TASK_ID", "4"},
                                 {"SLURM_ARRAY_TASK_MIN", "0"},
                                 {"SLURM_ARRAY_TASK_STEP", "2"},
                                 {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  EXPECT_EQ(s.index, 2);
  // Missing pieces, an id off the array, or a count that disagrees: exit 2, not a guess.
  EXPECT_THROW(resolve_shard("auto", 0, environment({{"SLURM_ARRAY_TASK_ID", "3"}})), InputError);
  EXPECT_THROW(resolve_shard("auto", 0,
                             environment({{"SLURM_ARRAY_TASK_ID", "9"},
                                          {"SLURM_ARRAY_TASK_MIN", "0"},
                                          {"SLURM_ARRAY_TASK_COUNT", "4"}})),
               InputError);
  EXPECT_THROW(resolve_shard("auto", 3,
                             environment({{"SLURM_ARRAY_TASK_ID", "1"},
                                          {"SLURM_ARRAY_TASK_MIN", "0"},
                                          {"SLURM_ARRAY_TASK_COUNT", "4"}})),
               InputError);
}

TEST(Shard, AutoReadsKubernetesAwsBatchAndGnuParallelWithACountGivenBeside) {
  Shard s = resolve_shard("auto", 8, environment({{"JOB_COMPLETION_INDEX", "7"}}));
  EXPECT_EQ(s.index, 7);
  EXPECT_EQ(s.count, 8);
  s = resolve_shard(
      "auto", 0, environment({{"AWS_BATCH_JOB_ARRAY_INDEX", "0"}, {"SKINBAKE_SHARD_COUNT", "3"}}));
  EXPECT_EQ(s.index, 0);
  EXPECT_EQ(s.count, 3);
  s = resolve_shard("auto", 4, environment({{"PARALLEL_SEQ", "1"}}));  // 1-based
  EXPECT_EQ(s.index, 0);
  EXPECT_THROW(resolve_shard("auto", 0, environment({{"JOB_COMPLETION_INDEX", "1"}})),
               InputError);  // no count
  EXPECT_THROW(resolve_shard("auto", 4, environment({{"JOB_COMPLETION_INDEX", "4"}})),
               InputError);  // out of range
  EXPECT_THROW(resolve_shard("auto", 4, environment({{"PARALLEL_SEQ", "0"}})), InputError);
  EXPECT_THROW(resolve_shard("auto", 4, environment({{"JOB_COMPLETION_INDEX", "x"}})), InputError);
  EXPECT_THROW(resolve_shard("auto", 4, environment({})), InputError);
}

TEST(Shard, TagsNameFilesAndParseBack) {
  EXPECT_EQ(shard_path("out/a.pc2", Shard{1, 4}), std::filesystem::path("out/a.shard-1-of-4.pc2"));
  EXPECT_EQ(shard_tag(Shard{0, 12}), "shard-0-of-12");
  const std::optional<Shard> s = parse_shard_tag("manifest.shard-3-of-4");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 3);
  EXPECT_EQ(s->count, 4);
  EXPECT_FALSE(parse_shard_tag("manifest.shard-4-of-4"));
  EXPECT_FALSE(parse_shard_tag("manifest"));
}

}  // namespace
}  // namespace skinbake
