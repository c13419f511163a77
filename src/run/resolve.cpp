#include "evogait/run/resolve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "evogait/core/version.hpp"
#include "evogait/eval/stand.hpp"
#include "evogait/fitness/fitness.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/optim/registry.hpp"
#include "evogait/run/task.hpp"
#include "evogait/sim/falls.hpp"

namespace evogait {
namespace {

std::vector<std::string> ParameterNames(const SearchSpace& space) {
  std::vector<std::string> names;
  for (const Parameter& p : space.parameters()) names.push_back(p.name);
  return names;
}

// --init-from and --reference-from bring genomes of a recorded run: they fit this run only when
// its gait on its robot has the same parameters in the same order.
void CheckRecordedParameters(const std::string& option, int64_t run, const std::string& genomes,
                             const std::vector<std::string>& recorded, const SearchSpace& space,
                             const std::string& gait, const Robot& robot) {
  const std::vector<std::string> names = ParameterNames(space);
  if (names == recorded) return;
  throw std::invalid_argument(fmt::format(
      "{}: run {}'s {} parameters ({}), this run's gait '{}' on '{}' has ({})", option, run,
      genomes, fmt::join(recorded, ", "), gait, robot.name(), fmt::join(names, ", ")));
}

// "cmaes, ga or directed-ga": the optimizers whose traits pass `has`.
template <typename Has>
std::string OptimizersThat(Has has) {
  std::vector<std::string> names;
  for (const OptimizerInfo& info : Optimizers()) {
    if (has(info.traits)) names.push_back(info.name);
  }
  if (names.size() < 2) return names.empty() ? "" : names[0];
  const std::string last = names.back();
  names.pop_back();
  return fmt::format("{} or {}", fmt::join(names, ", "), last);
}

// Settings a run leaves unset take the optimizer's defaults for it.
void AddDefaults(nlohmann::json& settings, const nlohmann::json& defaults) {
  for (const auto& [key, value] : defaults.items()) {
    if (!settings.contains(key)) settings[key] = value;
  }
}

std::shared_ptr<const Robot> LoadRobot(const LearnConfig& config,
                                       std::vector<std::string>* inferred) {
  return config.model.empty()
             ? Robot::Load(config.robot)
             : Robot::FromModel(config.model, inferred,
                                {config.mesh_paths.begin(), config.mesh_paths.end()});
}

// A bare model that stands in nothing but qpos0: the standing-pose search, its pose recorded
// in the run's configuration. A model from which no pose stays up is refused before learning.
// Episode times the simulation can run: durations under the ceiling, a control step no shorter
// than the model's physics step and no longer than the episode.
void CheckEpisode(const EpisodeSettings& e, double max_episode, const Robot& robot) {
  for (const auto& [key, value] :
       {std::pair{"duration", e.duration}, std::pair{"settle", e.settle}}) {
    if (value > max_episode) {
      throw std::invalid_argument(fmt::format(
          "episode.{} = {} s is over episode.max_duration = {} s of simulated time; set "
          "episode.max_duration to run longer episodes deliberately",
          key, value, max_episode));
    }
  }
  CheckEpisodeSettings(e, robot);
  const double h = robot.timestep();
  if (e.control_dt < h) {
    throw std::invalid_argument(
        fmt::format("episode.control_dt = {} s is shorter than the model's physics step ({} s)",
                    e.control_dt, h));
  }
  if (e.control_dt > e.duration) {
    throw std::invalid_argument(fmt::format(
        "episode.control_dt = {} s is longer than the episode (episode.duration = {} s)",
        e.control_dt, e.duration));
  }
}

std::shared_ptr<const Robot> FindStanding(const std::shared_ptr<const Robot>& robot,
                                          const LearnConfig& config, ResolvedRun& run) {
  StandSettings settings;
  settings.workers =
      config.workers > 0
          ? config.workers
          : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
  const StandResult found = FindStandingPose(robot, settings, config.seed);
  if (found.time_up < settings.hold_s) {
    throw std::invalid_argument(fmt::format(
        "{}: no standing pose: the best of {} poses stayed up {:.2f} s of {} s (try `evogait "
        "stand --model {} --budget 2000`, or give the model a keyframe 'home')",
        config.model, found.evaluations, found.time_up, settings.hold_s, config.model));
  }
  run.inferred.push_back(fmt::format(
      "standing pose: found by stand ({} evaluations, {:.1f} s): {} for {} s, tilt {:.1f}°, "
      "torso {:.3f} m",
      found.evaluations, found.wall_s, found.stands ? "stands" : "stays up", settings.hold_s,
      found.max_tilt * 180 / std::numbers::pi, found.torso_height));
  run.config.standing_pose = found.pose;
  return robot->WithStandingPose(found.pose, "found by stand");
}

}  // namespace

std::vector<std::string> ResolvedRun::ParameterNames() const {
  return evogait::ParameterNames(setup.space);
}

nlohmann::json ResolvedRun::ConfigJson() const {
  nlohmann::json j = config.ToJson();
  j["resolved"] = {{"robot", robot().name()},
                   {"gait", gait()},
                   {"optimizer", optimizer()},
                   {"fitness", fitness()},
                   {"budget", setup.budget},
                   {"episode_s", setup.task.episode.duration},
                   {"settle_s", setup.task.episode.settle},
                   {"stop_on_fall", setup.task.episode.stop_on_fall},
                   {"start_lying", FallDirectionName(setup.task.episode.start_lying)},
                   {"gait_settings", gait_settings},
                   {"workers", setup.workers},
                   {"optimizer_settings", optimizer_resolved},
                   {"fitness_settings", setup.task.fitness->settings()},
                   {"space", setup.space.ToJson()},
                   {"inferred", inferred},
                   {"version", kVersion}};
  return j;
}

std::shared_ptr<const Robot> RobotFromTexts(const std::string& name, const std::string& model_text,
                                            const std::string& toml_text) {
  if (toml_text.empty()) return Robot::FromModelString(model_text, name);
  return Robot::FromStrings(model_text, toml_text);
}

std::string ResolvedOptimizerName(const LearnConfig& config) {
  if (!config.optimizer.empty()) return config.optimizer;
  const std::string& d = LoadRobot(config, nullptr)->defaults().optimizer;
  return d.empty() ? "cmaes" : d;
}

ResolvedRun Resolve(const LearnConfig& given, std::shared_ptr<const Robot> robot) {
  ResolvedRun run;
  run.config = given;
  // --task getup-*: the keyframes gait, the getup fitness and episodes that start lying.
  const LearnConfig config = WithTask(given);
  if (!robot) {
    robot = LoadRobot(config, &run.inferred);
    if (!config.model.empty() && config.standing_pose.empty() && config.stand &&
        robot->standing_source() == "qpos0") {
      robot = FindStanding(robot, config, run);
    }
  }
  if (!config.standing_pose.empty() && robot->standing_source() != "found by stand") {
    robot = robot->WithStandingPose(config.standing_pose, "found by stand");
  }
  const RobotDefaults& d = robot->defaults();
  LearnSetup& s = run.setup;
  const std::string gait = !config.gait.empty() ? config.gait
                           : !d.gait.empty()    ? d.gait
                                                : "oscillator";
  s.optimizer = !config.optimizer.empty() ? config.optimizer
                : !d.optimizer.empty()    ? d.optimizer
                                          : "cmaes";
  const std::string fitness = !config.fitness.empty() ? config.fitness
                              : !d.fitness.empty()    ? d.fitness
                                                      : "distance-stability";
  s.seed = config.seed;
  s.budget = config.budget > 0 ? config.budget : config.DefaultBudget();
  s.time_limit = config.time_limit;
  s.live = config.live;
  s.workers = config.live.enabled ? 1
              : config.workers > 0
                  ? config.workers
                  : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  s.task.robot = robot;
  run.gait_settings = RobotGaitSettings(gait, *robot, config.gait_settings);
  s.task.gait = MakeGait(gait, run.gait_settings);
  nlohmann::json fitness_settings = config.fitness_settings;
  // robot.toml's [defaults.realism]: the robot's own limits (its servos, its size), under what
  // the run sets; getup keeps realism off unless asked for.
  if (fitness != "getup") {
    for (const auto& [key, value] : d.realism) {
      if (!fitness_settings.contains(key)) fitness_settings[key] = value;
    }
  }
  s.task.fitness = MakeFitness(fitness, fitness_settings);
  s.task.episode = config.episode;
  if (!config.episode_duration_set && d.episode_s > 0) s.task.episode.duration = d.episode_s;
  CheckEpisode(s.task.episode, config.max_episode, *robot);
  if (const double late = s.task.fitness->randomization().latency_hi;
      late > s.task.episode.duration) {
    throw std::invalid_argument(fmt::format(
        "fitness.latency: {} s of latency is longer than the episode (episode.duration = {} s)",
        late, s.task.episode.duration));
  }
  s.space = StartingSpace(*s.task.gait, *robot);

  const OptimizerTraits& traits = FindOptimizer(s.optimizer).traits;
  nlohmann::json& settings = s.optimizer_settings;
  settings =
      config.optimizer_settings.is_null() ? nlohmann::json::object() : config.optimizer_settings;
  if (!config.initial_genome.empty()) {
    // --init-from: the recorded best becomes every parameter's initial value, which is where
    // CMA-ES puts its mean and the GA family its first individual (seed 002 4.2 refines a
    // marginally stable individual this way).
    CheckRecordedParameters("--init-from", config.init_from, "genome has", config.initial_names,
                            s.space, gait, *robot);
    if (!traits.starts_from_initial) {
      throw std::invalid_argument(fmt::format(
          "--init-from: optimizer '{}' starts from random bit strings and has no initial genome; "
          "use {}",
          s.optimizer,
          OptimizersThat([](const OptimizerTraits& t) { return t.starts_from_initial; })));
    }
    const Genome start = s.space.Project(config.initial_genome);
    std::vector<Parameter> params = s.space.parameters();
    for (size_t i = 0; i < params.size(); ++i) params[i].init = start[i];
    s.space = SearchSpace(std::move(params));
    if (settings.is_object()) AddDefaults(settings, traits.initial_genome_defaults);
  }
  if (settings.is_object()) AddDefaults(settings, traits.learn_defaults);
  if (config.reference_from > 0) {
    if (traits.reference_setting.empty()) {
      throw std::invalid_argument(fmt::format(
          "--reference-from: optimizer '{}' has no reference population; use {}", s.optimizer,
          OptimizersThat([](const OptimizerTraits& t) { return !t.reference_setting.empty(); })));
    }
    CheckRecordedParameters("--reference-from", config.reference_from, "genomes have",
                            config.reference_names, s.space, gait, *robot);
  }
  // A reference population is given in gait units and searched in the unit box, as every
  // optimizer is; a malformed one is passed on as it is for the optimizer to name.
  if (!traits.reference_setting.empty() && settings.is_object() &&
      settings.contains(traits.reference_setting)) {
    nlohmann::json& ref = settings[traits.reference_setting];
    bool numeric = ref.is_array();
    for (const nlohmann::json& g : ref) {
      numeric = numeric && g.is_array() && g.size() == s.space.dim();
      for (const nlohmann::json& v : g) numeric = numeric && v.is_number();
    }
    if (numeric) {
      nlohmann::json unit = nlohmann::json::array();
      for (const nlohmann::json& g : ref) unit.push_back(s.space.Normalize(g.get<Genome>()));
      ref = unit;
    }
  }
  // A generation larger than the whole budget would be asked for (and allocated) before the
  // budget could stop it.
  if (!traits.population_setting.empty() && settings.is_object() &&
      settings.contains(traits.population_setting)) {
    const nlohmann::json& size = settings[traits.population_setting];
    // What is no integer at all (or past int64) the optimizer's own reader names.
    const bool integer = size.is_number_integer() &&
                         !(size.is_number_unsigned() && size.get<uint64_t>() > INT64_MAX);
    if ((integer || size.is_number_float()) && size.get<double>() > static_cast<double>(s.budget)) {
      throw std::invalid_argument(fmt::format(
          "optimizer.{} = {} is more than the budget of {} evaluations: not one generation "
          "would fit (raise --budget or lower optimizer.{})",
          traits.population_setting,
          size.is_number_float() ? fmt::format("{}", size.get<double>()) : size.dump(), s.budget,
          traits.population_setting));
    }
  }
  // Made once here, so that a bad setting is refused before any work, and for its settings()
  // with every default filled in.
  run.optimizer_resolved =
      MakeOptimizer(s.optimizer, s.space.Normalized(), s.seed, settings)->settings();
  return run;
}

ResolvedRun ResolveRecord(const RunRecord& record) {
  LearnConfig config;
  try {
    config = LearnConfig::FromJson(record.config);
  } catch (const nlohmann::json::exception& e) {
    // A damaged or hand-edited database: bad input, not a bug.
    throw std::invalid_argument(fmt::format(
        "run {}'s stored configuration does not read back ({}); the database is damaged", record.id,
        e.what()));
  }
  return Resolve(config, RobotFromTexts(record.robot, record.model_text, record.toml_text));
}

}  // namespace evogait
