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
  auto json = std::make_shared<bool>(false);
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
  cmd->add_flag("--json", *json, "Print one JSON object on standard output, progress on stderr");
  cmd->callback([options, json, &status] {
    const nlohmann::json r = evogait::bench::RunGetupBench(*options, &std::cerr);
    if (*json) {
      std::cout << r.dump(2) << "\n";
    } else {
      evogait::bench::PrintGetupBench(r, std::cout);
    }
    status = 0;
  });
}

}  // namespace evogait::cli
