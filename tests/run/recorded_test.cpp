#include "evogait/run/recorded.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "evogait/run/recording.hpp"

namespace evogait {
namespace {

namespace fs = std::filesystem;

std::string FreshPath(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/recorded_test_" + name + ".db";
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix);
  return path;
}

// Learns `config` into a fresh store; returns the run's id.
int64_t Recorded(RunStore& store, const LearnConfig& config) {
  Recording rec;
  rec.store = &store;
  rec.name = "tiny";
  LearnRecorded(Resolve(config), rec);
  return rec.run_id;
}

TEST(RecordedTest, EveryIndividualScoresAgainAsRecorded) {
  RunStore store(FreshPath("replay"));
  LearnConfig c;
  c.budget = 20;
  c.workers = 2;
  c.seed = 3;
  c.Set("episode.duration=0.6");
  c.Set("episode.settle=0.2");
  const int64_t id = Recorded(store, c);
  const RecordedRun run = LoadRecordedRun(store, id);
  const std::vector<IndividualRecord> all = store.Individuals(id);
  ASSERT_GE(all.size(), 20u);
  for (const IndividualRecord& ind : all) {
    EXPECT_EQ(Reevaluate(run.resolved, store, ind).fitness, ind.fitness)
        << "generation " << ind.generation << " index " << ind.index;
  }
}

// A live trial began where the trials before it left the robot: it scores again only from that
// session state, which the checkpoint of the generation before holds.
TEST(RecordedTest, ALiveRunsTrialsScoreAgainFromWhereTheyBegan) {
  RunStore store(FreshPath("live"));
  LearnConfig c;
  c.robot = "brat";
  c.optimizer = "ga";
  c.optimizer_settings = {{"population", 3}};
  c.budget = 7;
  c.seed = 4;
  c.live.enabled = true;
  c.live.trial_distance = 0;
  c.live.trial_time = 1.0;
  c.live.transition = 0.5;
  c.live.hold = 0.2;
  const int64_t id = Recorded(store, c);
  ASSERT_GE(store.Load(id).generations, 3);
  const RecordedRun run = LoadRecordedRun(store, id);
  for (const IndividualRecord& ind : store.Individuals(id)) {
    EXPECT_EQ(Reevaluate(run.resolved, store, ind).fitness, ind.fitness)
        << "generation " << ind.generation << " index " << ind.index;
  }
}

TEST(RecordedTest, ARunOfTheStoreIsLabelledAndCarriesItsRankedIndividual) {
  RunStore store(FreshPath("load"));
  LearnConfig c;
  c.budget = 12;
  c.workers = 1;
  c.Set("episode.duration=0.4");
  c.Set("episode.settle=0.2");
  const int64_t id = Recorded(store, c);
  const RecordedRun best = LoadRecordedRun(store, id);
  EXPECT_EQ(best.label, "tiny #1");
  EXPECT_EQ(best.record.best->fitness, store.IndividualByRank(id, 1).fitness);
  EXPECT_EQ(best.record.summary["run_id"], id);
  EXPECT_EQ(best.record.log.size(), static_cast<size_t>(store.Load(id).generations));
  const RecordedRun second = LoadRecordedRun(store, id, 2);
  EXPECT_EQ(second.label, "tiny #1 rank 2");
  EXPECT_EQ(second.record.best->id, store.IndividualByRank(id, 2).id);
  EXPECT_EQ(second.record.summary["rank"], 2);
  // Resolved from the record alone: the robot it recorded, the episode it was learned with.
  EXPECT_EQ(best.resolved.robot().model_text(), store.Load(id).model_text);
  EXPECT_EQ(best.resolved.setup.task.episode.duration, 0.4);
}

}  // namespace
}  // namespace evogait
