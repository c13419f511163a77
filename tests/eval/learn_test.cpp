#include "evogait/eval/learn.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>

#include "../test_util.hpp"
#include "evogait/fitness/fitness.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/optim/registry.hpp"
#include "evogait/sim/robot.hpp"

namespace evogait {
namespace {

// The quadruped's oscillator trot for 1 s episodes: a small setup of the loop.
LearnSetup Tiny(int workers, const std::string& optimizer = "cmaes") {
  LearnSetup s;
  s.task.robot = Robot::Load("quadruped");
  s.task.gait = MakeGait("oscillator", RobotGaitSettings("oscillator", *s.task.robot, {}));
  s.task.fitness = MakeFitness("distance-stability");
  s.task.episode.duration = 1;
  s.task.episode.settle = 0.2;
  s.space = StartingSpace(*s.task.gait, *s.task.robot);
  s.optimizer = optimizer;
  if (optimizer == "cmaes") s.optimizer_settings = {{"sigma0", 0.1}, {"eval_initial", true}};
  s.seed = 5;
  s.budget = 24;
  s.workers = workers;
  return s;
}

TEST(LearnTest, ATinyRunIsTheSameOnOneAndTwoWorkers) {
  const LearnResult a = Learn(Tiny(1));
  const LearnResult b = Learn(Tiny(2));
  EXPECT_EQ(a.best.fitness, b.best.fitness);
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_GE(a.evaluations, 24);
  EXPECT_EQ(a.stop_reasons, std::vector<std::string>{"Budget"});
  ASSERT_FALSE(a.log.empty());
  EXPECT_EQ(a.log.back().evaluations, a.evaluations);
  EXPECT_EQ(a.log.back().best_fitness, a.best.fitness);
  EXPECT_EQ(a.log.back().best_speed_mps, a.best.metrics.mean_speed);
}

// LearnHooks::evaluate (the MPI layer's way in) replaces the loop's own pool: an evaluator
// that answers the same gives the same run.
TEST(LearnTest, AnOutsideEvaluatorGivesTheSameRun) {
  const LearnSetup setup = Tiny(1);
  Evaluator outside(setup.task, 2, setup.seed);
  std::vector<int64_t> generations;
  LearnHooks hooks;
  hooks.evaluate = [&](const std::vector<Genome>& genomes, int64_t generation) {
    generations.push_back(generation);
    return outside.Evaluate(genomes, generation);
  };
  const LearnResult a = Learn(setup);
  const LearnResult b = Learn(setup, hooks);
  EXPECT_EQ(a.best.fitness, b.best.fitness);
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(a.episodes, b.episodes);
  ASSERT_EQ(generations.size(), b.log.size());
  EXPECT_EQ(generations.front(), 0);

  LearnSetup live = setup;
  live.live.enabled = true;
  EXPECT_EQ(test::ErrorOf([&] { Learn(live, hooks); }), "a live run evaluates on its one robot");
}

// Everything a run's generations produced, captured from LearnHooks::record.
struct Captured {
  std::vector<std::vector<Genome>> genomes;
  std::vector<std::vector<double>> fitness;
  std::vector<nlohmann::json> states;
  std::vector<LearnLoopState> loops;
};

LearnHooks Capture(Captured& c) {
  LearnHooks h;
  h.record = [&c](const GenerationRecord& r) {
    c.genomes.push_back(r.genomes);
    std::vector<double> f;
    for (const Evaluation& e : r.evaluations) f.push_back(e.fitness);
    c.fitness.push_back(f);
    c.states.push_back(r.optimizer_state);
    c.loops.push_back(r.loop);
  };
  return h;
}

// pycma's eval_initial_x: the robot's designed start is individual 0 of generation 0, so the
// run's best is never worse than the start; the samples follow it.
TEST(LearnTest, CmaesEvaluatesTheStartGenomeFirst) {
  LearnSetup setup = Tiny(1);
  Captured c;
  const LearnResult r = Learn(setup, Capture(c));
  ASSERT_GE(c.genomes.size(), 2u);
  const int64_t lambda =
      MakeOptimizer("cmaes", setup.space.Normalized(), setup.seed, setup.optimizer_settings)
          ->settings()["lambda"];
  ASSERT_EQ(static_cast<int64_t>(c.genomes[0].size()), lambda + 1);
  EXPECT_EQ(static_cast<int64_t>(c.genomes[1].size()), lambda);
  const Genome start = setup.space.Initial();
  for (size_t i = 0; i < start.size(); ++i) EXPECT_NEAR(c.genomes[0][0][i], start[i], 1e-12) << i;
  EXPECT_GE(r.best.fitness, c.fitness[0][0]);
  // Off on request: generation 0 is lambda samples.
  setup.optimizer_settings["eval_initial"] = false;
  Captured off;
  Learn(setup, Capture(off));
  ASSERT_FALSE(off.genomes.empty());
  EXPECT_EQ(static_cast<int64_t>(off.genomes[0].size()), lambda);
}

// The progress line's ETA: the budget at the evaluation rate, or sooner a live run's --sim-time
// at its simulated seconds per wall second, or the time limit.
TEST(LearnTest, EstimatedSecondsLeftForeseesTheFirstStop) {
  LearnSetup c;
  c.budget = 1000;
  GenerationStats r;
  EXPECT_EQ(EstimatedSecondsLeft(r, c), 0);  // no rate yet
  r.evaluations = 200;
  r.evaluations_per_s = 20;
  r.wall_s = 10;
  EXPECT_DOUBLE_EQ(EstimatedSecondsLeft(r, c), 40);  // 800 evaluations at 20 per s
  c.time_limit = 25;
  EXPECT_DOUBLE_EQ(EstimatedSecondsLeft(r, c), 15);
  c.time_limit = 0;
  c.live.enabled = true;
  c.live.sim_time = 300;
  r.sim_s = 100;  // 10 simulated s per wall s: 200 s of simulation left take 20 s
  EXPECT_DOUBLE_EQ(EstimatedSecondsLeft(r, c), 20);
  r.sim_s = 20;  // 2 per wall s: 140 s, after the budget's 40
  EXPECT_DOUBLE_EQ(EstimatedSecondsLeft(r, c), 40);
  c.live.sim_time = 0;  // no simulated-time stop
  r.sim_s = 100;
  EXPECT_DOUBLE_EQ(EstimatedSecondsLeft(r, c), 40);
}

// Resuming from the checkpoint of generation g gives, bit for bit, the genomes, the
// fitness and the best of the run never interrupted.
TEST(LearnResumeTest, ResumingFromAGenerationIsBitIdenticalToTheRunNeverInterrupted) {
  // "directed-ga+reference": with a fixed reference (--reference-from), recorded in gait units.
  for (const std::string name :
       {"cmaes", "ga", "directed-ga", "directed-ga+reference", "micro-ga"}) {
    SCOPED_TRACE(name);
    LearnSetup config = Tiny(2, name.substr(0, name.find('+')));
    if (config.optimizer == "ga" || config.optimizer == "directed-ga") {
      config.optimizer_settings["population"] = 8;
    }
    if (name == "directed-ga+reference") {
      const SearchSpace unit = config.space.Normalized();
      Genome a = unit.Initial(), b = unit.Initial();
      for (size_t i = 0; i < a.size(); ++i) b[i] = std::min(1.0, a[i] + 0.01);
      config.optimizer_settings["reference"] = {a, b};
    }
    // Three generations whatever the population.
    Captured probe;
    LearnSetup one = config;
    one.budget = 1;
    Learn(one, Capture(probe));
    ASSERT_EQ(probe.genomes.size(), 1u);
    config.budget = 3 * static_cast<int64_t>(probe.genomes[0].size());

    Captured whole;
    const LearnResult straight = Learn(config, Capture(whole));
    ASSERT_GE(whole.genomes.size(), 3u);
    const size_t n = whole.genomes.size();

    LearnCheckpoint cp;
    cp.generation = 1;
    cp.optimizer_state = whole.states[0];
    // Through JSON, as the store keeps it.
    cp.loop = nlohmann::json::parse(nlohmann::json(whole.loops[0]).dump()).get<LearnLoopState>();
    cp.log = {straight.log[0]};
    Captured rest;
    LearnHooks hooks = Capture(rest);
    hooks.resume = &cp;
    const LearnResult resumed = Learn(config, hooks);

    ASSERT_EQ(rest.genomes.size(), n - 1);
    for (size_t g = 0; g + 1 < n; ++g) {
      EXPECT_EQ(rest.genomes[g], whole.genomes[g + 1]) << "generation " << g + 2;
      EXPECT_EQ(rest.fitness[g], whole.fitness[g + 1]) << "generation " << g + 2;
      EXPECT_EQ(rest.states[g], whole.states[g + 1]) << "generation " << g + 2;
    }
    EXPECT_EQ(resumed.best_genome, straight.best_genome);
    EXPECT_EQ(resumed.best.fitness, straight.best.fitness);
    EXPECT_EQ(resumed.best.metrics.ToJson(), straight.best.metrics.ToJson());
    EXPECT_EQ(resumed.evaluations, straight.evaluations);
    EXPECT_EQ(resumed.episodes, straight.episodes);
    EXPECT_EQ(resumed.log.size(), straight.log.size());
    EXPECT_EQ(resumed.stop_reasons, straight.stop_reasons);
  }
}

// A curriculum starts on nominal physics (one episode an evaluation), widens with the best
// median so far, never narrows, records its width, and resumes to the bit.
TEST(LearnTest, ACurriculumWidensFromNominalAndResumesBitIdentical) {
  LearnSetup config = Tiny(2);
  config.task.fitness =
      MakeFitness("robust", {{"episodes", 2}, {"curriculum", 0.5}, {"friction", {0.5, 1.5}}});
  config.budget = 40;
  Captured whole;
  const LearnResult straight = Learn(config, Capture(whole));
  ASSERT_GE(straight.log.size(), 3u);
  EXPECT_EQ(straight.log[0].stats.at("curriculum_width"), 0.0);
  EXPECT_EQ(whole.loops[0].episodes, static_cast<int64_t>(whole.genomes[0].size()));
  double before = 0;
  for (const GenerationStats& g : straight.log) {
    EXPECT_GE(g.stats.at("curriculum_width"), before);
    before = g.stats.at("curriculum_width");
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(straight.episodes, straight.evaluations);  // two episodes once the ranges widen

  LearnCheckpoint cp;
  cp.generation = 2;
  cp.optimizer_state = whole.states[1];
  cp.loop = nlohmann::json::parse(nlohmann::json(whole.loops[1]).dump()).get<LearnLoopState>();
  cp.log = {straight.log[0], straight.log[1]};
  Captured rest;
  LearnHooks hooks = Capture(rest);
  hooks.resume = &cp;
  const LearnResult resumed = Learn(config, hooks);
  ASSERT_EQ(rest.fitness.size() + 2, whole.fitness.size());
  for (size_t g = 0; g < rest.fitness.size(); ++g) {
    EXPECT_EQ(rest.fitness[g], whole.fitness[g + 2]) << "generation " << g + 3;
  }
  EXPECT_EQ(resumed.log.back().stats, straight.log.back().stats);
  EXPECT_EQ(resumed.episodes, straight.episodes);

  config.task.fitness = MakeFitness("robust", {{"curriculum", 1}});
  LearnHooks outside;
  outside.evaluate = [](const std::vector<Genome>& g, int64_t) {
    return std::vector<Evaluation>(g.size());
  };
  EXPECT_EQ(test::ErrorOf([&] { Learn(config, outside); }),
            "fitness.curriculum widens the ranges generation by generation on this process's "
            "threads: not with a live run or --mpi");
}

TEST(LearnResumeTest, AResumedRunThatHadAlreadyStoppedRunsNoExtraGeneration) {
  const LearnSetup config = Tiny(1);
  Captured whole;
  const LearnResult straight = Learn(config, Capture(whole));
  LearnCheckpoint cp;
  cp.generation = static_cast<int64_t>(whole.states.size());
  cp.optimizer_state = whole.states.back();
  cp.loop = whole.loops.back();
  cp.log = straight.log;
  Captured rest;
  LearnHooks hooks = Capture(rest);
  hooks.resume = &cp;
  const LearnResult resumed = Learn(config, hooks);
  EXPECT_TRUE(rest.genomes.empty());
  EXPECT_EQ(resumed.stop_reasons, std::vector<std::string>{"Budget"});
  EXPECT_EQ(resumed.best_genome, straight.best_genome);
}

TEST(LearnResumeTest, AStopRequestEndsTheRunAtItsLastCompleteGeneration) {
  Captured c;
  LearnHooks hooks = Capture(c);
  hooks.interrupted = [&c] { return !c.genomes.empty(); };
  const LearnResult r = Learn(Tiny(1), hooks);
  EXPECT_EQ(c.genomes.size(), 1u);
  EXPECT_EQ(r.log.size(), 1u);
  EXPECT_EQ(r.stop_reasons, std::vector<std::string>{"Interrupted"});
}

// An hour-long episode (or a thousand of them) does not hold a stop request up: the episodes
// under way are abandoned, their generation unrecorded.
TEST(LearnResumeTest, AStopRequestEndsEpisodesUnderWay) {
  for (int workers : {1, 2}) {
    LearnSetup setup = Tiny(workers);
    setup.task.episode.duration = 3600;
    setup.task.episode.stop_on_fall = false;
    Captured c;
    LearnHooks hooks = Capture(c);
    std::atomic<int> asked{0};
    hooks.interrupted = [&asked] { return ++asked > 50; };
    const LearnResult r = Learn(setup, hooks);
    EXPECT_TRUE(c.genomes.empty());
    EXPECT_TRUE(r.log.empty());
    EXPECT_EQ(r.evaluations, 0);
    EXPECT_EQ(r.stop_reasons, std::vector<std::string>{"Interrupted"});
  }
}

}  // namespace
}  // namespace evogait
