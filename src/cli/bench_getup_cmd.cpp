// `evogait bench getup`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "getup_bench.hpp"

namespace evogait::cli {

void AddBenchGetup(CLI::App& bench, int& status) {
  auto options = std::make_shared<evogait::bench::GetupBenchOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "getup",
      "Random falls (pushes of random strength and direction from standing or walking) in each "
      "direction, each classified from the torso accelerometer and followed by the robot's "
      "get-up motion: success rate, median time to stand, misclassified falls");
  cmd->add_option("--robot", options->robot, "Robot (needs [getup.*] motions)")
      ->capture_default_str();
  cmd->add_option("--trials", options->trials, "Falls per direction")->capture_default_str();
  cmd->add_option("--seed", options->seed, "Seed (same seed, same results)")->capture_default_str();
  cmd->add_option("--workers", options->workers, "Worker threads; results do not depend on it")
      ->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  # 100 falls each way for the BRAT biped: classified, got up\n"
      "  evogait bench getup\n"
      "  # a quicker look on two threads\n"
      "  evogait bench getup --trials 20 --workers 2");
  AddBenchRun(
      *cmd, status, [options] { return evogait::bench::RunGetupBench(*options, &std::cerr); },
      evogait::bench::PrintGetupBench);
}

}  // namespace evogait::cli
