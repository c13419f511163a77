// `evogait bench robustness`.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/run/recorded.hpp"
#include "robustness_bench.hpp"

namespace evogait::cli {
namespace {

std::array<double, 2> RangeOf(const std::vector<double>& v, const char* name) {
  if (v.size() != 2) {
    throw std::invalid_argument(
        fmt::format("--{} must be LO,HI (two numbers), got {} value(s)", name, v.size()));
  }
  return {v[0], v[1]};
}

}  // namespace

void AddBenchRobustness(CLI::App& bench, int& status) {
  struct Options {
    evogait::bench::RobustnessBenchOptions bench;
    std::vector<double> friction{0.5, 1.5}, mass{0.85, 1.15}, gain{0.8, 1.2};
    std::string nominal_run, robust_run, db = kDefaultDbFile;
    bool record = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = bench.add_subcommand(
      "robustness",
      "Evolve a gait nominally and one with fitness robust (seed 002's worst of M: the same "
      "budget and seed, the latency fixed, friction, mass and gain drawn), then walk both "
      "nominally and in the same set of perturbed worlds: nominal speed, median and worst "
      "perturbed speed, falls, retention (worst / nominal) and the robust gait's share of the "
      "nominal gait's speed. --nominal-run A --robust-run B score two recorded runs instead.");
  cmd->add_option("--robot", o->bench.robot, "Robot")->capture_default_str();
  cmd->add_option("--budget", o->bench.budget, "Evaluations of each learn run")
      ->capture_default_str();
  cmd->add_option("--seeds", o->bench.seeds, "Learn seeds 1..K (medians over them)")
      ->capture_default_str();
  cmd->add_option("--worlds", o->bench.worlds, "Perturbed worlds (at least 20)")
      ->capture_default_str();
  cmd->add_option("--world-seed", o->bench.world_seed, "Seed of the worlds' draws")
      ->capture_default_str();
  cmd->add_option("--workers", o->bench.workers, "Threads of the learn runs (0: one per core)")
      ->capture_default_str();
  cmd->add_option("--friction", o->friction, "LO,HI multiplier of sliding friction")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--mass", o->mass, "LO,HI multiplier of every body's mass")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--gain", o->gain, "LO,HI multiplier of every servo's kp")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--latency", o->bench.latency, "Fixed actuation latency, s")
      ->capture_default_str();
  cmd->add_option("--set", o->bench.sets, "key=value settings for both runs (as learn's)");
  cmd->add_option("--robust-set", o->bench.robust_sets,
                  "key=value settings for every robust run, e.g. fitness.episodes=5");
  cmd->add_option("--method", o->bench.methods,
                  "A robust run to compare: key=value settings separated by spaces on top of "
                  "--robust-set, or none for Algorithm 1 as it is; refine=N among them runs "
                  "seed 002's refinement (N nominal evaluations, then Algorithm 1 from their "
                  "best for the rest of --budget). Repeat it for several (the nominal runs are "
                  "shared; the first method's is the result's \"robust\")");
  cmd->add_option("--nominal-run", o->nominal_run, "A recorded run to score as the nominal gait");
  cmd->add_option("--robust-run", o->robust_run, "A recorded run to score as the robust gait");
  cmd->add_flag("--record", o->record,
                "Record every run the bench learns in --db, named 'robustness: METHOD, seed S' "
                "(replay, video or report them; --nominal-run/--robust-run score them again)");
  AddDbOption(*cmd, o->db);
  cmd->footer(
      "Examples:\n"
      "  # a nominal and a robust darwin gait, scored in 20 perturbed worlds\n"
      "  evogait bench robustness --robot darwin\n"
      "  # Algorithm 1 against a race and a quantile, three seeds, one row each\n"
      "  evogait bench robustness --robot darwin --seeds 3 --method none \\\n"
      "      --method 'fitness.episodes=5 fitness.race=1' \\\n"
      "      --method 'fitness.episodes=5 fitness.aggregate=quantile'\n"
      "  # score two recorded runs instead of evolving\n"
      "  evogait bench robustness --robot darwin --nominal-run 3 --robust-run 4");
  AddBenchRun(
      *cmd, status,
      [o] {
        o->bench.friction = RangeOf(o->friction, "friction");
        o->bench.mass = RangeOf(o->mass, "mass");
        o->bench.gain = RangeOf(o->gain, "gain");
        if (o->record) o->bench.record_db = o->db;
        if (o->nominal_run.empty() != o->robust_run.empty()) {
          throw std::invalid_argument("--nominal-run and --robust-run go together");
        }
        if (o->nominal_run.empty()) {
          return evogait::bench::RunRobustnessBench(o->bench, std::nullopt, &std::cerr);
        }
        const RecordedRun a = LoadRunWithBest(o->nominal_run, o->db, 1);
        const RecordedRun b = LoadRunWithBest(o->robust_run, o->db, 1);
        return evogait::bench::RunRobustnessBench(
            o->bench,
            evogait::bench::RecordedPair{&a.resolved, &a.record.best->genome, &b.resolved,
                                         &b.record.best->genome},
            &std::cerr);
      },
      evogait::bench::PrintRobustnessBench);
}

}  // namespace evogait::cli
