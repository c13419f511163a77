// `evogait bench robustness`.
//
// - The runs: the robot's defaults with --budget and seed s (1..--seeds), one with its default
//   fitness, learned once, and one per method with fitness `robust` (M as its default, 3) over
//   the worlds' friction, mass and gain ranges and the latency fixed ([latency, latency]), the
//   method's settings on top; a refinement (seed 002 4.2) learns a nominal phase first and
//   refines its best.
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
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "evogait/core/rng.hpp"
#include "evogait/core/stats.hpp"
#include "evogait/eval/learn.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/run/recording.hpp"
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
  int64_t run_id = 0;  // recorded (options.record_db), 0: not
};

// A robust run to compare: settings for it, and seed 002 4.2's refinement: a nominal phase of
// `refine` evaluations first, then Algorithm 1 from that phase's best for the rest of the
// budget (0: Algorithm 1 from the gait's own start).
struct Method {
  std::vector<std::string> sets;
  int64_t refine = 0;
  std::string label;
};

constexpr const char* kMethodForm =
    "--method must be key=value settings separated by spaces (and refine=N), or none";

// "none" is Algorithm 1 as it is, anything else key=value words; refine=N is the bench's own.
Method ParseMethod(const std::string& text, const RobustnessBenchOptions& o) {
  Method m;
  std::vector<std::string> words;
  std::istringstream in(text);
  for (std::string w; in >> w;) words.push_back(w);
  if (words.empty()) throw std::invalid_argument(fmt::format("{}, got an empty one", kMethodForm));
  if (words.size() != 1 || words[0] != "none") {
    for (const std::string& w : words) {
      if (w.find('=') == std::string::npos) {
        throw std::invalid_argument(fmt::format("{}, got '{}'", kMethodForm, text));
      }
      if (w.rfind("refine=", 0) == 0) {
        const std::string n = w.substr(std::strlen("refine="));
        char* end = nullptr;
        const long long v = std::strtoll(n.c_str(), &end, 10);
        if (n.empty() || *end != '\0' || v <= 0 || v >= o.budget) {
          throw std::invalid_argument(fmt::format(
              "--method: refine must be a number of evaluations in [1, {}) (--budget {}), got "
              "'{}'",
              o.budget, o.budget, n));
        }
        m.refine = v;
      } else {
        m.sets.push_back(w);
      }
    }
  }
  std::vector<std::string> all = o.robust_sets;
  if (m.refine > 0) all.push_back(fmt::format("refine={}", m.refine));
  all.insert(all.end(), m.sets.begin(), m.sets.end());
  m.label = all.empty() ? std::string("robust (worst of M, seed 002 Algorithm 1)")
                        : fmt::format("robust ({})", fmt::join(all, ", "));
  return m;
}

// The learn run of one seed: nominal (method == nullptr) or robust with the method's settings.
LearnConfig ConfigOf(const RobustnessBenchOptions& o, uint64_t seed, const Method* method) {
  LearnConfig c;
  c.robot = o.robot;
  c.budget = o.budget;
  c.seed = seed;
  c.workers = o.workers;
  for (const std::string& s : o.sets) c.Set(s);
  if (method) {
    c.fitness = "robust";
    c.Set(fmt::format("fitness.friction=[{},{}]", o.friction[0], o.friction[1]));
    c.Set(fmt::format("fitness.mass=[{},{}]", o.mass[0], o.mass[1]));
    c.Set(fmt::format("fitness.gain=[{},{}]", o.gain[0], o.gain[1]));
    c.Set(fmt::format("fitness.latency=[{},{}]", o.latency, o.latency));
    for (const std::string& s : o.robust_sets) c.Set(s);
    for (const std::string& s : method->sets) c.Set(s);
  }
  return c;
}

// `what` follows the fitness's name in the progress line; `name` is the recorded run's.
Learned LearnConfigured(const LearnConfig& c, const std::string& what, const std::string& name,
                        const RobustnessBenchOptions& o, std::ostream* progress) {
  Learned out{Resolve(c), {}, 0, 0, 0, 0};
  if (progress) {
    *progress << fmt::format("bench robustness: seed {}: learning {} ({}, {}{}, {} evaluations)\n",
                             c.seed, out.run.robot().name(), out.run.gait(), out.run.fitness(),
                             what, c.budget);
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (o.record_db.empty()) {
    const LearnResult r = Learn(out.run.setup);
    out.genome = r.best_genome;
    out.evaluations = r.evaluations;
    out.episodes = r.episodes;
  } else {
    Recording recording;
    recording.create_db = o.record_db;
    recording.name = fmt::format("robustness: {}, seed {}", name, c.seed);
    const RunRecord r = LearnRecorded(out.run, recording);
    out.genome = r.best->genome;
    out.evaluations = r.evaluations;
    out.episodes = r.episodes;
    out.run_id = r.id;
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

// The nominal phases learned so far, by (seed, evaluations): methods refining after the same
// nominal phase share it, as every method shares the nominal run.
using NominalPhases = std::map<std::pair<uint64_t, int64_t>, Learned>;

Learned LearnOne(const RobustnessBenchOptions& o, uint64_t seed, const Method* method,
                 NominalPhases* phases, std::ostream* progress) {
  LearnConfig c = ConfigOf(o, seed, method);
  if (!method) return LearnConfigured(c, "", "nominal", o, progress);
  const std::string sets =
      method->sets.empty() ? "" : fmt::format(" {}", fmt::join(method->sets, " "));
  if (method->refine == 0) return LearnConfigured(c, sets, method->label, o, progress);
  // Seed 002 4.2: the robust phase refines the nominal phase's best (as learn --init-from).
  auto phase = phases->find({seed, method->refine});
  if (phase == phases->end()) {
    LearnConfig first = ConfigOf(o, seed, nullptr);
    first.budget = method->refine;
    phase = phases
                ->emplace(std::make_pair(seed, method->refine),
                          LearnConfigured(first, ", the nominal phase of refine",
                                          fmt::format("nominal phase of refine={}", method->refine),
                                          o, progress))
                .first;
  }
  const Learned& nominal = phase->second;
  c.budget = o.budget - nominal.evaluations;
  c.initial_genome = nominal.genome;
  for (const Parameter& p : nominal.run.setup.space.parameters()) c.initial_names.push_back(p.name);
  c.init_from = nominal.run_id;
  Learned out =
      LearnConfigured(c, sets + ", refining the nominal phase's best", method->label, o, progress);
  out.wall_s += nominal.wall_s;
  out.evaluations += nominal.evaluations;
  out.episodes += nominal.episodes;
  return out;
}

// Over several seeds: medians of the speeds, falls summed.
Scored Combine(const std::vector<Scored>& v) {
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
}

double Ratio(double a, double b) { return b != 0 ? a / b : 0.0; }

// A method's runs over the seeds: what it cost and how its gaits scored.
struct MethodRuns {
  std::string label;
  std::vector<Scored> scored;
  double wall_s = 0;
  int64_t evaluations = 0, episodes = 0;
  std::vector<int64_t> run_ids;  // recorded, one a seed
};

nlohmann::json MethodJson(const MethodRuns& m, const Scored* nominal) {
  nlohmann::json j = {{"method", m.label},
                      {"episodes_per_evaluation",
                       m.evaluations > 0 ? static_cast<double>(m.episodes) / m.evaluations : 0.0},
                      {"evaluations", m.evaluations},
                      {"wall_s", m.wall_s}};
  if (!m.run_ids.empty()) j["run_ids"] = m.run_ids;
  if (!m.scored.empty()) {
    const Scored c = Combine(m.scored);
    j["scores"] = GaitJson(c);
    j["retention"] = Ratio(c.worst, c.nominal);
    if (nominal) j["speed_share"] = Ratio(c.nominal, nominal->nominal);
    nlohmann::json seeds = nlohmann::json::array();
    for (const Scored& s : m.scored) seeds.push_back(GaitJson(s));
    j["per_seed"] = seeds;
  }
  return j;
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
  if (recorded && !o.record_db.empty()) {
    throw std::invalid_argument(
        "--record records the runs the bench learns: not with --robust-run");
  }
  if (recorded && !o.methods.empty()) {
    throw std::invalid_argument("--method evolves gaits: it does not go with --robust-run");
  }
  std::vector<Method> method_specs;
  for (const std::string& m : o.methods.empty() ? std::vector<std::string>{"none"} : o.methods) {
    method_specs.push_back(ParseMethod(m, o));
  }
  if (!recorded) {
    // Every run's settings resolve before the first one learns for minutes.
    Resolve(ConfigOf(o, 1, nullptr));
    for (const Method& m : method_specs) Resolve(ConfigOf(o, 1, &m));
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

  MethodRuns nominal{"nominal", {}, 0, 0, 0, {}};
  std::vector<MethodRuns> methods;
  for (const Method& m : method_specs) methods.push_back({m.label, {}, 0, 0, 0, {}});
  std::string robot, gait;
  if (recorded) {
    nominal.scored.push_back(Score(*recorded->nominal, *recorded->nominal_genome, worlds));
    methods[0].scored.push_back(Score(*recorded->robust, *recorded->robust_genome, worlds));
    robot = recorded->nominal->robot().name();
    gait = recorded->nominal->gait();
  } else {
    NominalPhases phases;
    for (int s = 1; s <= o.seeds; ++s) {
      for (size_t k = 0; k <= methods.size(); ++k) {
        MethodRuns& runs = k == 0 ? nominal : methods[k - 1];
        const Learned l = LearnOne(o, static_cast<uint64_t>(s),
                                   k == 0 ? nullptr : &method_specs[k - 1], &phases, progress);
        runs.scored.push_back(Score(l.run, l.genome, worlds));
        runs.wall_s += l.wall_s;
        runs.evaluations += l.evaluations;
        runs.episodes += l.episodes;
        if (l.run_id > 0) runs.run_ids.push_back(l.run_id);
        robot = l.run.robot().name();
        gait = l.run.gait();
      }
    }
  }
  // The first method's row is the result's "robust"; two recorded runs have no rows to show.
  const Scored a = Combine(nominal.scored);
  const nlohmann::json nominal_row = MethodJson(nominal, nullptr);
  const nlohmann::json first = MethodJson(methods[0], &a);
  nlohmann::json per_seed = nlohmann::json::array();
  for (size_t i = 0; i < nominal.scored.size(); ++i) {
    per_seed.push_back(
        {{"nominal", GaitJson(nominal.scored[i])}, {"robust", GaitJson(methods[0].scored[i])}});
  }
  nlohmann::json rows = nlohmann::json::array();
  if (!recorded) {
    rows.push_back(nominal_row);
    rows.push_back(first);
    for (size_t k = 1; k < methods.size(); ++k) rows.push_back(MethodJson(methods[k], &a));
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
      {"nominal", nominal_row["scores"]},
      {"robust", first["scores"]},
      {"retention", first["retention"]},
      {"nominal_retention", nominal_row["retention"]},
      {"speed_share", first["speed_share"]},
      {"methods", rows},
      {"per_seed", per_seed}};
}

void PrintRobustnessBench(const nlohmann::json& r, std::ostream& out) {
  out << fmt::format(
      "{} ({}), {} worlds: friction x[{}, {}], mass x[{}, {}], gain x[{}, {}], "
      "{} ms latency{}\n",
      r["robot"].get<std::string>(), r["gait"].get<std::string>(), r["worlds"].get<int>(),
      r["ranges"]["friction"][0].get<double>(), r["ranges"]["friction"][1].get<double>(),
      r["ranges"]["mass"][0].get<double>(), r["ranges"]["mass"][1].get<double>(),
      r["ranges"]["gain"][0].get<double>(), r["ranges"]["gain"][1].get<double>(),
      1000 * r["ranges"]["latency_s"].get<double>(),
      r["seeds"].get<int>() > 1
          ? fmt::format("; medians of {} seeds, falls summed", r["seeds"].get<int>())
          : "");
  out << fmt::format("  {:>9} {:>8} {:>8} {:>6} {:>9} {:>7} {:>8} {:>8}  {}\n", "nominal", "median",
                     "worst", "falls", "retention", "share", "ep/eval", "wall", "gait");
  auto row = [&](const nlohmann::json& g, const std::string& retention, const std::string& share,
                 const std::string& price, const std::string& label) {
    out << fmt::format("  {:>9.3f} {:>8.3f} {:>8.3f} {:>6} {:>9} {:>7} {}  {}\n",
                       g["nominal_speed_mps"].get<double>(),
                       g["median_perturbed_mps"].get<double>(),
                       g["worst_perturbed_mps"].get<double>(), g["falls"].get<int>(), retention,
                       share, price, label);
  };
  auto percent = [](const nlohmann::json& v) {
    return v.is_number() ? fmt::format("{:.1f} %", 100 * v.get<double>()) : std::string();
  };
  if (r["methods"].empty()) {  // two recorded runs: no price
    const std::string none = fmt::format("{:>8} {:>8}", "", "");
    row(r["nominal"], percent(r["nominal_retention"]), "", none, "nominal");
    row(r["robust"], percent(r["retention"]), percent(r["speed_share"]), none, "robust");
  } else {
    for (const nlohmann::json& m : r["methods"]) {
      row(m["scores"], percent(m["retention"]), percent(m.value("speed_share", nlohmann::json())),
          fmt::format("{:>8.2f} {:>6.0f} s", m["episodes_per_evaluation"].get<double>(),
                      m["wall_s"].get<double>()),
          m["method"].get<std::string>());
    }
  }
  out << "  speeds in m/s; retention: worst / own nominal; share: nominal speed / the nominal "
         "gait's\n";
  for (const nlohmann::json& m : r["methods"]) {
    if (m.contains("run_ids")) {
      out << fmt::format("  recorded: {} runs {}\n", m["method"].get<std::string>(),
                         fmt::join(m["run_ids"].get<std::vector<int64_t>>(), ", "));
    }
  }
}

}  // namespace evogait::bench
