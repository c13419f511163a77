// `evogait bench optimizers` and `evogait bench throughput`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "optimizers_bench.hpp"
#include "throughput.hpp"

namespace evogait::cli {

void AddBenchOptimizers(CLI::App& bench, int& status) {
  auto options = std::make_shared<evogait::bench::OptimizersBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "optimizers",
      "Seed 000's experiment (Tables 2-4: GA, micro-GA, micro-AIS, musga) and the test-function "
      "suite (sphere, ellipsoid, Rosenbrock, Rastrigin, rotated): success rates, evaluations "
      "to 1e-8, best f at the budget, optimizer overhead");
  cmd->add_option("parts", options->parts, "Which parts to run: seed000, functions")
      ->capture_default_str();
  cmd->add_option("--optimizers", options->optimizers,
                  "Optimizers for the functions part (default: all registered)")
      ->delimiter(',');
  cmd->add_option("--functions", options->functions,
                  "Functions to run (default: all): sphere, ellipsoid, rosenbrock, rastrigin, "
                  "ellipsoid-rot, rastrigin-rot")
      ->delimiter(',');
  cmd->add_option("--runs", options->runs, "seed000: runs per algorithm")->capture_default_str();
  cmd->add_option("--seeds", options->seeds, "functions: seeds per optimizer and function")
      ->capture_default_str();
  cmd->add_option("--budget", options->budget, "functions: evaluations per run")
      ->capture_default_str();
  cmd->add_option("--dim", options->dim, "functions: dimension")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Base seed")->capture_default_str();
  cmd->add_option("--max-generations", options->max_generations,
                  "seed000: a run that has not found the solution by then counts as failed")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads,
                  "functions: worker threads (0: up to 2); results do not depend on it")
      ->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  # seed 000's Tables 2-5 (GA, micro-GA, muAIS, musGA on the quadruped)\n"
      "  evogait bench optimizers seed000 --runs 10\n"
      "  # every optimizer on the test functions, 5 seeds, as JSON\n"
      "  evogait bench optimizers functions --seeds 5 --json");
  AddBenchRun(
      *cmd, status,
      [options] {
        evogait::bench::CheckOptions(*options);
        return evogait::bench::RunOptimizersBench(*options, &std::cerr);
      },
      evogait::bench::PrintOptimizersBench);
}

void AddBenchThroughput(CLI::App& bench, int& status) {
  auto options = std::make_shared<evogait::bench::ThroughputOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "throughput",
      "The episode pipeline's MuJoCo steps per second (controller and metrics included) beside "
      "raw mj_step of the same model, and the speed-up of 2 workers over 1");
  cmd->add_option("--robot", options->robot, "Robot")->capture_default_str();
  cmd->add_option("--gait", options->gait, "Gait (default: the robot's)");
  cmd->add_option("--seconds", options->seconds, "Simulated seconds per measurement")
      ->capture_default_str();
  cmd->add_option("--repeats", options->repeats, "Measurements; medians are reported")
      ->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  # MuJoCo steps per second of the quadruped, one thread and all\n"
      "  evogait bench throughput\n"
      "  # darwin, as JSON\n"
      "  evogait bench throughput --robot darwin --json");
  AddBenchRun(
      *cmd, status, [options] { return evogait::bench::RunThroughput(*options, &std::cerr); },
      evogait::bench::PrintThroughput);
}

void AddBenchRun(CLI::App& cmd, int& status, std::function<nlohmann::json()> run,
                 std::function<void(const nlohmann::json&, std::ostream&)> print) {
  auto json = std::make_shared<bool>(false);
  cmd.add_flag("--json", *json, "Print one JSON object on standard output, progress on stderr");
  cmd.callback([json, run, print, &status] {
    const nlohmann::json result = run();
    if (*json) {
      std::cout << result.dump(2) << "\n";
    } else {
      print(result, std::cout);
    }
    status = 0;
  });
}

}  // namespace evogait::cli
