// `evogait bench hardware`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/run/recorded.hpp"
#include "hardware_bench.hpp"

namespace evogait::cli {

void AddBenchHardware(CLI::App& bench, int& status) {
  struct Options {
    evogait::bench::HardwareBenchOptions bench;
    std::string run, db = kDefaultDbFile;
    int64_t rank = 1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand(
      "hardware",
      "What the way to the servos costs a gait: its speed in plain simulation, under the "
      "hardware's effects (the servo rate, commands quantized to the servo's step, the serial "
      "line's transmission time as latency), and through servo play into servo emulate over a "
      "pseudo-terminal in wall-clock time (retained = emulated / simulated; command lateness "
      "at the emulator against the player's schedule); and seed 000 Table 5's sequential "
      "against parallel servo updates. --run takes a recorded gait, otherwise one is learned "
      "first with the robot's defaults.");
  cmd->add_option("--robot", o->bench.robot, "Robot, when no --run is given")
      ->capture_default_str();
  cmd->add_option("--run", o->run, "Run id, or output folder of evogait learn");
  AddDbOption(*cmd, o->db);
  cmd->add_option("--rank", o->rank, "The K-th best individual of --run")->capture_default_str();
  cmd->add_option("--budget", o->bench.budget, "Evaluations of the learn run without --run")
      ->capture_default_str();
  cmd->add_option("--seed", o->bench.seed, "Seed of the learn run")->capture_default_str();
  cmd->add_option("--workers", o->bench.workers,
                  "Worker threads of the learn run (0: one per core)")
      ->capture_default_str();
  cmd->add_option("--seconds", o->bench.seconds,
                  "Seconds of gait walked, rounded up to whole cycles (default: the run's "
                  "episode.duration)");
  cmd->add_option("--ramp", o->bench.ramp,
                  "Seconds of the start-up ramp (default: the run's episode.ramp, or 1)");
  cmd->footer(
      "Examples:\n"
      "  # a gait learned for the quadruped, walked on emulated servos\n"
      "  evogait bench hardware\n"
      "  # run 3's best gait instead, as JSON\n"
      "  evogait bench hardware --run 3 --json");
  AddBenchRun(
      *cmd, status,
      [o, cmd] {
        if (cmd->count("--ramp") > 0 && !(o->bench.ramp >= 0)) {
          throw std::invalid_argument(
              fmt::format("--ramp must be in [0, 60] s, got {}", o->bench.ramp));
        }
        if (o->run.empty()) return evogait::bench::RunHardwareBench(o->bench, {}, &std::cerr);
        if (cmd->count("--robot") > 0) {
          throw std::invalid_argument("--robot: the robot is --run's; give one or the other");
        }
        const RecordedRun run = LoadRunWithBest(o->run, o->db, o->rank);
        return evogait::bench::RunHardwareBench(
            o->bench, {&run.resolved, &run.record.best->genome, run.record.id}, &std::cerr);
      },
      evogait::bench::PrintHardwareBench);
}

}  // namespace evogait::cli
