#pragma once

// `evogait bench robustness`: the dilemma seed 002 met on the real DARwIn-OP, measured. A gait
// evolved nominally and one evolved with fitness `robust` (Algorithm 1's worst of M, the same
// budget and seed, latency fixed, the other ranges drawn) are each walked nominally and in a
// fixed set of perturbed worlds common to both: nominal speed, median and worst perturbed
// speed, falls, retention (worst / nominal) and the robust gait's share of the nominal gait's
// speed.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "evogait/run/resolve.hpp"

namespace evogait::bench {

struct RobustnessBenchOptions {
  std::string robot = "quadruped";
  int64_t budget = 1800;  // evaluations of each learn run
  int seeds = 1;          // learn seeds 1..seeds; over several, medians and falls summed
  int worlds = 20;        // perturbed worlds, at least 20
  uint64_t world_seed = 1;
  int workers = 0;  // of the learn runs (0: one per core); results do not depend on it
  // The worlds' ranges (multipliers) and their fixed latency (s); the robust run evolves
  // against the same.
  std::array<double, 2> friction{0.5, 1.5}, mass{0.85, 1.15}, gain{0.8, 1.2};
  double latency = 0.05;
  std::vector<std::string> sets;         // --set for both runs (gait.*, episode.*, optimizer.*)
  std::vector<std::string> robust_sets;  // for every robust run (fitness.episodes=5, ...)
  // The robust runs to compare, each a space-separated list of settings on top of robust_sets,
  // or "none" for Algorithm 1 as it is; empty: one, "none". The nominal runs are learned once
  // per seed and shared by every method.
  std::vector<std::string> methods;
  // A run database to record every run the bench learns in (replay, video, report; recorded
  // pairs score again as RecordedPair), named "robustness: WHAT, seed S"; empty: none.
  std::string record_db;
};

// Two recorded gaits to score instead of evolving them: the runs resolved and their best genomes.
struct RecordedPair {
  const ResolvedRun* nominal = nullptr;
  const Genome* nominal_genome = nullptr;
  const ResolvedRun* robust = nullptr;
  const Genome* robust_genome = nullptr;
};

// Throws std::invalid_argument for bad options (naming them) before any work. The result's
// "robust", "retention", "speed_share" and "per_seed" are the first method's; "methods" has a
// row for the nominal runs and one for every method, with its scores and its price.
nlohmann::json RunRobustnessBench(const RobustnessBenchOptions& options,
                                  const std::optional<RecordedPair>& recorded,
                                  std::ostream* progress);
void PrintRobustnessBench(const nlohmann::json& result, std::ostream& out);

}  // namespace evogait::bench
