#include "robustness_bench.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

#include "../test_util.hpp"
#include "evogait/run/recorded.hpp"
#include "evogait/store/store.hpp"

namespace evogait::bench {
namespace {

RobustnessBenchOptions Tiny() {
  RobustnessBenchOptions o;
  o.budget = 12;
  o.workers = 2;
  o.sets = {"episode.duration=0.5", "episode.settle=0.2"};
  return o;
}

// Both gaits meet the same worlds: two recorded gaits that are one and the same score the same;
// the figures are what the table reads (retention = worst / nominal).
TEST(RobustnessBenchTest, TheSameGaitScoresTheSameInTheSameWorlds) {
  LearnConfig c;
  c.robot = "quadruped";
  c.workers = 1;
  c.Set("episode.duration=0.5");
  c.Set("episode.settle=0.2");
  const ResolvedRun run = Resolve(c);
  const Genome g = run.setup.space.Initial();
  const nlohmann::json r = RunRobustnessBench(Tiny(), RecordedPair{&run, &g, &run, &g}, nullptr);
  EXPECT_EQ(r["worlds"], 20);
  EXPECT_EQ(r["nominal"], r["robust"]);
  EXPECT_EQ(r["speed_share"], 1.0);
  const double nominal = r["robust"]["nominal_speed_mps"],
               worst = r["robust"]["worst_perturbed_mps"];
  EXPECT_GT(nominal, 0);
  EXPECT_LE(worst, r["robust"]["median_perturbed_mps"].get<double>());
  EXPECT_DOUBLE_EQ(r["retention"].get<double>(), worst / nominal);
  EXPECT_LE(r["robust"]["falls"].get<int>(), 20);
  // Other worlds, other figures; the same worlds, the same figures.
  RobustnessBenchOptions other = Tiny();
  other.world_seed = 2;
  EXPECT_NE(RunRobustnessBench(other, RecordedPair{&run, &g, &run, &g}, nullptr)["robust"],
            r["robust"]);
  EXPECT_EQ(RunRobustnessBench(Tiny(), RecordedPair{&run, &g, &run, &g}, nullptr), r);
}

// Evolving: the robust run pays M episodes an evaluation, the nominal one; --robust-set
// reaches the robust run alone.
TEST(RobustnessBenchTest, EvolvesBothGaitsAndSaysWhatTheRobustOneCost) {
  std::ostringstream progress;
  RobustnessBenchOptions o = Tiny();
  o.robust_sets = {"fitness.episodes=2"};
  const nlohmann::json r = RunRobustnessBench(o, std::nullopt, &progress);
  ASSERT_EQ(r["methods"].size(), 2u);
  EXPECT_EQ(r["methods"][0]["episodes_per_evaluation"], 1.0);
  EXPECT_EQ(r["methods"][1]["episodes_per_evaluation"], 2.0);
  EXPECT_EQ(r["methods"][1]["method"], "robust (fitness.episodes=2)");
  EXPECT_EQ(r["per_seed"].size(), 1u);
  EXPECT_NE(progress.str().find("robust"), std::string::npos);
  std::ostringstream printed;
  PrintRobustnessBench(r, printed);
  EXPECT_NE(printed.str().find("retention"), std::string::npos);
}

// Several methods in one bench: the nominal runs are learned once and shared; every method has
// its row with its scores and price, and the first one is the result's "robust".
TEST(RobustnessBenchTest, ComparesMethodsAgainstOneNominalRun) {
  std::ostringstream progress;
  RobustnessBenchOptions o = Tiny();
  o.methods = {"none", "fitness.episodes=2  fitness.aggregate=quantile"};
  const nlohmann::json r = RunRobustnessBench(o, std::nullopt, &progress);
  ASSERT_EQ(r["methods"].size(), 3u);
  const std::string log = progress.str();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 3) << log;
  EXPECT_EQ(r["methods"][0]["method"], "nominal");
  EXPECT_EQ(r["methods"][0]["scores"], r["nominal"]);
  EXPECT_EQ(r["methods"][1]["method"], "robust (worst of M, seed 002 Algorithm 1)");
  EXPECT_EQ(r["methods"][1]["scores"], r["robust"]);
  EXPECT_EQ(r["methods"][1]["speed_share"], r["speed_share"]);
  EXPECT_EQ(r["methods"][1]["episodes_per_evaluation"], 3.0);
  EXPECT_EQ(r["methods"][2]["method"], "robust (fitness.episodes=2, fitness.aggregate=quantile)");
  EXPECT_EQ(r["methods"][2]["episodes_per_evaluation"], 2.0);
  EXPECT_EQ(r["methods"][2]["per_seed"].size(), 1u);
  // The same method alone gives the same row: the shared nominal run changes nothing.
  RobustnessBenchOptions alone = Tiny();
  alone.methods = {"fitness.episodes=2 fitness.aggregate=quantile"};
  const nlohmann::json a = RunRobustnessBench(alone, std::nullopt, nullptr);
  EXPECT_EQ(a["robust"], r["methods"][2]["scores"]);
  std::ostringstream printed;
  PrintRobustnessBench(r, printed);
  EXPECT_NE(printed.str().find("fitness.episodes=2, fitness.aggregate=quantile"), std::string::npos)
      << printed.str();
}

// Seed 002 4.2's refinement: a nominal phase, then Algorithm 1 from its best, both phases
// within the one budget and both paid for in the method's row.
TEST(RobustnessBenchTest, RefinementRunsANominalPhaseThenTheRobustOneFromItsBest) {
  std::ostringstream progress;
  RobustnessBenchOptions o = Tiny();
  o.budget = 24;
  o.methods = {"refine=8", "refine=8 optimizer.sigma0=0.05"};
  const nlohmann::json r = RunRobustnessBench(o, std::nullopt, &progress);
  const nlohmann::json& row = r["methods"][1];
  // The second method refines the same nominal phase: learned once, paid for by both.
  const std::string log = progress.str();
  EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 4) << log;
  EXPECT_EQ(r["methods"][2]["method"], "robust (refine=8, optimizer.sigma0=0.05)");
  EXPECT_EQ(r["methods"][2]["evaluations"], row["evaluations"]);
  EXPECT_NE(r["methods"][2]["scores"], row["scores"]);
  EXPECT_EQ(row["method"], "robust (refine=8)");
  EXPECT_NE(progress.str().find("the nominal phase of refine, 8 evaluations"), std::string::npos)
      << progress.str();
  EXPECT_NE(progress.str().find("refining the nominal phase's best"), std::string::npos);
  // One episode an evaluation in the nominal phase, three after it: the phases' evaluations
  // follow from the row's, and each ends at the first generation boundary past its budget.
  const double evaluations = row["evaluations"].get<double>();
  const double episodes = row["episodes_per_evaluation"].get<double>() * evaluations;
  const double nominal_phase = (3 * evaluations - episodes) / 2;
  EXPECT_GE(evaluations, 24);
  EXPECT_GE(nominal_phase, 8);
  EXPECT_LT(nominal_phase, 24);
}

// --record: the runs the bench learns are in the database, and the recorded pair scores as the
// bench scored the gaits it evolved; recording changes nothing of what is learned.
TEST(RobustnessBenchTest, RecordedRunsScoreAgainAsTheBenchScoredThem) {
  test::ScratchDir s;
  RobustnessBenchOptions o = Tiny();
  o.record_db = (s.dir / "bench.db").string();
  const nlohmann::json r = RunRobustnessBench(o, std::nullopt, nullptr);
  const std::vector<int64_t> nominal = r["methods"][0]["run_ids"],
                             robust = r["methods"][1]["run_ids"];
  ASSERT_EQ(nominal.size(), 1u);
  ASSERT_EQ(robust.size(), 1u);
  RunStore store(o.record_db, RunStore::Mode::kReadOnly);
  const RecordedRun a = LoadRecordedRun(store, nominal[0]), b = LoadRecordedRun(store, robust[0]);
  EXPECT_EQ(a.record.name, "robustness: nominal, seed 1");
  EXPECT_EQ(b.record.name, "robustness: robust (worst of M, seed 002 Algorithm 1), seed 1");
  const nlohmann::json again = RunRobustnessBench(
      Tiny(),
      RecordedPair{&a.resolved, &a.record.best->genome, &b.resolved, &b.record.best->genome},
      nullptr);
  EXPECT_EQ(again["nominal"], r["nominal"]);
  EXPECT_EQ(again["robust"], r["robust"]);
  RobustnessBenchOptions unrecorded = Tiny();
  EXPECT_EQ(RunRobustnessBench(unrecorded, std::nullopt, nullptr)["robust"], r["robust"]);
}

TEST(RobustnessBenchTest, BadMethodsAreNamedBeforeAnyRunLearns) {
  RobustnessBenchOptions o = Tiny();
  o.methods = {"none", "fitness.episodes"};
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--method must be key=value settings separated by spaces (and refine=N), or none, "
            "got 'fitness.episodes'");
  o.methods = {" "};
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--method must be key=value settings separated by spaces (and refine=N), or none, "
            "got an empty one");
  o.methods = {"refine=12"};
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--method: refine must be a number of evaluations in [1, 12) (--budget 12), got '12'");
  o.methods = {"none", "fitness.race=3"};  // refused by fitness robust, before the nominal run
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "robust: setting 'race' must be below episodes (3), got 3");
}

TEST(RobustnessBenchTest, BadRangesAreNamed) {
  RobustnessBenchOptions o = Tiny();
  o.friction = {1.5, 0.5};
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--friction must be LO,HI with 0 < LO <= HI, got 1.5,0.5");
  o = Tiny();
  o.worlds = 5;
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--worlds must be in [20, 10000], got 5");
  o = Tiny();
  o.latency = -1;
  EXPECT_EQ(test::ErrorOf([&] { RunRobustnessBench(o, std::nullopt, nullptr); }),
            "--latency must be in [0, 1] s, got -1");
}

}  // namespace
}  // namespace evogait::bench
