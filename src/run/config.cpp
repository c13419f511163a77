// A run's configuration: --set, the TOML file, the JSON recorded with a run.
#include "evogait/run/config.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "evogait/core/json.hpp"
#include "evogait/core/suggest.hpp"

namespace evogait {
namespace {

nlohmann::json ParseValue(const std::string& text) {
  try {
    nlohmann::json v = nlohmann::json::parse(text);
    if (v.is_number() || v.is_boolean() || v.is_array() || v.is_null()) return v;
  } catch (const nlohmann::json::exception&) {
  }
  return text;
}

// TOML as JSON, through toml++'s own JSON formatter.
nlohmann::json TomlToJson(const toml::table& table, const std::string& path) {
  std::ostringstream text;
  text << toml::json_formatter{table};
  try {
    return nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(fmt::format("{}: a value JSON cannot hold: {}", path, e.what()));
  }
}

const std::vector<std::string> kEpisodeKeys = {
    "episode.control_dt",   "episode.duration", "episode.interpolate", "episode.latency",
    "episode.max_duration", "episode.quantize", "episode.ramp",        "episode.settle",
    "episode.stop_on_fall", "episode.updates"};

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
  } else if (key == "ramp") {
    e.ramp = number();
    if (!(e.ramp >= 0 && e.ramp <= 60)) {
      throw std::invalid_argument(
          fmt::format("{}: episode.ramp must be in [0, 60] s, got {}", where, e.ramp));
    }
  } else if (key == "stop_on_fall" || key == "quantize" || key == "interpolate") {
    if (!v.is_boolean()) {
      throw std::invalid_argument(
          fmt::format("{}: episode.{} must be true or false, got {}", where, key, v.dump()));
    }
    (key == "quantize"      ? e.quantize
     : key == "interpolate" ? e.interpolate
                            : e.stop_on_fall) = v.get<bool>();
  } else if (key == "latency") {
    e.latency = number();
    if (!(e.latency >= 0 && e.latency <= 1)) {
      throw std::invalid_argument(
          fmt::format("{}: episode.latency must be in [0, 1] s, got {}", where, e.latency));
    }
  } else if (key == "updates") {
    if (!v.is_string() || (v != "parallel" && v != "sequential")) {
      throw std::invalid_argument(fmt::format(
          "{}: episode.updates must be \"parallel\" or \"sequential\", got {}", where, v.dump()));
    }
    e.sequential = v == "sequential";
  } else {
    throw std::invalid_argument(fmt::format("{}: unknown key 'episode.{}'; valid: {}{}", where, key,
                                            fmt::join(kEpisodeKeys, ", "),
                                            DidYouMean("episode." + key, kEpisodeKeys)));
  }
}

double MaxEpisode(const nlohmann::json& v, const std::string& where) {
  if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>())) {
    throw std::invalid_argument(fmt::format(
        "{}: episode.max_duration must be a number of seconds > 0, got {}", where, v.dump()));
  }
  return v.get<double>();
}

}  // namespace

void CheckBudget(int64_t budget, const std::string& what) {
  if (budget < 1) throw std::invalid_argument(fmt::format("{} must be >= 1, got {}", what, budget));
}

int MaxWorkers() { return 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void CheckWorkers(int64_t workers, const std::string& what) {
  if (workers < 0) {
    throw std::invalid_argument(fmt::format("{} must be >= 0, got {}", what, workers));
  }
  if (workers > MaxWorkers()) {
    throw std::invalid_argument(
        fmt::format("{} must be <= {} (4 per core; this machine has {}), got {}", what,
                    MaxWorkers(), MaxWorkers() / 4, workers));
  }
}

void CheckTimeLimit(double seconds, const std::string& what) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) {
    throw std::invalid_argument(
        fmt::format("{} must be a number of seconds >= 0 (0: none), got {}", what, seconds));
  }
}

void LearnConfig::Set(const std::string& assignment) {
  if (const size_t bad = FirstNonUtf8(assignment); bad != std::string::npos) {
    throw std::invalid_argument(
        fmt::format("--set: the setting is not UTF-8 text (byte 0x{:02x} at position {})",
                    static_cast<unsigned char>(assignment[bad]), bad + 1));
  }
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
  } else if (part == "episode" && name == "max_duration") {
    max_episode = MaxEpisode(value, "--set");
  } else if (part == "episode") {
    SetEpisode(episode, name, value, "--set");
    if (name == "duration") episode_duration_set = true;
    if (name == "settle") episode_settle_set = true;
  } else {
    const std::string meant =
        dot == std::string::npos ? "" : Nearest(part, {"optimizer", "gait", "fitness", "episode"});
    throw std::invalid_argument(fmt::format(
        "--set: key '{}' must start with optimizer., gait., fitness. or episode. (for example "
        "optimizer.sigma0=0.1){}",
        key, meant.empty() ? "" : fmt::format("; did you mean '{}.{}'?", meant, name)));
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
  const nlohmann::json j = TomlToJson(table, path);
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
        if (e.key() == "max_duration") {
          max_episode = MaxEpisode(e.value(), path);
          continue;
        }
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
          if (!x.is_number() || !(x.get<double>() >= 0) || !std::isfinite(x.get<double>())) {
            throw std::invalid_argument(
                fmt::format("{}: learn.time_limit must be a number >= 0, got {}", path, x.dump()));
          }
          time_limit = x.get<double>();
        } else {
          throw std::invalid_argument(fmt::format(
              "{}: unknown key 'learn.{}'; valid: budget, fitness, gait, model, optimizer, robot, "
              "seed, task, time_limit, workers{}",
              path, k,
              DidYouMean(k, {"budget", "fitness", "gait", "model", "optimizer", "robot", "seed",
                             "task", "time_limit", "workers"})));
        }
      }
    } else {
      throw std::invalid_argument(fmt::format(
          "{}: unknown table [{}]; valid: [learn], [optimizer], [gait], [fitness], [episode]{}",
          path, section,
          DidYouMean(section, {"learn", "optimizer", "gait", "fitness", "episode"})));
    }
  }
}

nlohmann::json LearnConfig::ToJson() const {
  nlohmann::json j = {{"robot", robot},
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
                        {"start_lying", FallDirectionName(episode.start_lying)}}},
                      {"episode_duration_set", episode_duration_set},
                      {"episode_settle_set", episode_settle_set},
                      {"initial_genome", initial_genome},
                      {"initial_names", initial_names},
                      {"init_from", init_from},
                      {"reference_from", reference_from},
                      {"reference_names", reference_names}};
  if (live.enabled) j["live"] = live;
  if (!standing_pose.empty()) j["standing_pose"] = standing_pose;
  if (!mesh_paths.empty()) j["mesh_paths"] = mesh_paths;
  if (max_episode != kDefaultMaxEpisode) j["max_episode"] = max_episode;
  // Recorded only when set, so that the records of runs without it stay as they were.
  if (episode.ramp > 0) j["episode"]["ramp"] = episode.ramp;
  // A duration not given is the robot's, which the run's "resolved" block records as
  // episode_s: one value for the one idea.
  if (!episode_duration_set) j["episode"].erase("duration");
  // So are a settle not given, a stop on falls that was not turned off and a start standing:
  // a task may change them (a get-up starts lying, does not stop on falls, settles 1 s), and
  // "resolved" records what ran.
  if (!episode_settle_set) j["episode"].erase("settle");
  if (episode.stop_on_fall) j["episode"].erase("stop_on_fall");
  if (episode.start_lying == FallDirection::kNone) j["episode"].erase("start_lying");
  if (episode.quantize) j["episode"]["quantize"] = true;
  if (episode.latency > 0) j["episode"]["latency"] = episode.latency;
  if (episode.sequential) j["episode"]["updates"] = "sequential";
  if (episode.interpolate) j["episode"]["interpolate"] = true;
  return j;
}

LearnConfig LearnConfig::FromJson(const nlohmann::json& j) {
  LearnConfig c;
  c.robot = j.at("robot").get<std::string>();
  c.model = j.at("model").get<std::string>();
  c.gait = j.at("gait").get<std::string>();
  c.optimizer = j.at("optimizer").get<std::string>();
  c.fitness = j.at("fitness").get<std::string>();
  c.budget = j.at("budget").get<int64_t>();
  c.time_limit = j.at("time_limit").get<double>();
  c.workers = j.at("workers").get<int>();
  c.seed = j.at("seed").get<uint64_t>();
  c.optimizer_settings = j.at("optimizer_settings");
  c.gait_settings = j.at("gait_settings");
  c.fitness_settings = j.at("fitness_settings");
  const nlohmann::json& e = j.at("episode");
  // Absent: not given, the robot's own (the run's "resolved" block holds the one it ran).
  c.episode.duration = e.value("duration", EpisodeSettings{}.duration);
  c.episode.control_dt = e.at("control_dt").get<double>();
  c.episode.settle = e.value("settle", EpisodeSettings{}.settle);
  c.episode.stop_on_fall = e.value("stop_on_fall", true);
  c.episode.ramp = e.value("ramp", 0.0);
  c.episode.quantize = e.value("quantize", false);
  c.episode.latency = e.value("latency", 0.0);
  c.episode.sequential = e.value("updates", std::string("parallel")) == "sequential";
  c.episode.interpolate = e.value("interpolate", false);
  c.episode.start_lying =
      ParseFallDirection(e.value("start_lying", std::string("none")), "episode.start_lying");
  c.task = j.value("task", std::string("walk"));
  c.episode_duration_set = j.value("episode_duration_set", false);
  c.episode_settle_set = j.value("episode_settle_set", false);
  c.initial_genome = j.value("initial_genome", Genome{});
  c.initial_names = j.value("initial_names", std::vector<std::string>{});
  c.init_from = j.value("init_from", int64_t{0});
  c.reference_from = j.value("reference_from", int64_t{0});
  c.reference_names = j.value("reference_names", std::vector<std::string>{});
  if (j.contains("live")) c.live = j.at("live").get<LiveSettings>();
  c.standing_pose = j.value("standing_pose", std::vector<double>{});
  c.mesh_paths = j.value("mesh_paths", std::vector<std::string>{});
  c.max_episode = j.value("max_episode", kDefaultMaxEpisode);
  return c;
}

}  // namespace evogait
