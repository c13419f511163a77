#pragma once

// A run's configuration as the user gives it: defaults, a TOML file, --set, the command line.
// The run layer resolves it (resolve.hpp); it is recorded with the run as given.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/eval/live.hpp"
#include "evogait/sim/episode.hpp"
#include "evogait/space/space.hpp"

namespace evogait {

struct LearnConfig {
  std::string robot = "quadruped";      // a built-in name or a robot.toml path
  std::string task = "walk";            // walk, getup-front, getup-back, getup-side (task.hpp)
  std::string model;                    // --model FILE (MJCF or URDF) instead of a robot
  std::vector<std::string> mesh_paths;  // --mesh-path DIR: where else a URDF's meshes may be
  std::string gait;                     // empty: the robot's default
  std::string optimizer;                // empty: the robot's default
  std::string fitness;                  // empty: the robot's default
  int64_t budget = 0;                   // evaluations; 0: the default (DefaultBudget())
  double time_limit = 0;                // s of wall time, an extra stop (0: none)
  int workers = 0;                      // 0: one per core
  uint64_t seed = 1;
  nlohmann::json optimizer_settings = nlohmann::json::object();
  nlohmann::json gait_settings = nlohmann::json::object();
  nlohmann::json fitness_settings = nlohmann::json::object();
  EpisodeSettings episode;
  // episode.max_duration: the longest episode.duration and episode.settle accepted, s of
  // simulated time (an hour unless raised deliberately: a longer episode is more likely a typo).
  static constexpr double kDefaultMaxEpisode = 3600;
  double max_episode = kDefaultMaxEpisode;
  bool episode_duration_set = false;  // episode.duration given: the robot's default yields
  bool episode_settle_set = false;    // episode.settle given: the task's default yields
  // --init-from RUN: the genome (gait units) every optimizer starts from instead of the gait's
  // own initial values, with the parameter names it was recorded under (they must match).
  Genome initial_genome;
  std::vector<std::string> initial_names;
  int64_t init_from = 0;  // the run it came from (recorded; 0: none)
  // --reference-from RUN: the optimizer's fixed reference population (seed 003 3.1) is that
  // run's best individuals, in optimizer_settings (gait units; resolution normalizes it); the
  // run and its parameter names are recorded.
  int64_t reference_from = 0;
  std::vector<std::string> reference_names;
  // A bare model (--model) standing in qpos0, with no keyframe: search for a standing pose
  // before learning (`evogait stand`), unless --no-stand. The pose found is recorded, so that
  // the run's robot is rebuilt standing in it (empty: the model's own pose).
  bool stand = true;
  std::vector<double> standing_pose;
  // `evogait live`: the candidates walk one after another on one robot that is never reset.
  LiveSettings live;

  // Sized so that the default run takes about a minute on a 2-core machine; a live run makes
  // kDefaultLiveBudget robot trials.
  static constexpr int64_t kDefaultBudget = 1800;
  int64_t DefaultBudget() const { return live.enabled ? kDefaultLiveBudget : kDefaultBudget; }

  // Applies one --set key=value: the key names its part, e.g. optimizer.sigma0=0.1,
  // gait.harmonics=3, fitness.delta_max=4, episode.duration=10. Values are read as JSON when
  // they parse (numbers, true/false, [lists]) and as strings otherwise. Throws
  // std::invalid_argument naming the key.
  void Set(const std::string& assignment);
  // Reads a TOML file with an optional [learn] table (robot, model, task, gait, optimizer,
  // fitness, budget, time_limit, workers, seed) and [optimizer], [gait], [fitness], [episode]
  // tables of settings. Throws std::invalid_argument naming the file, the line and the key.
  void LoadToml(const std::string& path);
  // The configuration as JSON (recorded with a run).
  nlohmann::json ToJson() const;
  // The inverse of ToJson() (a "resolved" block, if present, is ignored): how a recorded
  // configuration is read.
  static LearnConfig FromJson(const nlohmann::json& j);
};

// The checks of the numbers every command takes the same way: "--budget must be >= 1, got 0"
// (`what` names the option or key).
void CheckBudget(int64_t budget, const std::string& what);
// Workers from 0 (one per core) to MaxWorkers(): each holds a simulation of its own, so a number
// far past the cores only costs memory.
void CheckWorkers(int64_t workers, const std::string& what);
int MaxWorkers();  // 4 per core of this machine
// A wall-time stop in seconds: a number >= 0 (0: none).
void CheckTimeLimit(double seconds, const std::string& what);

}  // namespace evogait
