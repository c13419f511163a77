#pragma once

// The learning loop: ask, evaluate, tell, until a stop. It runs a resolved setup (the run layer
// resolves configurations, run/resolve.hpp) and parses nothing; it records nothing itself but
// hands every generation to a hook.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "evogait/core/generation.hpp"
#include "evogait/eval/evaluator.hpp"
#include "evogait/eval/live.hpp"
#include "evogait/space/space.hpp"

namespace evogait {

// Everything the loop runs, resolved.
struct LearnSetup {
  Task task;          // robot, gait, fitness, episode settings
  SearchSpace space;  // the gait's, in its own units, with the initial values the run starts from
  std::string optimizer;
  nlohmann::json optimizer_settings = nlohmann::json::object();  // for the unit box
  uint64_t seed = 1;
  int64_t budget = 1;     // evaluations; the run stops at the first generation boundary past it
  double time_limit = 0;  // s of wall time, an extra stop (0: none)
  int workers = 1;        // worker threads (a live run has one robot: 1)
  LiveSettings live;      // live.enabled: candidates walk one after another on one robot
};

// The loop's result.
struct LearnResult {
  Genome best_genome;  // in the gait's own units
  Evaluation best;     // its evaluation
  int64_t evaluations = 0;
  int64_t episodes = 0;
  int64_t unstable = 0;  // evaluations flagged unstable
  double wall_s = 0;
  std::vector<std::string> stop_reasons;
  std::vector<GenerationStats> log;
  nlohmann::json live;  // LiveSession::Report() of a live run; null otherwise
};

// What the loop carries from one generation to the next besides the optimizer: with the
// optimizer's State() it is the whole checkpoint a run resumes from.
struct LearnLoopState {
  bool have_best = false;
  Genome best_genome;  // gait units
  Evaluation best;     // metrics as Metrics::ToJson() carries them
  int64_t evaluations = 0, episodes = 0, unstable = 0;
  double wall_s = 0;    // accumulated over every process that worked on the run
  nlohmann::json live;  // a live run's LiveSession::State(): the simulation and its counters
  // A curriculum (Fitness::curriculum()): the best median fitness of a generation so far.
  double curriculum_median = 0;
};
// The checkpoint's "loop": the keys are the member names; missing keys read as their defaults.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(LearnLoopState, have_best, best_genome, best,
                                                evaluations, episodes, unstable, wall_s, live,
                                                curriculum_median)

// Everything worth recording about one generation, handed to LearnHooks::record after the
// optimizer has been told and before the loop goes on.
struct GenerationRecord {
  const GenerationStats& stats;
  const std::vector<Genome>& normalized;  // as the optimizer asked them (unit box)
  const std::vector<Genome>& genomes;     // the same in the gait's units
  const std::vector<Evaluation>& evaluations;
  const nlohmann::json& optimizer_state;  // Optimizer::State() after Tell(), RNG included
  const LearnLoopState& loop;             // after this generation
  // Non-empty: the run stops after this generation (recorded in the same transaction, so a
  // run killed right after it never resumes into an extra generation).
  const std::vector<std::string>& stop_reasons;
};

// Where a resumed run starts: the last complete generation's optimizer state and loop state,
// and the log so far.
struct LearnCheckpoint {
  int64_t generation = 0;          // complete generations (0: start afresh)
  nlohmann::json optimizer_state;  // null when generation == 0
  LearnLoopState loop;
  std::vector<GenerationStats> log;
};

struct LearnHooks {
  // After every generation, for the user (progress lines).
  std::function<void(const GenerationStats&)> progress;
  // After every generation, for the run store.
  std::function<void(const GenerationRecord&)> record;
  // Checked after every generation and within every episode (by the thread running it); true
  // stops the run with "Interrupted" at its last complete generation.
  std::function<bool()> interrupted;
  // Evaluates each generation instead of the loop's own thread pool (the MPI layer,
  // eval/mpi.hpp): the same results for the same (seed, generation, index), and
  // EpisodeInterrupted when `interrupted` answers true. Not for a live run.
  std::function<std::vector<Evaluation>(const std::vector<Genome>&, int64_t generation)> evaluate;
  // Continue from this checkpoint instead of starting afresh: the same genomes, fitness and
  // best as the run never interrupted, bit for bit (wall time aside; the time limit counts the
  // accumulated wall time, so where it fires is not reproducible).
  const LearnCheckpoint* resume = nullptr;
};

// Runs the loop until the budget, the time limit, a live run's simulated time or the
// optimizer's own criteria stop it.
LearnResult Learn(const LearnSetup& setup, const LearnHooks& hooks = {});

// Seconds until the first stop that can be foreseen: the evaluation budget at the current rate,
// a live run's simulated-time stop at its simulated seconds per wall second, the time limit.
// 0 when nothing is known yet.
double EstimatedSecondsLeft(const GenerationStats& stats, const LearnSetup& setup);

}  // namespace evogait
