#include "evogait/run/mpi_run.hpp"

#include <gtest/gtest.h>

#include <string>

#include "../sim/menagerie_quadruped.hpp"
#include "evogait/run/recording.hpp"
#include "evogait/store/records.hpp"

namespace evogait {
namespace {

LearnConfig Tiny() {
  LearnConfig c;
  c.robot = "quadruped";
  c.budget = 24;
  c.workers = 1;
  c.seed = 5;
  c.Set("episode.duration=1");
  return c;
}

// Another rank resolves the run from what rank 0 sends: the record's configuration and robot
// texts. That must give the same fingerprint as rank 0's own resolution.
TEST(MpiRunTest, ARunResolvedAgainFromItsRecordHasTheSameFingerprint) {
  const ResolvedRun run = Resolve(Tiny());
  const RunRecord record = NewRunRecord(run, "");
  EXPECT_EQ(RunFingerprint(ResolveRecord(record)), RunFingerprint(run));
}

TEST(MpiRunTest, TheFingerprintTellsModelsAndTasksApart) {
  const ResolvedRun run = Resolve(Tiny());
  LearnConfig other = Tiny();
  other.Set("episode.duration=2");
  const std::string a = RunFingerprint(run), b = RunFingerprint(Resolve(other));
  EXPECT_NE(a, b);
  EXPECT_EQ(a.substr(0, 22), b.substr(0, 22));  // "model HEX": the same robot
  // A model nobody here wrote, with the same task settings: another model digest.
  LearnConfig menagerie = Tiny();
  menagerie.robot.clear();
  const ResolvedRun m =
      Resolve(menagerie, Robot::FromModelString(test::MenagerieQuadruped(), "menagerie"));
  EXPECT_NE(RunFingerprint(m).substr(0, 22), a.substr(0, 22));
}

}  // namespace
}  // namespace evogait
