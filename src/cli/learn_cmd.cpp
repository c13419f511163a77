// `evogait learn`: resolves the configuration (defaults, --config, options), runs the loop,
// writes the outputs.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "evogait/fitness.hpp"
#include "evogait/gait.hpp"
#include "evogait/getup_task.hpp"
#include "evogait/learn.hpp"
#include "evogait/registry.hpp"
#include "evogait/robot.hpp"

namespace evogait::cli {

void AddLearn(CLI::App& app, int& status) {
  struct Options {
    evogait::LearnConfig config;
    std::vector<std::string> sets;
    std::string config_file;
    std::string out = "evogait-out";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "learn",
      "Evolve a gait for a robot in MuJoCo. With no options the quadruped learns to walk with "
      "its default gait, optimizer and fitness in about a minute.");
  cmd->add_option("--robot", o->config.robot,
                  "Built-in robot (" +
                      fmt::format("{}", fmt::join(evogait::Robot::BuiltIn(), ", ")) +
                      ") or a path to a robot.toml")
      ->capture_default_str();
  cmd->add_option("--task", o->config.task,
                  "What to learn: walk (a gait), getup-front, getup-back or getup-side (the "
                  "robot's get-up motion from lying that way, gait keyframes, fitness getup)")
      ->capture_default_str();
  cmd->add_option("--model", o->config.model,
                  "An MJCF or URDF file with no robot.toml: torso, joints and feet are inferred");
  cmd->add_option("--gait", o->config.gait,
                  "Gait (" + fmt::format("{}", fmt::join(evogait::GaitNames(), ", ")) +
                      "; default: the robot's)");
  cmd->add_option("--optimizer", o->config.optimizer,
                  "Optimizer (" + fmt::format("{}", fmt::join(evogait::OptimizerNames(), ", ")) +
                      "; default: the robot's)");
  cmd->add_option("--fitness", o->config.fitness,
                  "Fitness (" + fmt::format("{}", fmt::join(evogait::FitnessNames(), ", ")) +
                      "; default: the robot's)");
  cmd->add_option("--budget", o->config.budget,
                  fmt::format("Evaluations (default {}); the run stops at the first generation "
                              "boundary at or past it",
                              evogait::LearnConfig::kDefaultBudget));
  cmd->add_option("--time-limit", o->config.time_limit, "Extra stop after this many seconds");
  cmd->add_option("--workers", o->config.workers, "Worker threads (default: one per core)");
  cmd->add_option("--seed", o->config.seed, "Seed")->capture_default_str();
  cmd->add_option("--set", o->sets,
                  "key=value settings: optimizer.KEY, gait.KEY, fitness.KEY, episode.KEY (see "
                  "docs/settings.md)");
  cmd->add_option("--config", o->config_file,
                  "A TOML file of settings ([learn], [optimizer], "
                  "[gait], [fitness], [episode])");
  cmd->add_option("--out", o->out, "Output folder")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object at the end; progress goes to stderr");
  cmd->callback([o, cmd, &status] {
    // The file first, then the options actually given on the command line over it.
    evogait::LearnConfig config;
    if (!o->config_file.empty()) config.LoadToml(o->config_file);
    const evogait::LearnConfig& cli = o->config;
    auto given = [cmd](const char* name) { return cmd->count(name) > 0; };
    if (given("--robot")) config.robot = cli.robot;
    if (given("--model")) config.model = cli.model;
    if (given("--task")) config.task = cli.task;
    if (given("--gait")) config.gait = cli.gait;
    if (given("--optimizer")) config.optimizer = cli.optimizer;
    if (given("--fitness")) config.fitness = cli.fitness;
    if (given("--budget")) config.budget = cli.budget;
    if (given("--time-limit")) config.time_limit = cli.time_limit;
    if (given("--workers")) config.workers = cli.workers;
    if (given("--seed")) config.seed = cli.seed;
    for (const std::string& s : o->sets) config.Set(s);
    if (given("--budget") && config.budget < 1) {
      throw std::invalid_argument(fmt::format("--budget must be >= 1, got {}", config.budget));
    }
    if (config.workers < 0) {
      throw std::invalid_argument(fmt::format("--workers must be >= 0, got {}", config.workers));
    }
    // Refuse an unusable output folder before spending a minute learning.
    const std::filesystem::path out(o->out);
    const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : ".";
    if (std::filesystem::exists(out) ? !std::filesystem::is_directory(out)
                                     : !std::filesystem::is_directory(parent)) {
      throw std::invalid_argument(
          fmt::format("--out: '{}' is not a folder and cannot be created", o->out));
    }
    const bool tty = isatty(fileno(stderr));
    const int64_t budget = config.budget > 0 ? config.budget : evogait::LearnConfig::kDefaultBudget;
    auto progress = [&](const evogait::GenerationReport& r) {
      const double eta = r.evaluations_per_s > 0
                             ? std::max<double>(0, budget - r.evaluations) / r.evaluations_per_s
                             : 0;
      const std::string line = fmt::format(
          "gen {:4d}  evals {:6d}  best {:8.4f}  speed {:6.3f} m/s  {:6.1f} evals/s  eta {:5.0f} s",
          r.generation, r.evaluations, r.best_fitness, r.best_speed, r.evaluations_per_s, eta);
      if (tty) {
        std::cerr << "\r" << line << std::flush;
      } else {
        std::cerr << line << "\n";
      }
    };
    const evogait::LearnResult result = evogait::Learn(config, progress);
    if (tty) std::cerr << "\n";
    evogait::WriteLearnOutputs(result, config, o->out);
    const nlohmann::json summary = result.Summary();
    std::cerr << fmt::format(
        "best fitness {:.4f}, {:.3f} m/s, fell: {}, non-foot contact {:.1f} %; "
        "{} evaluations in {:.1f} s ({}); wrote {}/best.json, "
        "gait_cycle.csv, generations.csv\n",
        result.best.fitness, result.best.metrics.mean_speed,
        result.best.metrics.fell ? "yes" : "no", 100 * result.best.metrics.non_foot_contact,
        result.evaluations, result.wall_s, summary["stop_reason"].get<std::string>(), o->out);
    if (config.task != "walk") {
      std::cerr << fmt::format("{}: {}\n", config.task,
                               result.best.metrics.stood_up
                                   ? fmt::format("stood up {:.2f} s after the motion began",
                                                 result.best.metrics.time_to_stand)
                                   : std::string("did not stand up"));
    }
    if (o->json) std::cout << summary.dump(2) << "\n";
    status = 0;
  });
}

}  // namespace evogait::cli
