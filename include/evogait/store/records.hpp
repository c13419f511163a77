#pragma once

// What the run store keeps, as plain records: the store stands on core alone and knows nothing
// of the learning loop's types (the run layer converts).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "evogait/core/generation.hpp"

namespace evogait {

// One evaluated individual.
struct IndividualRecord {
  int64_t id = 0, run_id = 0;  // 0 when not from a store
  int64_t generation = 0, index = 0;
  std::vector<double> genome;      // the gait's units
  std::vector<double> normalized;  // the unit box the optimizer searched
  double fitness = 0;
  int episodes = 0;
  // {"fell", "crawling", "shuffling", "sliding", "straining", "unstable"}: true or false.
  nlohmann::json flags = nlohmann::json::object();
  nlohmann::json metrics;  // every episode metric (and "live" for a live trial)
};

// A run: what it was begun with, how far it got, how it ended. The store fills the header
// (Load, Runs); the run layer adds the generation log and one individual (the best) for what
// run.json holds and the report and the video read.
struct RunRecord {
  int64_t id = 0;  // 0: not recorded (--no-db)
  std::string name, created, updated, version;
  std::string status;  // "running" (or killed), "finished", "interrupted"
  std::string stop_reason;
  std::optional<int64_t> sweep_id;
  uint64_t seed = 0;
  nlohmann::json config;  // the configuration as given, plus "resolved"
  std::string robot, gait, optimizer, fitness;
  std::vector<std::string> parameter_names;
  std::string model_text, toml_text;  // the robot as loaded (toml_text empty: --model)
  int64_t generations = 0, evaluations = 0, episodes = 0;
  double best_fitness = 0, best_speed_mps = 0, wall_s = 0;  // 0 before the first generation
  nlohmann::json summary;         // `learn --json`'s object once finished; null before
  std::vector<std::string> tags;  // `runs tag`, in the order given
  // Not columns of the runs table.
  std::vector<GenerationStats> log;
  std::optional<IndividualRecord> best;
};

// The header of a run as `evogait runs --json` and the dashboard list it: "id", "name",
// "created", "updated", "robot", "gait", "optimizer", "fitness", "seed", "generations",
// "evaluations", "episodes", "best_fitness", "best_speed_mps", "wall_s", "status",
// "stop_reason", "sweep_id" (null outside a sweep), "tags", "version".
nlohmann::json RunRowJson(const RunRecord& run);

// What a run resumes from: the optimizer's State() (RNG included) and the loop's own state
// after a generation.
struct CheckpointRecord {
  int64_t generation = 0;  // 0: nothing recorded yet
  nlohmann::json optimizer_state, loop;
};

}  // namespace evogait
