#include "evogait/learn.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../test_util.hpp"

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

TEST(LearnConfigTest, SetRoutesKeysToTheirPartAndReadsJsonValues) {
  LearnConfig c;
  c.Set("optimizer.sigma0=0.1");
  c.Set("gait.symmetry=none");
  c.Set("fitness.friction=[0.8,1.2]");
  c.Set("episode.duration=4");
  EXPECT_EQ(c.optimizer_settings["sigma0"], 0.1);
  EXPECT_EQ(c.gait_settings["symmetry"], "none");
  EXPECT_EQ(c.fitness_settings["friction"], nlohmann::json({0.8, 1.2}));
  EXPECT_EQ(c.episode.duration, 4);
  EXPECT_EQ(ErrorOf([&] { c.Set("sigma0=0.1"); }),
            "--set: key 'sigma0' must start with optimizer., gait., fitness. or episode. (for "
            "example optimizer.sigma0=0.1)");
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.duration=-1"); }),
            "--set: episode.duration must be > 0, got -1");
  EXPECT_EQ(ErrorOf([&] { c.Set("nothing"); }), "--set: expected key=value, got 'nothing'");
}

TEST(LearnConfigTest, TomlFileErrorsNameTheFileAndKey) {
  const std::string path = ::testing::TempDir() + "/learn_config_test.toml";
  std::ofstream(path) << "[learn]\nrobot = \"brat\"\nbudget = 30\n[optimizer]\nsigma0 = 0.2\n"
                         "[episode]\nduration = 3.0\n";
  LearnConfig c;
  c.LoadToml(path);
  EXPECT_EQ(c.robot, "brat");
  EXPECT_EQ(c.budget, 30);
  EXPECT_EQ(c.optimizer_settings["sigma0"], 0.2);
  EXPECT_EQ(c.episode.duration, 3.0);
  std::ofstream(path) << "[learn]\nbudgett = 3\n";
  EXPECT_EQ(ErrorOf([&] { LearnConfig().LoadToml(path); }),
            path +
                ": unknown key 'learn.budgett'; valid: budget, fitness, gait, model, optimizer, "
                "robot, seed, task, time_limit, workers");
  std::ofstream(path) << "[learn\n";
  EXPECT_EQ(ErrorOf([&] { LearnConfig().LoadToml(path); }).rfind(path + ":1: ", 0), 0u);
}

TEST(LearnTest, ATinyRunIsTheSameOnOneAndTwoWorkers) {
  const LearnResult a = Learn(Tiny(1));
  const LearnResult b = Learn(Tiny(2));
  EXPECT_EQ(a.best.fitness, b.best.fitness);
  EXPECT_EQ(a.best_genome, b.best_genome);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_GE(a.evaluations, 24);
  EXPECT_EQ(a.stop_reasons, std::vector<std::string>{"Budget"});
  EXPECT_EQ(a.robot, "quadruped");
  EXPECT_EQ(a.gait, "oscillator");  // the robot's defaults
  EXPECT_EQ(a.optimizer, "cmaes");
  const nlohmann::json s = a.Summary();
  for (const char* key : {"best_fitness", "best_speed_mps", "fell", "non_foot_contact",
                          "evaluations", "wall_s", "stop_reason"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  ASSERT_FALSE(a.log.empty());
  EXPECT_EQ(a.log.back().evaluations, a.evaluations);
}

TEST(LearnTest, OutputsAreWrittenWhole) {
  const LearnConfig config = Tiny(2);
  const LearnResult r = Learn(config);
  const std::string dir = ::testing::TempDir() + "/learn_outputs";
  std::filesystem::remove_all(dir);
  WriteLearnOutputs(r, config, dir);
  for (const char* f : {"best.json", "gait_cycle.csv", "generations.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + f + ".tmp")) << f;
  }
  std::ifstream best(dir + "/best.json");
  const nlohmann::json j = nlohmann::json::parse(best);
  EXPECT_EQ(j["fitness"], r.best.fitness);
  EXPECT_EQ(j["genome"].size(), r.parameter_names.size());
  // One gait cycle at the control rate, plus the header.
  std::ifstream cycle(dir + "/gait_cycle.csv");
  int lines = 0;
  for (std::string line; std::getline(cycle, line);) ++lines;
  const double period = j["genome"]["period_s"].get<double>();
  EXPECT_NEAR(lines - 1, std::ceil(period / config.episode.control_dt - 1e-9), 1.0);
}

TEST(LearnTest, UnknownNamesAreRefusedBeforeAnyWork) {
  LearnConfig c = Tiny(1);
  c.gait = "moonwalk";
  EXPECT_EQ(ErrorOf([&] { Learn(c); }),
            "unknown gait 'moonwalk'; valid: command-string, cpg, fourier, keyframes, locus, "
            "oscillator");
  c = Tiny(1);
  c.optimizer = "annealing";
  EXPECT_EQ(ErrorOf([&] { Learn(c); }).rfind("unknown optimizer 'annealing'; valid: ", 0), 0u);
  c = Tiny(1);
  c.robot = "hexapod";
  EXPECT_EQ(ErrorOf([&] { Learn(c); }).rfind("unknown robot 'hexapod'", 0), 0u);
}

}  // namespace
}  // namespace evogait
