#include "evogait/run/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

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
  // Text JSON cannot hold (found by tests/fuzz/settings_fuzz.cpp): refused, not an internal
  // error when the value is printed.
  EXPECT_EQ(ErrorOf([&] {
              c.Set(
                  "episode.control_dt=1.\xb0"
                  "1");
            }),
            "--set: the setting is not UTF-8 text (byte 0xb0 at position 22)");
  EXPECT_EQ(ErrorOf([&] { c.Set("gait.sh\xffpe=1"); }),
            "--set: the setting is not UTF-8 text (byte 0xff at position 8)");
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
                "robot, seed, task, time_limit, workers; did you mean 'budget'?");
  std::ofstream(path) << "[learn\n";
  EXPECT_EQ(ErrorOf([&] { LearnConfig().LoadToml(path); }).rfind(path + ":1: ", 0), 0u);
}

TEST(LearnConfigTest, JsonRoundTripKeepsEverySetting) {
  LearnConfig c = Tiny(3);
  c.Set("optimizer.sigma0=0.2");
  c.Set("fitness.friction=[0.8,1.2]");
  c.time_limit = 7;
  c.initial_genome = {0.5, 0.25};
  c.initial_names = {"a", "b"};
  c.init_from = 4;
  c.reference_from = 5;
  c.reference_names = {"a", "b"};
  c.Set("episode.max_duration=7200");
  c.Set("episode.ramp=0.75");
  nlohmann::json j = c.ToJson();
  j["resolved"] = {{"ignored", true}};
  EXPECT_EQ(LearnConfig::FromJson(j).ToJson(), c.ToJson());
  EXPECT_EQ(LearnConfig::FromJson(j).max_episode, 7200);
  EXPECT_FALSE(Tiny(3).ToJson().contains("max_episode"));  // the default is not recorded
  EXPECT_EQ(LearnConfig::FromJson(j).episode.ramp, 0.75);
  EXPECT_FALSE(Tiny(3).ToJson()["episode"].contains("ramp"));
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.ramp=61"); }),
            "--set: episode.ramp must be in [0, 60] s, got 61");
}

// A duration not given is not recorded beside the one the run resolved (the robot's): a
// record says one value per idea. Records that hold the unused default read the same.
TEST(LearnConfigTest, AnEpisodeDurationNotGivenIsNotRecorded) {
  LearnConfig c;
  c.robot = "quadruped";
  EXPECT_FALSE(c.ToJson()["episode"].contains("duration"));
  EXPECT_FALSE(LearnConfig::FromJson(c.ToJson()).episode_duration_set);
  EXPECT_EQ(LearnConfig::FromJson(c.ToJson()).episode.duration, EpisodeSettings{}.duration);
  nlohmann::json old = c.ToJson();
  old["episode"]["duration"] = 10.0;  // as evogait recorded it before
  EXPECT_EQ(LearnConfig::FromJson(old).ToJson(), c.ToJson());
  c.Set("episode.duration=3");
  EXPECT_EQ(c.ToJson()["episode"]["duration"], 3.0);
  EXPECT_EQ(LearnConfig::FromJson(c.ToJson()).episode.duration, 3.0);
}

// The hardware's effects on the commands are recorded only when set, and read back.
TEST(LearnConfigTest, HardwareEffectsRoundTripAndAreChecked) {
  LearnConfig c = Tiny(3);
  EXPECT_FALSE(c.ToJson()["episode"].contains("quantize"));
  EXPECT_FALSE(c.ToJson()["episode"].contains("latency"));
  EXPECT_FALSE(c.ToJson()["episode"].contains("updates"));
  c.Set("episode.quantize=true");
  c.Set("episode.latency=0.008");
  c.Set("episode.updates=sequential");
  c.Set("episode.interpolate=true");
  const LearnConfig back = LearnConfig::FromJson(c.ToJson());
  EXPECT_TRUE(back.episode.quantize);
  EXPECT_EQ(back.episode.latency, 0.008);
  EXPECT_TRUE(back.episode.sequential);
  EXPECT_TRUE(back.episode.interpolate);
  EXPECT_EQ(back.ToJson(), c.ToJson());
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.updates=serial"); }),
            "--set: episode.updates must be \"parallel\" or \"sequential\", got \"serial\"");
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.latency=2"); }),
            "--set: episode.latency must be in [0, 1] s, got 2");
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.quantize=1"); }),
            "--set: episode.quantize must be true or false, got 1");
  EXPECT_EQ(ErrorOf([&] { c.Set("episode.quantise=true"); }),
            "--set: unknown key 'episode.quantise'; valid: episode.control_dt, episode.duration, "
            "episode.interpolate, episode.latency, episode.max_duration, episode.quantize, "
            "episode.ramp, episode.settle, episode.stop_on_fall, episode.updates; did you mean "
            "'episode.quantize'?");
}

TEST(LearnConfigTest, BudgetAndWorkersAreCheckedOneWay) {
  EXPECT_EQ(ErrorOf([] { CheckBudget(0, "--budget"); }), "--budget must be >= 1, got 0");
  EXPECT_EQ(ErrorOf([] { CheckWorkers(-1, "--workers"); }), "--workers must be >= 0, got -1");
  EXPECT_NO_THROW(CheckWorkers(MaxWorkers(), "--workers"));
  EXPECT_EQ(ErrorOf([] { CheckWorkers(MaxWorkers() + 1, "--workers"); }),
            fmt::format("--workers must be <= {} (4 per core; this machine has {}), got {}",
                        MaxWorkers(), MaxWorkers() / 4, MaxWorkers() + 1));
  EXPECT_EQ(ErrorOf([] { CheckTimeLimit(std::nan(""), "--time-limit"); }),
            "--time-limit must be a number of seconds >= 0 (0: none), got nan");
  EXPECT_NO_THROW(CheckTimeLimit(0, "--time-limit"));
  EXPECT_EQ(LearnConfig().DefaultBudget(), LearnConfig::kDefaultBudget);
  LearnConfig live;
  live.live.enabled = true;
  EXPECT_EQ(live.DefaultBudget(), kDefaultLiveBudget);
}

}  // namespace
}  // namespace evogait
