#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evogait/eval/learn.hpp"
#include "evogait/run/config.hpp"
#include "evogait/run/recording.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/store/store.hpp"

namespace evogait {

class Robot;

// A sweep (seed 002's sweep.py over sigma0, lambda and mu): a grid of settings, each
// point run `repeats` times with seeds base, base + 1, ..., every run a normal recorded run that
// carries the sweep's id.

// One --grid KEY=V1,V2,...: a key without a dot is an optimizer setting (sigma0, lambda, mu are
// CMA-ES's), with a dot it is any --set key (gait.x, fitness.x, episode.x, optimizer.x).
struct GridAxis {
  std::string key;                  // as given: "sigma0", "gait.amplitude"
  std::string set_key;              // as LearnConfig::Set takes it: "optimizer.sigma0"
  std::vector<std::string> values;  // as given, in order
};

// Parses one --grid argument. Throws std::invalid_argument naming the argument: no '=', no
// key, an empty list or an empty value, a part other than optimizer, gait, fitness, episode.
GridAxis ParseGridAxis(const std::string& text);
// Parses every --grid argument; a key given twice is refused.
std::vector<GridAxis> ParseGrid(const std::vector<std::string>& texts);

// One run of a sweep: its grid values (axis order), its repeat and the whole configuration.
struct GridPoint {
  std::vector<std::pair<std::string, std::string>> settings;  // (key as given, value)
  int repeat = 0;
  LearnConfig config;  // the base with the values set and seed = base seed + repeat
  // "sigma0=0.05 lambda=25 mu=1 seed=3"
  std::string Label() const;
};

// The cartesian product, the first axis varying slowest (as seed 002's tables are ordered),
// each point `repeats` times in a row. Throws for repeats < 1 or a value LearnConfig::Set
// refuses, naming the grid value.
std::vector<GridPoint> ExpandGrid(const LearnConfig& base, const std::vector<GridAxis>& axes,
                                  int repeats);

// Resolves every point as `evogait learn` would (gait, fitness, optimizer made with their
// settings) so that an unknown key or a bad value is refused before anything runs or is
// written: "--grid sigma0=-1: cmaes: setting 'sigma0' must be > 0, got -1". `robot`: the base's
// robot, loaded once (null: loaded from the configuration).
void CheckGrid(const std::vector<GridPoint>& points, std::shared_ptr<const Robot> robot = nullptr);

// What a sweep records as its grid (RunStore::BeginSweep), and the way back for --resume.
struct SweepPlan {
  std::vector<GridAxis> axes;
  int repeats = 1;
  LearnConfig base;

  nlohmann::json ToJson() const;
  static SweepPlan FromJson(const nlohmann::json& j);
};

// Whether a recorded run's configuration is this point's (worker count aside: results do not
// depend on it), so that --resume finds the runs already begun.
bool SameRunConfig(const nlohmann::json& recorded, const LearnConfig& config);

struct SweepOutcome {
  std::vector<int64_t> run_ids;  // by point; 0: not begun
  bool interrupted = false;      // a run stopped with "Interrupted": the sweep stopped there
};

// How a sweep learns each of its runs: LearnRecorded (recording.hpp), or the same with progress
// lines and Ctrl-C.
using SweepLearner = std::function<RunRecord(const ResolvedRun& run, Recording& recording,
                                             const LearnCheckpoint* resume)>;

// The runs of sweep `sweep_id` already begun, matched to `points` by configuration (0: none).
std::vector<int64_t> BegunRuns(const RunStore& store, int64_t sweep_id,
                               const std::vector<GridPoint>& points);

// Point `index` of a sweep made ready to learn: resolved (on the robot it recorded when it was
// begun), with its checkpoint when it resumes. None for a run already finished. `say` receives
// the line that announces it.
struct SweepRun {
  size_t index = 0;
  ResolvedRun run;
  Recording recording;  // the store, the run id (0: new) or the new run's name and sweep
  LearnCheckpoint checkpoint;
  bool resuming = false;
};
std::optional<SweepRun> PrepareSweepRun(RunStore& store, int64_t sweep_id,
                                        const std::vector<GridPoint>& points, size_t index,
                                        int64_t run_id, const std::string& name,
                                        const std::function<void(const std::string&)>& say);

// Runs the points of sweep `sweep_id` one after another, each a recorded run of `store` named
// `name` plus its label. Points whose runs were begun before (matched by configuration) are
// kept when finished and continued from their last complete generation otherwise. `say`
// receives one line per run.
SweepOutcome RunSweep(RunStore& store, int64_t sweep_id, const std::vector<GridPoint>& points,
                      const std::string& name, const SweepLearner& learn,
                      const std::function<void(const std::string&)>& say);

}  // namespace evogait
