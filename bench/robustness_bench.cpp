// `evogait bench robustness`.
//
// - The two runs: the robot's defaults with --budget and seed s (1..--seeds), one with its
//   default fitness, one with fitness `robust` (M as its default, 3) over the worlds' friction,
//   mass and gain ranges and the latency fixed ([latency, latency]).
// - The worlds: --worlds draws of friction, mass and gain from the ranges, from --world-seed
//   alone, so that both gaits (and every seed's) meet the same worlds; each world is a
//   Randomization whose ranges are that one point, with the fixed latency.
// - A gait's speed in a world is its trial speed (forward distance over the planned episode:
//   a fall stops the distance and keeps the time), under the run's own episode settings.
#include "robustness_bench.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "evogait/core/rng.hpp"
#include "evogait/core/stats.hpp"
#include "evogait/eval/learn.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/sim/episode.hpp"

namespace evogait::bench {
namespace {

struct Scored {
  double nominal = 0, median = 0, worst = 0;
  int falls = 0;
  bool nominal_fell = false;
};

Scored Score(const ResolvedRun& run, const Genome& genome,
             const std::vector<Randomization>& worlds) {
  Episode episode(run.setup.task.robot);
  EpisodeSettings settings = run.setup.task.episode;
  settings.record = false;
  auto walk = [&](const Randomization& world) {
    std::unique_ptr<GaitController> c = run.setup.task.gait->Controller(run.robot(), genome);
    Rng rng(1);  // the world's ranges are points: nothing random is left to draw
    return episode.Run(*c, settings, world, &rng);
  };
  Scored out;
  const Metrics nominal = walk({});
  out.nominal = nominal.trial_speed;
  out.nominal_fell = nominal.fell;
  std::vector<double> speeds;
  for (const Randomization& w : worlds) {
    const Metrics m = walk(w);
    speeds.push_back(m.trial_speed);
    if (m.fell) ++out.falls;
  }
  out.median = Median(speeds);
  out.worst = *std::min_element(speeds.begin(), speeds.end());
  return out;
}

nlohmann::json GaitJson(const Scored& s) {
  return {{"nominal_speed_mps", s.nominal},
          {"median_perturbed_mps", s.median},
          {"worst_perturbed_mps", s.worst},
          {"falls", s.falls},
          {"nominal_fell", s.nominal_fell}};
}

void CheckRange(const char* name, const std::array<double, 2>& r) {
  if (!(std::isfinite(r[0]) && std::isfinite(r[1]) && r[0] > 0 && r[0] <= r[1])) {
    throw std::invalid_argument(
        fmt::format("--{} must be LO,HI with 0 < LO <= HI, got {},{}", name, r[0], r[1]));
  }
}

struct Learned {
  ResolvedRun run;
  Genome genome;
  double wall_s = 0;
  int64_t evaluations = 0, episodes = 0;
};

Learned LearnOne(const RobustnessBenchOptions& o, uint64_t seed, bool robust,
                 std::ostream* progress) {
  LearnConfig c;
  c.robot = o.robot;
  c.budget = o.budget;
  c.seed = seed;
  c.workers = o.workers;
  for (const std::string& s : o.sets) c.Set(s);
  if (robust) {
    c.fitness = "robust";
    c.Set(fmt::format("fitness.friction=[{},{}]", o.friction[0], o.friction[1]));
    c.Set(fmt::format("fitness.mass=[{},{}]", o.mass[0], o.mass[1]));
    c.Set(fmt::format("fitness.gain=[{},{}]", o.gain[0], o.gain[1]));
    c.Set(fmt::format("fitness.latency=[{},{}]", o.latency, o.latency));
    for (const std::string& s : o.robust_sets) c.Set(s);
  }
  Learned out{Resolve(c), {}, 0, 0, 0};
  if (progress) {
    *progress << fmt::format("bench robustness: seed {}: learning {} ({}, {}, {} evaluations)\n",
                             seed, out.run.robot().name(), out.run.gait(), out.run.fitness(),
                             o.budget);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const LearnResult r = Learn(out.run.setup);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.genome = r.best_genome;
  out.evaluations = r.evaluations;
  out.episodes = r.episodes;
  return out;
}

}  // namespace

nlohmann::json RunRobustnessBench(const RobustnessBenchOptions& o,
                                  const std::optional<RecordedPair>& recorded,
                                  std::ostream* progress) {
  if (o.worlds < 20 || o.worlds > 10000) {
    throw std::invalid_argument(fmt::format("--worlds must be in [20, 10000], got {}", o.worlds));
  }
  if (o.seeds < 1 || o.seeds > 100) {
    throw std::invalid_argument(fmt::format("--seeds must be in [1, 100], got {}", o.seeds));
  }
  CheckBudget(o.budget, "--budget");
  CheckWorkers(o.workers, "--workers");
  CheckRange("friction", o.friction);
  CheckRange("mass", o.mass);
  CheckRange("gain", o.gain);
  if (!(o.latency >= 0 && o.latency <= 1)) {
    throw std::invalid_argument(fmt::format("--latency must be in [0, 1] s, got {}", o.latency));
  }
  // The worlds, common to both gaits and every seed.
  std::vector<Randomization> worlds;
  for (int w = 0; w < o.worlds; ++w) {
    Rng rng = Rng::Derive(o.world_seed, {static_cast<uint64_t>(w)});
    Randomization r;
    r.friction_lo = r.friction_hi = rng.Uniform(o.friction[0], o.friction[1]);
    r.mass_lo = r.mass_hi = rng.Uniform(o.mass[0], o.mass[1]);
    r.gain_lo = r.gain_hi = rng.Uniform(o.gain[0], o.gain[1]);
    r.latency_lo = r.latency_hi = o.latency;
    worlds.push_back(r);
  }

  std::vector<Scored> nominal, robust;
  nlohmann::json methods = nlohmann::json::array();
  std::string robot, gait;
  if (recorded) {
    nominal.push_back(Score(*recorded->nominal, *recorded->nominal_genome, worlds));
    robust.push_back(Score(*recorded->robust, *recorded->robust_genome, worlds));
    robot = recorded->nominal->robot().name();
    gait = recorded->nominal->gait();
  } else {
    double wall[2] = {0, 0};
    int64_t evaluations[2] = {0, 0}, episodes[2] = {0, 0};
    for (int s = 1; s <= o.seeds; ++s) {
      for (int k = 0; k < 2; ++k) {
        const Learned l = LearnOne(o, static_cast<uint64_t>(s), k == 1, progress);
        (k == 0 ? nominal : robust).push_back(Score(l.run, l.genome, worlds));
        wall[k] += l.wall_s;
        evaluations[k] += l.evaluations;
        episodes[k] += l.episodes;
        robot = l.run.robot().name();
        gait = l.run.gait();
      }
    }
    for (int k = 0; k < 2; ++k) {
      methods.push_back(
          {{"method", k == 0 ? std::string("nominal")
                      : o.robust_sets.empty()
                          ? std::string("robust (worst of M, seed 002 Algorithm 1)")
                          : fmt::format("robust ({})", fmt::join(o.robust_sets, ", "))},
           {"episodes_per_evaluation",
            evaluations[k] > 0 ? static_cast<double>(episodes[k]) / evaluations[k] : 0.0},
           {"wall_s", wall[k]}});
    }
  }
  // Over several seeds: medians of the speeds, falls summed.
  auto combine = [](const std::vector<Scored>& v) {
    Scored c;
    std::vector<double> n, m, w;
    for (const Scored& s : v) {
      n.push_back(s.nominal);
      m.push_back(s.median);
      w.push_back(s.worst);
      c.falls += s.falls;
      c.nominal_fell = c.nominal_fell || s.nominal_fell;
    }
    c.nominal = Median(n);
    c.median = Median(m);
    c.worst = Median(w);
    return c;
  };
  const Scored a = combine(nominal), b = combine(robust);
  nlohmann::json per_seed = nlohmann::json::array();
  for (size_t i = 0; i < nominal.size(); ++i) {
    per_seed.push_back({{"nominal", GaitJson(nominal[i])}, {"robust", GaitJson(robust[i])}});
  }
  return {
      {"robot", robot},
      {"gait", gait},
      {"worlds", o.worlds},
      {"world_seed", o.world_seed},
      {"ranges",
       {{"friction", o.friction}, {"mass", o.mass}, {"gain", o.gain}, {"latency_s", o.latency}}},
      {"budget", recorded ? nlohmann::json(nullptr) : nlohmann::json(o.budget)},
      {"seeds", recorded ? 0 : o.seeds},
      {"nominal", GaitJson(a)},
      {"robust", GaitJson(b)},
      {"retention", b.nominal != 0 ? b.worst / b.nominal : 0.0},
      {"nominal_retention", a.nominal != 0 ? a.worst / a.nominal : 0.0},
      {"speed_share", a.nominal != 0 ? b.nominal / a.nominal : 0.0},
      {"methods", methods},
      {"per_seed", per_seed}};
}

void PrintRobustnessBench(const nlohmann::json& r, std::ostream& out) {
  out << fmt::format(
      "{} ({}), {} worlds: friction x[{}, {}], mass x[{}, {}], gain x[{}, {}], "
      "{} ms latency\n",
      r["robot"].get<std::string>(), r["gait"].get<std::string>(), r["worlds"].get<int>(),
      r["ranges"]["friction"][0].get<double>(), r["ranges"]["friction"][1].get<double>(),
      r["ranges"]["mass"][0].get<double>(), r["ranges"]["mass"][1].get<double>(),
      r["ranges"]["gain"][0].get<double>(), r["ranges"]["gain"][1].get<double>(),
      1000 * r["ranges"]["latency_s"].get<double>());
  out << fmt::format("  {:<10} {:>10} {:>12} {:>12} {:>6}\n", "gait", "nominal", "median pert.",
                     "worst pert.", "falls");
  for (const char* k : {"nominal", "robust"}) {
    const nlohmann::json& g = r[k];
    out << fmt::format("  {:<10} {:>8.3f} m/s {:>8.3f} m/s {:>8.3f} m/s {:>6}\n", k,
                       g["nominal_speed_mps"].get<double>(),
                       g["median_perturbed_mps"].get<double>(),
                       g["worst_perturbed_mps"].get<double>(), g["falls"].get<int>());
  }
  out << fmt::format(
      "  retention (robust worst / robust nominal) {:.1f} %, nominal gait's {:.1f} %; the robust "
      "gait's nominal speed is {:.1f} % of the nominal gait's\n",
      100 * r["retention"].get<double>(), 100 * r["nominal_retention"].get<double>(),
      100 * r["speed_share"].get<double>());
  for (const nlohmann::json& m : r["methods"]) {
    out << fmt::format("  {}: {:.2f} episodes per evaluation, {:.1f} s\n",
                       m["method"].get<std::string>(), m["episodes_per_evaluation"].get<double>(),
                       m["wall_s"].get<double>());
  }
}

}  // namespace evogait::bench
