#include "evogait/eval/evaluator.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "../gait/gait_models.hpp"
#include "../test_util.hpp"

namespace evogait {
namespace {

Task QuadTask(const std::string& fitness, const nlohmann::json& fitness_settings = {}) {
  Task task;
  task.robot = gait_test::Quad();
  task.gait = MakeGait("oscillator");
  task.fitness = MakeFitness(fitness, fitness_settings);
  task.episode.duration = 0.6;
  task.episode.settle = 0.1;
  return task;
}

std::vector<Genome> Batch(const Task& task, int n) {
  const SearchSpace space = task.gait->Space(*task.robot);
  std::vector<Genome> out;
  Rng rng(3);
  for (int i = 0; i < n; ++i) {
    Genome g = space.Initial();
    for (size_t k = 0; k < g.size(); ++k) g[k] += 0.2 * (space[k].hi - space[k].lo) * rng.Normal();
    out.push_back(space.Project(g));
  }
  return out;
}

void ExpectSame(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].fitness, b[i].fitness) << i;
    EXPECT_EQ(a[i].metrics.foot_forward, b[i].metrics.foot_forward) << i;
    EXPECT_EQ(a[i].metrics.steps, b[i].metrics.steps) << i;
  }
}

TEST(EvaluatorTest, ResultsDoNotDependOnTheNumberOfWorkers) {
  const Task task = QuadTask("distance-stability");
  const std::vector<Genome> batch = Batch(task, 7);
  Evaluator one(task, 1, 42), three(task, 3, 42);
  ExpectSame(one.Evaluate(batch, 0), three.Evaluate(batch, 0));
  // A second generation through the same pool, and a single evaluation on the caller's thread.
  const std::vector<Evaluation> again = three.Evaluate(batch, 1);
  EXPECT_EQ(one.EvaluateOne(batch[4], 1, 4).fitness, again[4].fitness);
  EXPECT_EQ(three.episodes_run(), 14);
}

TEST(EvaluatorTest, RobustRandomnessComesFromSeedGenerationAndIndex) {
  // seed 002 Algorithm 1: M = 3 randomized episodes make one evaluation.
  const Task task = QuadTask("robust", {{"episodes", 3}});
  const std::vector<Genome> batch = Batch(task, 4);
  Evaluator a(task, 2, 9), b(task, 1, 9), c(task, 2, 10);
  const std::vector<Evaluation> ea = a.Evaluate(batch, 5);
  ExpectSame(ea, b.Evaluate(batch, 5));
  EXPECT_EQ(ea[0].episodes, 3);
  EXPECT_EQ(a.episodes_run(), 12);
  // The same genome in another slot, generation or run meets other physics.
  EXPECT_NE(a.EvaluateOne(batch[0], 5, 1).metrics.foot_forward, ea[0].metrics.foot_forward);
  EXPECT_NE(c.EvaluateOne(batch[0], 5, 0).metrics.foot_forward, ea[0].metrics.foot_forward);
}

// Common random numbers: every candidate of a generation meets the same worlds, so the same
// genome scores the same in any slot; the next generation meets other worlds; the workers
// still change nothing.
TEST(EvaluatorTest, CommonWorldsAreTheGenerationsNotTheCandidates) {
  const Task task = QuadTask("robust", {{"episodes", 3}, {"common_worlds", true}});
  EXPECT_EQ(task.fitness->settings()["common_worlds"], true);
  EXPECT_FALSE(QuadTask("robust").fitness->settings().contains("common_worlds"));
  const std::vector<Genome> batch = Batch(task, 4);
  Evaluator a(task, 2, 9), b(task, 1, 9);
  const std::vector<Evaluation> ea = a.Evaluate(batch, 5);
  ExpectSame(ea, b.Evaluate(batch, 5));
  EXPECT_EQ(a.EvaluateOne(batch[0], 5, 3).metrics.foot_forward, ea[0].metrics.foot_forward);
  EXPECT_NE(a.EvaluateOne(batch[0], 6, 0).metrics.foot_forward, ea[0].metrics.foot_forward);
}

// The race: the best half is what every candidate running all M episodes gives, in the same
// order and to the bit; the others ran fewer episodes and keep the (higher or equal) minimum of
// those; the workers change nothing.
TEST(EvaluatorTest, ARaceDecidesTheBestShareExactlyWithFewerEpisodes) {
  const Task full = QuadTask("robust", {{"episodes", 4}});
  const Task raced = QuadTask("robust", {{"episodes", 4}, {"race", 1}, {"race_top", 0.5}});
  EXPECT_EQ(raced.fitness->settings()["race"], 1);
  EXPECT_FALSE(full.fitness->settings().contains("race"));
  const std::vector<Genome> batch = Batch(full, 10);
  Evaluator all(full, 2, 7), one(raced, 1, 7), three(raced, 3, 7);
  const std::vector<Evaluation> f = all.Evaluate(batch, 2);
  const std::vector<Evaluation> r = one.Evaluate(batch, 2);
  ExpectSame(r, three.Evaluate(batch, 2));
  EXPECT_EQ(one.episodes_run(), three.episodes_run());
  EXPECT_LT(one.episodes_run(), all.episodes_run());

  auto ranked = [](const std::vector<Evaluation>& e) {
    std::vector<size_t> order(e.size());
    for (size_t i = 0; i < e.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return e[a].fitness > e[b].fitness; });
    return order;
  };
  const std::vector<size_t> best_full = ranked(f), best_raced = ranked(r);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(best_raced[k], best_full[k]) << k;
    EXPECT_EQ(r[best_raced[k]].fitness, f[best_full[k]].fitness) << k;
    EXPECT_EQ(r[best_raced[k]].episodes, 4) << k;
  }
  int short_runs = 0;
  for (size_t i = 0; i < batch.size(); ++i) {
    EXPECT_GE(r[i].fitness, f[i].fitness) << i;  // the minimum of fewer episodes
    if (r[i].episodes < 4) ++short_runs;
  }
  EXPECT_GT(short_runs, 0);
}

TEST(EvaluatorTest, RaceSettingsAreChecked) {
  using test::ErrorOf;
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"episodes", 3}, {"race", 3}});
            }),
            "robust: setting 'race' must be below episodes (3), got 3");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"race", 1}, {"aggregate", "quantile"}});
            }),
            "robust: setting 'race' needs aggregate min, got aggregate quantile");
  EXPECT_EQ(ErrorOf([] {
              MakeFitness("robust", {{"race", 1}, {"race_top", 0}});
            }),
            "robust: setting 'race_top' must be > 0, got 0");
}

TEST(EvaluatorTest, RefusesBadArguments) {
  Task task = QuadTask("speed");
  try {
    Evaluator e(task, -1, 1);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "workers must be >= 0, got -1");
  }
}

}  // namespace
}  // namespace evogait
