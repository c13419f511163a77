#include "evogait/run/sweep.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

#include "evogait/run/recording.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/sim/robot.hpp"

namespace evogait {
namespace {

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  size_t begin = 0;
  while (true) {
    const size_t end = text.find(sep, begin);
    out.push_back(text.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) return out;
    begin = end + 1;
  }
}

// The configuration without what does not change a run's results.
nlohmann::json Comparable(nlohmann::json j) {
  j.erase("resolved");
  j.erase("workers");
  return j;
}

}  // namespace

GridAxis ParseGridAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(
        fmt::format("--grid: expected KEY=V1,V2,... (e.g. sigma0=0.05,0.1,0.3), got '{}'", text));
  }
  GridAxis axis;
  axis.key = text.substr(0, eq);
  const std::string list = text.substr(eq + 1);
  if (list.empty()) throw std::invalid_argument(fmt::format("--grid {}: no values", text));
  const size_t dot = axis.key.find('.');
  if (dot == std::string::npos) {
    axis.set_key = "optimizer." + axis.key;
  } else {
    const std::string part = axis.key.substr(0, dot);
    if (part != "optimizer" && part != "gait" && part != "fitness" && part != "episode") {
      throw std::invalid_argument(fmt::format(
          "--grid {}: key '{}' must be an optimizer setting (sigma0) or start with optimizer., "
          "gait., fitness. or episode.",
          text, axis.key));
    }
    axis.set_key = axis.key;
  }
  axis.values = Split(list, ',');
  for (const std::string& v : axis.values) {
    if (v.empty()) throw std::invalid_argument(fmt::format("--grid {}: empty value", text));
  }
  const std::set<std::string> distinct(axis.values.begin(), axis.values.end());
  if (distinct.size() != axis.values.size()) {
    throw std::invalid_argument(fmt::format("--grid {}: a value is given twice", text));
  }
  return axis;
}

std::vector<GridAxis> ParseGrid(const std::vector<std::string>& texts) {
  std::vector<GridAxis> axes;
  std::set<std::string> keys;
  for (const std::string& t : texts) {
    GridAxis a = ParseGridAxis(t);
    if (!keys.insert(a.set_key).second) {
      throw std::invalid_argument(fmt::format("--grid: key '{}' is given twice", a.key));
    }
    axes.push_back(std::move(a));
  }
  return axes;
}

std::string GridPoint::Label() const {
  std::string s;
  for (const auto& [k, v] : settings) s += fmt::format("{}={} ", k, v);
  return s + fmt::format("seed={}", config.seed);
}

std::vector<GridPoint> ExpandGrid(const LearnConfig& base, const std::vector<GridAxis>& axes,
                                  int repeats) {
  if (repeats < 1)
    throw std::invalid_argument(fmt::format("--repeats must be >= 1, got {}", repeats));
  std::vector<GridPoint> points;
  std::vector<size_t> index(axes.size(), 0);
  while (true) {
    GridPoint p;
    p.config = base;
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string& value = axes[a].values[index[a]];
      p.settings.emplace_back(axes[a].key, value);
      try {
        p.config.Set(axes[a].set_key + "=" + value);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format("--grid {}={}: {}", axes[a].key, value, e.what()));
      }
    }
    for (int r = 0; r < repeats; ++r) {
      GridPoint q = p;
      q.repeat = r;
      q.config.seed = base.seed + static_cast<uint64_t>(r);
      points.push_back(std::move(q));
    }
    // The last axis varies fastest.
    size_t a = axes.size();
    while (a > 0 && ++index[a - 1] == axes[a - 1].values.size()) index[--a] = 0;
    if (a == 0) break;
  }
  return points;
}

void CheckGrid(const std::vector<GridPoint>& points, std::shared_ptr<const Robot> robot) {
  if (points.empty()) return;
  if (!robot) {
    // Loaded once, outside the grid's messages: the robot is not the grid's.
    const LearnConfig& c = points.front().config;
    robot = c.model.empty()
                ? Robot::Load(c.robot)
                : Robot::FromModel(c.model, nullptr, {c.mesh_paths.begin(), c.mesh_paths.end()});
  }
  for (const GridPoint& p : points) {
    if (p.repeat != 0) continue;  // the seed does not change what is valid
    try {
      Resolve(p.config, robot);
    } catch (const std::invalid_argument& e) {
      std::string where;
      for (const auto& [k, v] : p.settings)
        where += fmt::format("{}{}={}", where.empty() ? "" : " ", k, v);
      throw std::invalid_argument(where.empty() ? std::string(e.what())
                                                : fmt::format("--grid {}: {}", where, e.what()));
    }
  }
}

nlohmann::json SweepPlan::ToJson() const {
  nlohmann::json a = nlohmann::json::array();
  for (const GridAxis& x : axes) {
    a.push_back({{"key", x.key}, {"set", x.set_key}, {"values", x.values}});
  }
  return {{"axes", a}, {"repeats", repeats}, {"base", base.ToJson()}};
}

SweepPlan SweepPlan::FromJson(const nlohmann::json& j) {
  SweepPlan p;
  for (const nlohmann::json& x : j.at("axes")) {
    GridAxis a;
    a.key = x.at("key").get<std::string>();
    a.set_key = x.at("set").get<std::string>();
    a.values = x.at("values").get<std::vector<std::string>>();
    p.axes.push_back(std::move(a));
  }
  p.repeats = j.at("repeats").get<int>();
  p.base = LearnConfig::FromJson(j.at("base"));
  return p;
}

bool SameRunConfig(const nlohmann::json& recorded, const LearnConfig& config) {
  // Through LearnConfig, so that a configuration recorded by an earlier evogait compares by its
  // meaning, not its JSON text.
  return Comparable(LearnConfig::FromJson(recorded).ToJson()) == Comparable(config.ToJson());
}

std::vector<int64_t> BegunRuns(const RunStore& store, int64_t sweep_id,
                               const std::vector<GridPoint>& points) {
  std::vector<int64_t> ids(points.size(), 0);
  const nlohmann::json sweep = store.Sweep(sweep_id);
  std::vector<RunRecord> begun;
  for (const nlohmann::json& id : sweep.at("runs")) begun.push_back(store.Load(id.get<int64_t>()));
  for (size_t i = 0; i < points.size(); ++i) {
    for (auto it = begun.begin(); it != begun.end(); ++it) {
      if (SameRunConfig(it->config, points[i].config)) {
        ids[i] = it->id;
        begun.erase(it);
        break;
      }
    }
  }
  return ids;
}

std::optional<SweepRun> PrepareSweepRun(RunStore& store, int64_t sweep_id,
                                        const std::vector<GridPoint>& points, size_t i,
                                        int64_t run_id, const std::string& name,
                                        const std::function<void(const std::string&)>& say) {
  const size_t n = points.size();
  const std::string label = points[i].Label();
  SweepRun r;
  r.index = i;
  r.recording.store = &store;
  r.recording.run_id = run_id;
  if (run_id != 0) {
    const RunRecord stored = store.Load(run_id);
    if (stored.status == "finished") {
      say(fmt::format("sweep {}: run {}/{} ({}) is run {}, finished", sweep_id, i + 1, n, label,
                      run_id));
      return std::nullopt;
    }
    r.checkpoint = CheckpointOf(store, run_id);
    r.resuming = true;
    // The point's configuration (the sweep's worker count) on the robot the run recorded.
    r.run = Resolve(points[i].config,
                    RobotFromTexts(stored.robot, stored.model_text, stored.toml_text));
    say(fmt::format("sweep {}: run {}/{} ({}): resuming run {} after generation {}", sweep_id,
                    i + 1, n, label, run_id, r.checkpoint.generation));
  } else {
    say(fmt::format("sweep {}: run {}/{} ({})", sweep_id, i + 1, n, label));
    r.recording.name = name + " " + label;
    r.recording.sweep_id = sweep_id;
    r.run = Resolve(points[i].config);
  }
  return r;
}

SweepOutcome RunSweep(RunStore& store, int64_t sweep_id, const std::vector<GridPoint>& points,
                      const std::string& name, const SweepLearner& learn,
                      const std::function<void(const std::string&)>& say) {
  SweepOutcome out;
  // The runs already begun, matched to their points by configuration.
  out.run_ids = BegunRuns(store, sweep_id, points);
  const size_t n = points.size();
  for (size_t i = 0; i < n; ++i) {
    std::optional<SweepRun> prepared =
        PrepareSweepRun(store, sweep_id, points, i, out.run_ids[i], name, say);
    if (!prepared) continue;
    Recording& rec = prepared->recording;
    const ResolvedRun& run = prepared->run;
    const LearnCheckpoint& checkpoint = prepared->checkpoint;
    const bool resuming = prepared->resuming;
    const RunRecord done = learn(run, rec, resuming ? &checkpoint : nullptr);
    out.run_ids[i] = done.id;
    say(fmt::format("sweep {}: run {} best fitness {:.4f} after {} evaluations", sweep_id, done.id,
                    done.best_fitness, done.evaluations));
    if (done.stop_reason == "Interrupted") {
      out.interrupted = true;
      break;
    }
  }
  return out;
}

}  // namespace evogait
