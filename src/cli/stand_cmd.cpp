// `evogait stand`: the standing-pose search alone.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/files.hpp"
#include "evogait/eval/stand.hpp"
#include "evogait/run/config.hpp"
#include "evogait/sim/robot.hpp"

namespace evogait::cli {

void AddStand(CLI::App& app, int& status) {
  struct Options {
    RobotChoice robot;
    std::string out;
    StandSettings stand;
    uint64_t seed = 1;
    bool json = false, check = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "stand",
      "Find a standing pose: CMA-ES over the actuated joints within their ranges for a pose from "
      "which the robot, placed on the floor with its servos holding it, stays up for --hold "
      "seconds with its torso level, only its feet on the floor, and its torso as high as its "
      "legs allow while the joints keep off their limits. Starts from the robot's own standing "
      "pose (robot.toml's, a keyframe's or qpos0). Prints robot.toml's [standing] table.");
  AddRobotChoice(*cmd, o->robot, "--robot");
  cmd->add_option("--budget", o->stand.budget, "Evaluations (episodes of --hold s)")
      ->capture_default_str();
  cmd->add_option("--hold", o->stand.hold_s, "Seconds a pose must stand")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed (same seed, same pose)")->capture_default_str();
  cmd->add_option("--workers", o->stand.workers, "Worker threads; results do not depend on it")
      ->capture_default_str();
  cmd->add_option("-o,--out", o->out, "Write the [standing] table to this file (else stdout)");
  cmd->add_flag("--json", o->json, "Print one JSON object on standard output instead");
  cmd->add_flag("--check", o->check,
                "Search nothing: hold the robot's own standing pose for --hold seconds and say "
                "whether it stands (exit 0) or not (exit 1)");
  cmd->footer(
      "Examples:\n"
      "  # a [standing] table for robot.toml\n"
      "  evogait stand --model go1.xml\n"
      "  # into a file\n"
      "  evogait stand --robot darwin -o standing.toml");
  cmd->callback([o, &status] {
    if (o->stand.workers > MaxWorkers()) CheckWorkers(o->stand.workers, "--workers");
    const std::shared_ptr<const Robot> r = LoadChosenRobot(o->robot, "stand", "--robot");
    const StandResult result =
        o->check ? CheckStandingPose(r, o->stand.hold_s) : FindStandingPose(r, o->stand, o->seed);
    std::cerr << fmt::format(
        "stand: {} ({} s held, tilt {:.1f}°, non-foot contact {:.1f} %, torso {:.3f} m, score "
        "{:.3f}); {} evaluations in {:.1f} s ({})\n",
        result.stands ? "stands" : "no pose stands", o->stand.hold_s,
        result.max_tilt * 180 / std::numbers::pi, 100 * result.non_foot_contact,
        result.torso_height, result.score, result.evaluations, result.wall_s, result.stop_reason);
    const std::string text = o->json ? result.ToJson(*r).dump(2) + "\n" : StandingToml(*r, result);
    if (o->out.empty()) {
      std::cout << text;
    } else {
      WriteFileAtomically(o->out, text);
    }
    status = result.stands ? 0 : 1;
  });
}

}  // namespace evogait::cli
