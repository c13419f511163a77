// The learning loop of `evogait learn`: optimizer -> genomes -> evaluator -> fitness -> tell.
#include "evogait/learn.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "evogait/getup_task.hpp"
#include "evogait/registry.hpp"
#include "evogait/version.hpp"

namespace evogait {
namespace {

using Clock = std::chrono::steady_clock;

nlohmann::json ParseValue(const std::string& text) {
  try {
    nlohmann::json v = nlohmann::json::parse(text);
    if (v.is_number() || v.is_boolean() || v.is_array() || v.is_null()) return v;
  } catch (const nlohmann::json::exception&) {
  }
  return text;
}

nlohmann::json TomlToJson(const toml::node& node) {
  if (const auto* t = node.as_table()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : *t) j[std::string(k.str())] = TomlToJson(v);
    return j;
  }
  if (const auto* a = node.as_array()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : *a) j.push_back(TomlToJson(v));
    return j;
  }
  if (const auto* v = node.as_integer()) return v->get();
  if (const auto* v = node.as_floating_point()) return v->get();
  if (const auto* v = node.as_boolean()) return v->get();
  if (const auto* v = node.as_string()) return v->get();
  return nullptr;
}

void SetEpisode(EpisodeSettings& e, const std::string& key, const nlohmann::json& v,
                const std::string& where) {
  auto number = [&]() {
    if (!v.is_number()) {
      throw std::invalid_argument(
          fmt::format("{}: episode.{} must be a number, got {}", where, key, v.dump()));
    }
    return v.get<double>();
  };
  auto positive = [&]() {
    const double x = number();
    if (!(x > 0)) {
      throw std::invalid_argument(fmt::format("{}: episode.{} must be > 0, got {}", where, key, x));
    }
    return x;
  };
  if (key == "duration") {
    e.duration = positive();
  } else if (key == "control_dt") {
    e.control_dt = positive();
  } else if (key == "settle") {
    e.settle = number();
    if (e.settle < 0) {
      throw std::invalid_argument(
          fmt::format("{}: episode.settle must be >= 0, got {}", where, e.settle));
    }
  } else if (key == "stop_on_fall") {
    if (!v.is_boolean()) {
      throw std::invalid_argument(
          fmt::format("{}: episode.stop_on_fall must be true or false, got {}", where, v.dump()));
    }
    e.stop_on_fall = v.get<bool>();
  } else {
    throw std::invalid_argument(
        fmt::format("{}: unknown key 'episode.{}'; valid: episode.control_dt, episode.duration, "
                    "episode.settle, episode.stop_on_fall",
                    where, key));
  }
}

double Mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double Sd(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}

// Writes through a temporary file in the same folder and renames it into place.
void WriteAtomically(const std::filesystem::path& path, const std::string& content) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument(fmt::format("cannot write '{}'", tmp.string()));
    out << content;
    out.close();
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::invalid_argument(fmt::format("cannot write '{}'", tmp.string()));
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void LearnConfig::Set(const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(fmt::format("--set: expected key=value, got '{}'", assignment));
  }
  const std::string key = assignment.substr(0, eq);
  const nlohmann::json value = ParseValue(assignment.substr(eq + 1));
  const size_t dot = key.find('.');
  const std::string part = dot == std::string::npos ? "" : key.substr(0, dot);
  const std::string name = dot == std::string::npos ? key : key.substr(dot + 1);
  if (part == "optimizer") {
    optimizer_settings[name] = value;
  } else if (part == "gait") {
    gait_settings[name] = value;
  } else if (part == "fitness") {
    fitness_settings[name] = value;
  } else if (part == "episode") {
    SetEpisode(episode, name, value, "--set");
    if (name == "duration") episode_duration_set = true;
    if (name == "settle") episode_settle_set = true;
  } else {
    throw std::invalid_argument(fmt::format(
        "--set: key '{}' must start with optimizer., gait., fitness. or episode. (for example "
        "optimizer.sigma0=0.1)",
        key));
  }
}

void LearnConfig::LoadToml(const std::string& path) {
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(
        fmt::format("{}:{}: {}", path, e.source().begin.line, std::string(e.description())));
  }
  const nlohmann::json j = TomlToJson(table);
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& section = it.key();
    const nlohmann::json& v = it.value();
    if (!v.is_object()) {
      throw std::invalid_argument(fmt::format(
          "{}: '{}' must be a table ([learn], [optimizer], [gait], [fitness], [episode])", path,
          section));
    }
    if (section == "optimizer") {
      optimizer_settings.update(v);
    } else if (section == "gait") {
      gait_settings.update(v);
    } else if (section == "fitness") {
      fitness_settings.update(v);
    } else if (section == "episode") {
      for (auto e = v.begin(); e != v.end(); ++e) {
        SetEpisode(episode, e.key(), e.value(), path);
        if (e.key() == "duration") episode_duration_set = true;
        if (e.key() == "settle") episode_settle_set = true;
      }
    } else if (section == "learn") {
      for (auto e = v.begin(); e != v.end(); ++e) {
        const std::string& k = e.key();
        const nlohmann::json& x = e.value();
        auto str = [&]() {
          if (!x.is_string()) {
            throw std::invalid_argument(
                fmt::format("{}: learn.{} must be a string, got {}", path, k, x.dump()));
          }
          return x.get<std::string>();
        };
        auto integer = [&](int64_t min) {
          if (!x.is_number_integer() || x.get<int64_t>() < min) {
            throw std::invalid_argument(fmt::format("{}: learn.{} must be an integer >= {}, got {}",
                                                    path, k, min, x.dump()));
          }
          return x.get<int64_t>();
        };
        if (k == "robot") {
          robot = str();
        } else if (k == "model") {
          model = str();
        } else if (k == "task") {
          task = str();
        } else if (k == "gait") {
          gait = str();
        } else if (k == "optimizer") {
          optimizer = str();
        } else if (k == "fitness") {
          fitness = str();
        } else if (k == "budget") {
          budget = integer(1);
        } else if (k == "workers") {
          workers = static_cast<int>(integer(0));
        } else if (k == "seed") {
          seed = static_cast<uint64_t>(integer(0));
        } else if (k == "time_limit") {
          if (!x.is_number() || x.get<double>() < 0) {
            throw std::invalid_argument(
                fmt::format("{}: learn.time_limit must be a number >= 0, got {}", path, x.dump()));
          }
          time_limit = x.get<double>();
        } else {
          throw std::invalid_argument(fmt::format(
              "{}: unknown key 'learn.{}'; valid: budget, fitness, gait, model, optimizer, robot, "
              "seed, task, time_limit, workers",
              path, k));
        }
      }
    } else {
      throw std::invalid_argument(fmt::format(
          "{}: unknown table [{}]; valid: [learn], [optimizer], [gait], [fitness], [episode]", path,
          section));
    }
  }
}

nlohmann::json LearnConfig::ToJson() const {
  return {{"robot", robot},
          {"model", model},
          {"task", task},
          {"gait", gait},
          {"optimizer", optimizer},
          {"fitness", fitness},
          {"budget", budget},
          {"time_limit", time_limit},
          {"workers", workers},
          {"seed", seed},
          {"optimizer_settings", optimizer_settings},
          {"gait_settings", gait_settings},
          {"fitness_settings", fitness_settings},
          {"episode",
           {{"duration", episode.duration},
            {"control_dt", episode.control_dt},
            {"settle", episode.settle},
            {"stop_on_fall", episode.stop_on_fall},
            {"start_lying", FallDirectionName(episode.start_lying)}}}};
}

nlohmann::json LearnResult::Summary() const {
  return {{"best_fitness", best.fitness},
          {"best_speed_mps", best.metrics.mean_speed},
          {"fell", best.metrics.fell},
          {"stood_up", best.metrics.stood_up},
          {"time_to_stand_s", best.metrics.time_to_stand},
          {"non_foot_contact", best.metrics.non_foot_contact},
          {"evaluations", evaluations},
          {"episodes", episodes},
          {"unstable", unstable},
          {"wall_s", wall_s},
          {"stop_reason", fmt::format("{}", fmt::join(stop_reasons, ","))},
          {"robot", robot},
          {"gait", gait},
          {"optimizer", optimizer},
          {"fitness", fitness}};
}

LearnResult Learn(const LearnConfig& requested,
                  const std::function<void(const GenerationReport&)>& progress) {
  const Clock::time_point start = Clock::now();
  const LearnConfig config = WithTask(requested);
  std::vector<std::string> inferred;
  std::shared_ptr<const Robot> robot =
      config.model.empty() ? Robot::Load(config.robot) : Robot::FromModel(config.model, &inferred);
  const RobotDefaults& d = robot->defaults();
  LearnResult result;
  result.robot = robot->name();
  result.gait = !config.gait.empty() ? config.gait : !d.gait.empty() ? d.gait : "oscillator";
  result.optimizer = !config.optimizer.empty() ? config.optimizer
                     : !d.optimizer.empty()    ? d.optimizer
                                               : "cmaes";
  result.fitness = !config.fitness.empty() ? config.fitness
                   : !d.fitness.empty()    ? d.fitness
                                           : "distance-stability";
  const int64_t budget = config.budget > 0 ? config.budget : LearnConfig::kDefaultBudget;

  Task task;
  task.robot = robot;
  task.gait = MakeGait(result.gait, config.gait_settings);
  result.robot_model = robot;
  result.gait_model = task.gait;
  task.fitness = MakeFitness(result.fitness, config.fitness_settings);
  task.episode = config.episode;
  if (!config.episode_duration_set && d.episode_s > 0) task.episode.duration = d.episode_s;
  const SearchSpace space = task.gait->Space(*robot);
  for (const Parameter& p : space.parameters()) result.parameter_names.push_back(p.name);
  // Optimizers search the unit box, so that sigma0 and mutation widths mean the same on every
  // gait (issue #3: "parameters normalized to [0, 1] by their bounds").
  const SearchSpace unit = space.Normalized();
  nlohmann::json optimizer_settings = config.optimizer_settings;
  // Gaits want a small first step: seed 002 found large sigma0 led to chaotic runs and
  // crawlers, and its best runs used 0.10. Measured here: on darwin 0.1 reaches fitness 2 in a
  // median of 708 evaluations where 0.15 mostly does not within 1,000; on the quadruped 0.3
  // stalls near 0.18 m/s where 0.1 walks 0.32-0.39 m/s.
  if (result.optimizer == "cmaes" && !optimizer_settings.contains("sigma0")) {
    optimizer_settings["sigma0"] = kLearnSigma0;
  }
  std::unique_ptr<Optimizer> optimizer =
      MakeOptimizer(result.optimizer, unit, config.seed, optimizer_settings);
  Evaluator evaluator(task, config.workers, config.seed);

  result.config = config.ToJson();
  result.config["resolved"] = {{"robot", result.robot},
                               {"gait", result.gait},
                               {"optimizer", result.optimizer},
                               {"fitness", result.fitness},
                               {"budget", budget},
                               {"episode_s", task.episode.duration},
                               {"workers", evaluator.workers()},
                               {"optimizer_settings", optimizer->settings()},
                               {"fitness_settings", task.fitness->settings()},
                               {"space", space.ToJson()},
                               {"inferred", inferred},
                               {"version", kVersion}};

  bool have_best = false;
  while (true) {
    const std::vector<Genome> asked = optimizer->Ask();
    std::vector<Genome> genomes;
    genomes.reserve(asked.size());
    for (const Genome& g : asked) genomes.push_back(space.Denormalize(g));
    const std::vector<Evaluation> evals = evaluator.Evaluate(genomes, optimizer->generation());
    std::vector<double> fitness;
    fitness.reserve(evals.size());
    for (size_t i = 0; i < evals.size(); ++i) {
      fitness.push_back(evals[i].fitness);
      if (evals[i].flags.unstable) ++result.unstable;
      if (!have_best || evals[i].fitness > result.best.fitness) {
        have_best = true;
        result.best = evals[i];
        result.best_genome = genomes[i];
      }
    }
    optimizer->Tell(asked, fitness);
    result.evaluations = optimizer->evaluations();

    GenerationReport report;
    report.generation = optimizer->generation();
    report.evaluations = result.evaluations;
    report.best_fitness = result.best.fitness;
    report.best_speed = result.best.metrics.mean_speed;
    report.generation_best = *std::max_element(fitness.begin(), fitness.end());
    report.generation_mean = Mean(fitness);
    report.generation_sd = Sd(fitness);
    report.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    report.evaluations_per_s = report.wall_s > 0 ? result.evaluations / report.wall_s : 0;
    report.stats = optimizer->stats();
    result.log.push_back(report);
    if (progress) progress(report);

    std::vector<std::string> stop = optimizer->Stop();
    if (result.evaluations >= budget) stop.push_back("Budget");
    if (config.time_limit > 0 && report.wall_s >= config.time_limit) stop.push_back("TimeLimit");
    if (!stop.empty()) {
      result.stop_reasons = stop;
      break;
    }
  }
  result.episodes = evaluator.episodes_run();
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

void WriteLearnOutputs(const LearnResult& result, const LearnConfig& config,
                       const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::invalid_argument(fmt::format("--out: cannot create '{}': {}", dir, ec.message()));

  nlohmann::json genome = nlohmann::json::object();
  for (size_t i = 0; i < result.best_genome.size(); ++i) {
    genome[result.parameter_names[i]] = result.best_genome[i];
  }
  nlohmann::json best = {{"fitness", result.best.fitness},
                         {"flags", result.best.flags.ToJson()},
                         {"genome", genome},
                         {"genome_vector", result.best_genome},
                         {"metrics", result.best.metrics.ToJson()},
                         {"summary", result.Summary()},
                         {"config", result.config}};

  // One gait cycle of joint targets, as a servo script would replay them.
  const std::shared_ptr<const Robot>& robot = result.robot_model;
  if (!robot || !result.gait_model) {
    throw std::logic_error("WriteLearnOutputs: the result holds no robot or gait");
  }
  std::unique_ptr<GaitController> controller =
      result.gait_model->Controller(*robot, result.best_genome);
  const double period = controller->period() > 0 ? controller->period() : 1.0;
  const size_t n = robot->joints().size();
  std::vector<double> zeros(n, 0.0), targets(n, 0.0), accel(3, 0.0), gyro(3, 0.0);
  std::vector<uint8_t> contact(robot->feet().size(), 1);
  std::string csv = "t";
  for (const ActuatedJoint& j : robot->joints()) csv += "," + j.name;
  csv += "\n";
  for (double t = 0; t < period - 1e-12; t += config.episode.control_dt) {
    SensorReadings s;
    s.time = t;
    s.q = zeros;
    s.qdot = zeros;
    s.accel = accel;
    s.gyro = gyro;
    s.foot_contact = contact;
    controller->Targets(s, targets);
    csv += fmt::format("{:.4f}", t);
    for (size_t i = 0; i < n; ++i) {
      csv += fmt::format(",{:.6f}",
                         std::clamp(targets[i], robot->joints()[i].lo, robot->joints()[i].hi));
    }
    csv += "\n";
  }

  std::string log =
      "generation,evaluations,best_fitness,best_speed_mps,generation_best,generation_mean,"
      "generation_sd,wall_s\n";
  for (const GenerationReport& r : result.log) {
    log +=
        fmt::format("{},{},{},{},{},{},{},{:.3f}\n", r.generation, r.evaluations, r.best_fitness,
                    r.best_speed, r.generation_best, r.generation_mean, r.generation_sd, r.wall_s);
  }
  WriteAtomically(fs::path(dir) / "best.json", best.dump(2) + "\n");
  WriteAtomically(fs::path(dir) / "gait_cycle.csv", csv);
  WriteAtomically(fs::path(dir) / "generations.csv", log);
}

}  // namespace evogait
