#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/episode.hpp"
#include "evogait/evaluator.hpp"
#include "evogait/optimizer.hpp"

namespace evogait {

// CMA-ES's initial step in `evogait learn`, in units of the normalized box (unless
// optimizer.sigma0 is set).
inline constexpr double kLearnSigma0 = 0.1;

// Everything `evogait learn` needs, resolved from defaults, --config and the command line.
struct LearnConfig {
  std::string robot = "quadruped";  // a built-in name or a robot.toml path
  std::string task = "walk";        // walk, getup-front, getup-back, getup-side (getup_task.hpp)
  std::string model;                // --model FILE (MJCF or URDF) instead of a robot
  std::string gait;                 // empty: the robot's default
  std::string optimizer;            // empty: the robot's default
  std::string fitness;              // empty: the robot's default
  int64_t budget = 0;               // evaluations; 0: kDefaultBudget
  double time_limit = 0;            // s of wall time, an extra stop (0: none)
  int workers = 0;                  // 0: one per core
  uint64_t seed = 1;
  nlohmann::json optimizer_settings = nlohmann::json::object();
  nlohmann::json gait_settings = nlohmann::json::object();
  nlohmann::json fitness_settings = nlohmann::json::object();
  EpisodeSettings episode;
  bool episode_duration_set = false;  // --set episode.duration given: the robot's default yields
  bool episode_settle_set = false;    // --set episode.settle given: the task's default yields

  // Sized so that the default run takes about a minute on a 2-core machine.
  static constexpr int64_t kDefaultBudget = 1800;

  // Applies one --set key=value: the key names its part, e.g. optimizer.sigma0=0.1,
  // gait.harmonics=3, fitness.delta_max=4, episode.duration=10. Values are read as JSON when
  // they parse (numbers, true/false, [lists]) and as strings otherwise. Throws
  // std::invalid_argument naming the key.
  void Set(const std::string& assignment);
  // Reads a TOML file with an optional [learn] table (robot, model, task, gait, optimizer,
  // fitness, budget, time_limit, workers, seed) and [optimizer], [gait], [fitness], [episode]
  // tables of settings. Throws std::invalid_argument naming the file, the line and the key.
  void LoadToml(const std::string& path);
  // The resolved configuration as JSON (recorded with a run).
  nlohmann::json ToJson() const;
};

struct GenerationReport {
  int64_t generation = 0;
  int64_t evaluations = 0;
  double best_fitness = 0;  // best so far
  double best_speed = 0;    // m/s, of the best so far
  double generation_best = 0, generation_mean = 0, generation_sd = 0;
  double wall_s = 0;
  double evaluations_per_s = 0;
  Stats stats;  // the optimizer's counters
};

struct LearnResult {
  std::string robot, gait, optimizer, fitness;
  std::vector<std::string> parameter_names;
  Genome best_genome;  // in the gait's own units
  Evaluation best;     // its evaluation
  int64_t evaluations = 0;
  int64_t episodes = 0;
  int64_t unstable = 0;  // evaluations flagged unstable
  double wall_s = 0;
  std::vector<std::string> stop_reasons;
  std::vector<GenerationReport> log;
  nlohmann::json config;
  // The loaded robot and gait, so that outputs need not load them again.
  std::shared_ptr<const Robot> robot_model;
  std::shared_ptr<const Gait> gait_model;

  // The JSON object `evogait learn --json` prints.
  nlohmann::json Summary() const;
};

// Runs the learning loop: ask, evaluate on the worker pool, tell, until the budget, the time
// limit or the optimizer's own criteria stop it. The config's task resolves first (WithTask).
// `progress` is called after every generation.
LearnResult Learn(const LearnConfig& config,
                  const std::function<void(const GenerationReport&)>& progress = {});

// Writes best.json, gait_cycle.csv and generations.csv into `dir` (created when missing),
// each through a temporary file renamed into place, so nothing half-written is left.
void WriteLearnOutputs(const LearnResult& result, const LearnConfig& config,
                       const std::string& dir);

}  // namespace evogait
