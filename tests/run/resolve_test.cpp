#include "evogait/run/resolve.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../sim/menagerie_quadruped.hpp"
#include "../test_util.hpp"
#include "evogait/fitness/fitness.hpp"

namespace evogait {
namespace {

using test::ErrorOf;

LearnConfig Tiny(int workers) {
  LearnConfig c;
  c.robot = "quadruped";
  c.budget = 24;
  c.workers = workers;
  c.seed = 5;
  c.Set("episode.duration=1");
  c.Set("episode.settle=0.2");
  return c;
}

TEST(LearnTest, UnknownNamesAreRefusedBeforeAnyWork) {
  LearnConfig c = Tiny(1);
  c.gait = "moonwalk";
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }),
            "unknown gait 'moonwalk'; valid: command-string, cpg, fourier, keyframes, locus, "
            "oscillator");
  c = Tiny(1);
  c.optimizer = "annealing";
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }).rfind("unknown optimizer 'annealing'; valid: ", 0), 0u);
  c = Tiny(1);
  c.robot = "hexapod";
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }).rfind("unknown robot 'hexapod'", 0), 0u);
}

// A generation larger than the budget is refused before the optimizer would allocate it, under
// each optimizer's own name for its size; one that fits the budget is not.
TEST(ResolveTest, AGenerationLargerThanTheBudgetIsRefused) {
  LearnConfig c = Tiny(1);
  c.Set("optimizer.lambda=100000000");
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }),
            "optimizer.lambda = 100000000 is more than the budget of 24 evaluations: not one "
            "generation would fit (raise --budget or lower optimizer.lambda)");
  c = Tiny(1);
  c.optimizer = "ga";
  c.Set("optimizer.population=25");
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }).rfind("optimizer.population = 25 is more than", 0), 0u);
  c = Tiny(1);
  c.optimizer = "ga";
  c.Set("optimizer.population=24");
  EXPECT_NO_THROW(Resolve(c));
}

// robot.toml's [defaults.realism] sets the fitness's limits unless the run does.
TEST(LearnTest, RobotRealismDefaultsYieldToTheRun) {
  LearnConfig config = Tiny(1);
  EXPECT_EQ(Resolve(config).setup.task.fitness->settings()["max_limit_share"], 0.5);  // quadruped
  EXPECT_EQ(Resolve(config).setup.task.fitness->settings()["max_stall_share"], 0.1);
  EXPECT_EQ(Resolve(config).setup.task.fitness->settings()["min_clearance"], 0.01);  // default
  config.Set("fitness.max_limit_share=0.1");
  EXPECT_EQ(Resolve(config).setup.task.fitness->settings()["max_limit_share"], 0.1);
  LearnConfig darwin = Tiny(1);
  darwin.robot = "darwin";  // no [defaults.realism]: the fitness's own 10 %
  EXPECT_EQ(Resolve(darwin).setup.task.fitness->settings()["max_limit_share"], 0.1);
}

// robot.toml's [defaults.gait_settings] makes the gait unless the run sets the key, and the run
// records what it used.
TEST(LearnTest, RobotGaitSettingsYieldToTheRunAndAreRecorded) {
  LearnConfig config = Tiny(1);  // the quadruped, oscillator
  EXPECT_EQ(Resolve(config).gait_settings, (nlohmann::json{{"shape", 1.0}}));
  config.Set("gait.shape=0");
  EXPECT_EQ(Resolve(config).gait_settings, (nlohmann::json{{"shape", 0.0}}));
  LearnConfig darwin = Tiny(1);
  darwin.robot = "darwin";  // none: seed 002's sine
  EXPECT_EQ(Resolve(darwin).gait_settings, nlohmann::json::object());
  EXPECT_EQ(Resolve(Tiny(1)).ConfigJson()["resolved"]["gait_settings"],
            (nlohmann::json{{"shape", 1.0}}));
}

// The optimizer's traits, not its name, give a learning run its defaults: CMA-ES's small first
// step and its evaluation of the start genome.
TEST(ResolveTest, OptimizerTraitsGiveTheLearningDefaultsUnderTheRunsOwn) {
  LearnConfig c = Tiny(1);
  EXPECT_EQ(Resolve(c).setup.optimizer_settings["sigma0"], 0.1);
  EXPECT_EQ(Resolve(c).setup.optimizer_settings["eval_initial"], true);
  EXPECT_EQ(Resolve(c).optimizer_resolved["sigma0"], 0.1);
  c.Set("optimizer.sigma0=0.2");
  EXPECT_EQ(Resolve(c).setup.optimizer_settings["sigma0"], 0.2);
  // Another optimizer gets none of them; a CMA-ES setting is refused, before any work.
  c.optimizer = "ga";
  const std::string error = ErrorOf([&] { Resolve(c); });
  EXPECT_EQ(error.rfind("ga: unknown setting 'sigma0'; valid: ", 0), 0u) << error;
  c.optimizer_settings = nlohmann::json::object();
  EXPECT_FALSE(Resolve(c).setup.optimizer_settings.contains("sigma0"));
  EXPECT_FALSE(Resolve(c).setup.optimizer_settings.contains("init"));  // no initial genome
}

// Workers and the budget are resolved once: the machine's cores and the default budget.
// A bare model that stands only in qpos0 (the Menagerie-style quadruped without its keyframe,
// knees at their limit): the run searches a standing pose first and records it, and the
// recorded run's robot, rebuilt from the model text, stands in that pose without a search.
TEST(ResolveTest, ABareModelWithoutAPoseGetsOneFoundAndRecorded) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("evogait_stand_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path model = dir / "quad.xml";
  std::ofstream(model) << test::MenagerieQuadruped(" ");
  LearnConfig c = Tiny(2);
  c.model = model.string();
  const ResolvedRun run = Resolve(c);
  const Robot& robot = run.robot();
  EXPECT_EQ(robot.standing_source(), "found by stand");
  ASSERT_EQ(run.config.standing_pose.size(), 12u);
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(robot.joints()[i].standing, run.config.standing_pose[i]);
  }
  EXPECT_GT(robot.joints()[2].standing, robot.joints()[2].lo);  // the knee off its limit
  EXPECT_LT(robot.joints()[2].standing, robot.joints()[2].hi);
  EXPECT_TRUE(std::any_of(run.inferred.begin(), run.inferred.end(), [](const std::string& l) {
    return l.rfind("standing pose: found by stand (", 0) == 0;
  }));
  // Recorded: the configuration holds the pose, and the robot rebuilt from the text stands in it.
  const LearnConfig recorded = LearnConfig::FromJson(run.ConfigJson());
  EXPECT_EQ(recorded.standing_pose, run.config.standing_pose);
  const ResolvedRun again =
      Resolve(recorded, RobotFromTexts("quad", robot.model_text(), robot.toml_text()));
  for (size_t i = 0; i < 12; ++i) {
    EXPECT_EQ(again.robot().joints()[i].standing, robot.joints()[i].standing);
  }
  EXPECT_EQ(again.robot().standing_height(), robot.standing_height());
  // --no-stand keeps qpos0.
  c.stand = false;
  EXPECT_EQ(Resolve(c).robot().standing_source(), "qpos0");
  std::filesystem::remove_all(dir);
}

// One value per idea: the configuration as given holds no episode setting the task changed
// without being asked (a get-up's settle, stop on falls, lying start); "resolved" holds what
// ran, and the configuration reads back the same.
TEST(ResolveTest, ARunRecordsWhatItsEpisodesRanOnce) {
  LearnConfig c;
  c.robot = "brat";
  c.task = "getup-back";
  c.budget = 6;
  const nlohmann::json j = Resolve(c).ConfigJson();
  for (const char* key : {"duration", "settle", "stop_on_fall", "start_lying"}) {
    EXPECT_FALSE(j["episode"].contains(key)) << key << " in " << j["episode"].dump();
  }
  EXPECT_EQ(j["resolved"]["episode_s"], 5.0);
  EXPECT_EQ(j["resolved"]["settle_s"], 1.0);
  EXPECT_EQ(j["resolved"]["stop_on_fall"], false);
  EXPECT_EQ(j["resolved"]["start_lying"], "back");
  EXPECT_EQ(LearnConfig::FromJson(j).ToJson(), c.ToJson());

  LearnConfig walk;
  walk.Set("episode.settle=0.2");
  walk.Set("episode.stop_on_fall=false");
  const nlohmann::json w = Resolve(walk).ConfigJson();
  EXPECT_EQ(w["episode"]["settle"], 0.2);
  EXPECT_EQ(w["episode"]["stop_on_fall"], false);
  EXPECT_EQ(w["resolved"]["settle_s"], 0.2);
  EXPECT_EQ(w["resolved"]["stop_on_fall"], false);
  EXPECT_EQ(w["resolved"]["start_lying"], "none");
  EXPECT_EQ(LearnConfig::FromJson(w).ToJson(), walk.ToJson());
}

TEST(ResolveTest, WorkersAndBudgetDefaultsAreResolved) {
  LearnConfig c = Tiny(0);
  c.budget = 0;
  const ResolvedRun r = Resolve(c);
  EXPECT_GE(r.setup.workers, 1);
  EXPECT_EQ(r.setup.budget, LearnConfig::kDefaultBudget);
  EXPECT_EQ(r.ConfigJson()["resolved"]["workers"], r.setup.workers);
  EXPECT_EQ(r.ConfigJson()["budget"], 0);  // as given
  EXPECT_EQ(r.ConfigJson()["resolved"]["budget"], LearnConfig::kDefaultBudget);
}

TEST(LearnInitFromTest, TheGivenGenomeBecomesEveryParametersInitialValue) {
  LearnConfig c = Tiny(1);
  const ResolvedRun plain = Resolve(c);
  Genome start = plain.setup.space.Initial();
  for (size_t i = 0; i < start.size(); ++i) {
    start[i] = 0.75 * plain.setup.space[i].lo + 0.25 * plain.setup.space[i].hi;
  }
  for (const Parameter& p : plain.setup.space.parameters()) c.initial_names.push_back(p.name);
  c.initial_genome = start;
  c.init_from = 3;
  EXPECT_EQ(Resolve(c).setup.space.Initial(), start);
  // The GA starts around it rather than from random individuals.
  c.optimizer = "ga";
  EXPECT_EQ(Resolve(c).setup.optimizer_settings["init"], "around-initial");
  c.optimizer = "micro-ga";
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }),
            "--init-from: optimizer 'micro-ga' starts from random bit strings and has no initial "
            "genome; use cmaes, directed-ga, ga or sep-cmaes");
  c.optimizer = "cmaes";
  c.initial_names[0] = "knee";
  const std::string error = ErrorOf([&] { Resolve(c); });
  EXPECT_EQ(error.rfind("--init-from: run 3's genome has parameters (knee, ", 0), 0u) << error;
}

TEST(LearnReferenceFromTest, TheReferenceIsNormalizedAndOnlyForDirectedGa) {
  LearnConfig c = Tiny(1);
  c.optimizer = "directed-ga";
  const SearchSpace space = Resolve(c).setup.space;
  Genome a = space.Initial(), b = space.Initial();
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = 0.75 * space[i].lo + 0.25 * space[i].hi;
    b[i] = space[i].hi;
  }
  c.optimizer_settings["reference"] = {a, b};
  for (const Parameter& p : space.parameters()) c.reference_names.push_back(p.name);
  c.reference_from = 2;
  // Optimizers search the unit box: the reference, given in gait units, is handed over there.
  const nlohmann::json unit = Resolve(c).setup.optimizer_settings["reference"];
  ASSERT_EQ(unit.size(), 2u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(unit[0][i].get<double>(), 0.25, 1e-12);
    EXPECT_EQ(unit[1][i].get<double>(), 1.0);
  }
  c.optimizer = "ga";
  EXPECT_EQ(ErrorOf([&] { Resolve(c); }),
            "--reference-from: optimizer 'ga' has no reference population; use directed-ga");
  c.optimizer = "directed-ga";
  c.reference_names[0] = "knee";
  const std::string error = ErrorOf([&] { Resolve(c); });
  EXPECT_EQ(error.rfind("--reference-from: run 2's genomes have parameters (knee, ", 0), 0u)
      << error;
}

}  // namespace
}  // namespace evogait
