// `evogait bench hardware`.
//
// The walk measured is the one the servos get: the export's ramp from standing into the gait and
// whole cycles after it (no ramp out), T s in all, after `kLead` s standing (the emulator's
// robot stands while the player opens the line; the simulated ones settle as long). Every speed
// is the torso's forward distance over T. No episode stops at a fall: the fall is reported.
//
// - sim: the run's episode settings (its control_dt) with that start: the gait as it learned.
// - effects: the same at the hardware's rate (the export's dt), every command quantized to the
//   servo's step, delayed by the serial line's transmission time of one row at the map's baud
//   (10 bits a byte) and, on an SSC-32, reached over the row's T (episode.interpolate): what
//   the export, the line and the controller do, in simulation.
// - emulated: `servo play` into `servo emulate` over a pseudo-terminal in wall-clock time (the
//   SSC-32's T interpolation or the Dynamixel's immediate goal, applied at the emulator's 2 ms
//   steps). Lateness: each command's arrival at the emulator against the player's schedule.
// - table5 (seed 000, Table 5): sim with every servo updated at once (parallel) and servo i of n
//   at i/n of the control step (sequential).
#include "hardware_bench.hpp"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "evogait/eval/learn.hpp"
#include "evogait/gait/gait.hpp"
#include "evogait/run/servo_emulate.hpp"
#include "evogait/run/servo_export.hpp"
#include "evogait/run/servo_play.hpp"
#include "evogait/sim/episode.hpp"

namespace evogait::bench {
namespace {

constexpr double kLead = 0.3;  // s standing before the first command

struct Walk {
  double speed = 0;
  bool fell = false;
};

Walk Simulate(const ResolvedRun& run, const Genome& genome, const EpisodeSettings& settings) {
  Episode episode(run.setup.task.robot);
  std::unique_ptr<GaitController> controller = run.setup.task.gait->Controller(run.robot(), genome);
  const Metrics m = episode.Run(*controller, settings);
  return {m.torso_forward / settings.duration, m.fell};
}

// The serial protocol that drives the robot's servos (pwm: through an SSC-32), or
// std::invalid_argument naming the robot.
std::string SerialProtocol(const Robot& robot) {
  const HardwareMap& hw = robot.hardware();
  const std::string to = hw.protocol == "pwm" ? "ssc32" : hw.protocol;
  if (to != "ssc32" && to != "dynamixel2") {
    throw std::invalid_argument(fmt::format(
        "bench hardware: robot '{}' has {}: no serial servo line to play into the emulator "
        "(ssc32, pwm or dynamixel2)",
        robot.name(),
        hw.protocol.empty() ? "no [hardware] map" : "[hardware] protocol " + hw.protocol));
  }
  return to;
}

}  // namespace

nlohmann::json RunHardwareBench(const HardwareBenchOptions& o, const HardwareBenchGait& given,
                                std::ostream* progress) {
  if (!(o.seconds >= 0 && o.seconds <= 3600)) {
    throw std::invalid_argument(fmt::format("--seconds must be in [0, 3600], got {}", o.seconds));
  }
  if (!(o.ramp <= 60)) {
    throw std::invalid_argument(fmt::format("--ramp must be in [0, 60] s, got {}", o.ramp));
  }
  // The gait: recorded, or learned now with the robot's defaults.
  ResolvedRun learned;
  Genome learned_genome;
  const ResolvedRun* run = given.run;
  const Genome* genome = given.genome;
  if (!run) {
    LearnConfig c;
    c.robot = o.robot;
    c.budget = o.budget;
    c.seed = o.seed;
    c.workers = o.workers;
    CheckBudget(o.budget, "--budget");
    CheckWorkers(o.workers, "--workers");
    learned = Resolve(c);
    SerialProtocol(learned.robot());  // refused before the learning
    if (progress) {
      *progress << fmt::format("bench hardware: learning a gait for {} ({}, {} evaluations)\n",
                               learned.robot().name(), learned.gait(), o.budget);
    }
    learned_genome = Learn(learned.setup).best_genome;
    run = &learned;
    genome = &learned_genome;
  }
  const Robot& robot = run->robot();
  const HardwareMap& hw = robot.hardware();
  const std::string to = SerialProtocol(robot);
  ServoEmulator emulator(run->setup.task.robot, to);

  // The rows the servos get: the ramp in and whole cycles covering the seconds asked.
  const EpisodeSettings& learned_with = run->setup.task.episode;
  ServoExportOptions export_options;
  export_options.to = to;
  export_options.ramp_s = o.ramp >= 0 ? o.ramp : learned_with.ramp > 0 ? learned_with.ramp : 1.0;
  ServoSamples samples = GaitSamples(*run, *genome, export_options);
  const double seconds = o.seconds > 0 ? o.seconds : learned_with.duration;
  export_options.cycles = std::max(
      1, static_cast<int>(
             std::ceil(seconds / (samples.dt * static_cast<double>(samples.cycle)) - 1e-9)));
  samples = GaitSamples(*run, *genome, export_options);
  samples.rad.resize(samples.ramp_in + samples.cycle * static_cast<size_t>(samples.cycles));
  samples.ramp_out = 0;
  const double walk_s = samples.dt * static_cast<double>(samples.rad.size());

  // Simulation, as learned and under the hardware's effects.
  EpisodeSettings sim = learned_with;
  sim.duration = walk_s;
  sim.settle = kLead;
  sim.stop_on_fall = false;
  sim.ramp = export_options.ramp_s;
  sim.record = false;
  const Walk plain = Simulate(*run, *genome, sim);
  EpisodeSettings effects = sim;
  effects.control_dt = samples.dt;
  effects.quantize = true;
  effects.interpolate = to == "ssc32";  // an SSC-32 moves to each row over its T
  const int baud = hw.baud > 0 ? hw.baud : 115200;
  const size_t row_bytes = EncodeServoRow(robot, to, samples.rad.front(), samples.dt).size();
  effects.latency = static_cast<double>(row_bytes) * 10 / baud;
  const Walk with_effects = Simulate(*run, *genome, effects);
  EpisodeSettings sequential = sim;
  sequential.sequential = true;
  const Walk seq = Simulate(*run, *genome, sequential);

  // Through the serial line, in wall-clock time.
  if (progress) {
    *progress << fmt::format(
        "bench hardware: servo play -> servo emulate on {} ({}, {} rows at {:.2f} Hz, {:.1f} s)\n",
        emulator.port(), to, samples.rad.size(), 1 / samples.dt, walk_s);
  }
  PlayStats played;
  std::string play_error;
  std::thread player([&] {
    try {
      SerialPort port(emulator.port(), baud);
      std::this_thread::sleep_for(std::chrono::duration<double>(kLead));
      const std::vector<uint8_t> start = ServoStartBytes(robot, to);
      if (!start.empty()) port.Write(start);
      played = PlayServoRows(
          samples, 0,
          [&](size_t, double, const std::vector<double>& row) {
            port.Write(EncodeServoRow(robot, to, row, samples.dt));
          },
          [] { return false; });
    } catch (const std::exception& e) {
      play_error = e.what();
    }
  });
  const EmulateReport emulated = emulator.Run(kLead + walk_s);
  player.join();
  if (!play_error.empty()) throw std::runtime_error("bench hardware: servo play: " + play_error);
  const ScheduleLateness late = LatenessAgainstSchedule(emulated.arrivals_s, samples.dt);
  const double emulated_speed = emulated.distance_m / walk_s;

  nlohmann::json learned_json = nullptr;
  if (!given.run) learned_json = {{"budget", o.budget}, {"seed", o.seed}};
  return {{"robot", robot.name()},
          {"gait", run->gait()},
          {"run_id", given.run ? nlohmann::json(given.run_id) : nlohmann::json(nullptr)},
          {"learned", learned_json},
          {"protocol", to},
          {"rate_hz", 1 / samples.dt},
          {"walk_s", walk_s},
          {"ramp_s", export_options.ramp_s},
          {"sim_speed_mps", plain.speed},
          {"sim_fell", plain.fell},
          {"effects_speed_mps", with_effects.speed},
          {"effects_fell", with_effects.fell},
          {"effects",
           {{"control_dt_s", samples.dt},
            {"quantize", true},
            {"interpolate", effects.interpolate},
            {"latency_s", effects.latency}}},
          {"emulated_speed_mps", emulated_speed},
          {"retained", plain.speed != 0 ? emulated_speed / plain.speed : 0.0},
          {"fell", emulated.fell},
          {"rows_sent", played.rows},
          {"commands_received", emulated.commands},
          {"bad", emulated.bad},
          {"p50_lateness_ms", late.p50_ms},
          {"p99_lateness_ms", late.p99_ms},
          {"max_lateness_ms", late.max_ms},
          {"drift_ms_per_min", late.drift_ms_per_min},
          {"player_p99_late_ms", played.p99_late_ms},
          {"player_realtime", played.realtime},
          {"table5",
           {{"sequential_speed_mps", seq.speed},
            {"parallel_speed_mps", plain.speed},
            {"sequential_fell", seq.fell},
            {"parallel_fell", plain.fell}}}};
}

void PrintHardwareBench(const nlohmann::json& r, std::ostream& out) {
  out << fmt::format(
      "{} ({}, {} at {:.2f} Hz, {:.1f} s from standing: a {:.2f} s ramp, then "
      "whole cycles)\n",
      r["robot"].get<std::string>(), r["gait"].get<std::string>(), r["protocol"].get<std::string>(),
      r["rate_hz"].get<double>(), r["walk_s"].get<double>(), r["ramp_s"].get<double>());
  auto line = [&](const char* what, double speed, bool fell) {
    out << fmt::format("  {:<34} {:7.4f} m/s{}\n", what, speed, fell ? "  (fell)" : "");
  };
  line("simulation", r["sim_speed_mps"], r["sim_fell"]);
  line("with the hardware's effects", r["effects_speed_mps"], r["effects_fell"]);
  line("servo play -> servo emulate", r["emulated_speed_mps"], r["fell"]);
  out << fmt::format(
      "  retained {:.1f} %; {} of {} commands arrived, lateness p50 {:.3f} ms, p99 {:.3f} ms, "
      "max {:.3f} ms, drift {:.3f} ms/min\n",
      100 * r["retained"].get<double>(), r["commands_received"].get<int64_t>(),
      r["rows_sent"].get<int64_t>(), r["p50_lateness_ms"].get<double>(),
      r["p99_lateness_ms"].get<double>(), r["max_lateness_ms"].get<double>(),
      r["drift_ms_per_min"].get<double>());
  out << "  seed 000 Table 5, in simulation:\n";
  line("  parallel updates", r["table5"]["parallel_speed_mps"], r["table5"]["parallel_fell"]);
  line("  sequential updates", r["table5"]["sequential_speed_mps"], r["table5"]["sequential_fell"]);
}

}  // namespace evogait::bench
