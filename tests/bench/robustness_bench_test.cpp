#include "robustness_bench.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "../test_util.hpp"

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
