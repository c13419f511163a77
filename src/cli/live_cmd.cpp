// `evogait live`: continuous learning on one robot without resets (seed 001 3.2).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/eval/live.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/optim/registry.hpp"

namespace evogait::cli {

void AddLive(CLI::App& app, int& status) {
  struct Options {
    LearnConfig config;
    std::vector<std::string> sets;
    RecordingOptions rec;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  o->config.robot = "brat";
  o->config.live.enabled = true;
  CLI::App* cmd = app.add_subcommand(
      "live",
      "Learn on one robot in one long simulation that is never reset (seed 001: it tries, "
      "falls, gets up by itself and tries again). Each candidate walks a trial from wherever the "
      "robot stands; after a fall the robot classifies it, gets up with its [getup] motions and "
      "learning goes on; between trials it walks back into its standing pose. Only a get-up that "
      "fails within [getup] time_limit_s puts it back standing: a counted human intervention. "
      "One robot: trials run one after another, never in parallel. Recorded in the run database "
      "like any run; evogait resume RUN continues it bit for bit.");
  cmd->add_option("--robot", o->config.robot,
                  "Built-in robot or a robot.toml path with [getup] motions (a fall it has no "
                  "motion for counts as a human intervention)")
      ->capture_default_str();
  cmd->add_option(
      "--gait", o->config.gait,
      "Gait (" + fmt::format("{}", fmt::join(GaitNames(), ", ")) + "; default: the robot's)");
  cmd->add_option("--optimizer", o->config.optimizer,
                  "Optimizer (" + fmt::format("{}", fmt::join(OptimizerNames(), ", ")) +
                      "; default: the robot's)");
  cmd->add_option("--fitness", o->config.fitness,
                  "Fitness (one episode, no randomized physics; default: the robot's)");
  cmd->add_option("--budget", o->config.budget,
                  fmt::format("Robot trials (default {}); stops at the first generation "
                              "boundary at or past it",
                              kDefaultLiveBudget));
  auto* distance = cmd->add_option("--trial-distance", o->config.live.trial_distance,
                                   "m a trial walks forward (seed 003's 2.5 m); a trial also "
                                   "ends at episode.duration or a fall")
                       ->capture_default_str();
  cmd->add_option("--trial-time", o->config.live.trial_time,
                  "s a trial walks instead of a distance")
      ->excludes(distance);
  cmd->add_option("--sim-time", o->config.live.sim_time,
                  "Stop after this much simulated robot time, s (0: none)");
  cmd->add_option("--seed", o->config.seed, "Seed")->capture_default_str();
  cmd->add_option("--set", o->sets,
                  "key=value settings: optimizer.KEY, gait.KEY, fitness.KEY, episode.KEY (see "
                  "docs/settings.md)");
  AddRecordingOptions(*cmd, o->rec);
  cmd->add_flag("--json", o->json,
                "Print one JSON object at the end (the learn summary with \"live\": trials, falls "
                "by direction, get-ups, interventions, distance, robot time, servo work, "
                "reversals, best speed over time); progress goes to stderr");
  cmd->footer(
      "Examples:\n"
      "  # the default robot learns while it walks, never reset\n"
      "  evogait live\n"
      "  # the brat, falls and get-ups, a JSON report\n"
      "  evogait live --robot brat --json");
  cmd->callback([o, cmd, &status] {
    LearnConfig config = o->config;
    for (const std::string& s : o->sets) config.Set(s);
    if (cmd->count("--trial-time") > 0) {
      if (!(config.live.trial_time > 0)) {
        throw std::invalid_argument(
            fmt::format("--trial-time must be > 0, got {}", config.live.trial_time));
      }
      config.live.trial_distance = 0;
    }
    if (cmd->count("--trial-distance") > 0 && !(config.live.trial_distance > 0)) {
      throw std::invalid_argument(
          fmt::format("--trial-distance must be > 0, got {}", config.live.trial_distance));
    }
    if (cmd->count("--budget") > 0) CheckBudget(config.budget, "--budget");
    config.live.Check();
    config.workers = 1;
    if (cmd->count("--reference-from") > 0) ApplyReferenceFrom(config, o->rec);
    CheckOutFolder(o->rec.out);
    const ResolvedRun run = Resolve(config);
    const Robot& robot = run.robot();
    if (const std::vector<std::string> missing = MissingGetupMotions(robot);
        !missing.empty() && missing.size() < 3) {
      fmt::print(stderr,
                 "evogait: live: robot '{}' has no [getup.{}] in {}: a fall that lands so "
                 "counts as a human intervention\n",
                 robot.name(), fmt::join(missing, "], [getup."), robot.source());
    }
    std::unique_ptr<RunStore> store = OpenExistingStore(o->rec);
    Recording rec;
    rec.store = store.get();
    rec.create_db = o->rec.no_db ? "" : o->rec.db;
    rec.name = o->rec.name;
    const RunRecord record = LearnWithProgress(run, rec);
    status = FinishLearning(record, run, rec, o->rec.out, o->json);
  });
}

}  // namespace evogait::cli
