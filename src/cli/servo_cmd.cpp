// `evogait servo export RUN`: a recorded gait as its servos take it (the servo map of the
// robot's robot.toml [hardware]).
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/files.hpp"
#include "evogait/run/recorded.hpp"
#include "evogait/run/servo_emulate.hpp"
#include "evogait/run/servo_export.hpp"
#include "evogait/run/servo_play.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {
namespace {

// What `servo export` and `servo play` share: the run, its database and rank, the format, the
// rate, the cycles and the ramp.
struct GaitOptions {
  std::string run, db = kDefaultDbFile, to;
  int64_t rank = 1, cycles = 1;
  double rate = 0, ramp = 1.0;
};

void AddGaitOptions(CLI::App& cmd, GaitOptions& g, const std::string& to_help) {
  cmd.add_option("run", g.run, "Run id, or output folder of evogait learn")->required();
  AddDbOption(cmd, g.db);
  cmd.add_option("--rank", g.rank, "The K-th best individual (needs a run id)")
      ->capture_default_str();
  cmd.add_option("--to", g.to, to_help);
  cmd.add_option("--rate", g.rate, "Rows per second (default: [hardware] rate_hz, or 50)");
  cmd.add_option("--cycles", g.cycles, "Gait cycles between the ramps")->capture_default_str();
  cmd.add_option("--ramp", g.ramp,
                 "Seconds of each ramp (0: none; default the run's episode.ramp, or 1)");
}

ServoExportOptions ExportOptionsOf(const RecordedRun& run, const CLI::App& cmd,
                                   const GaitOptions& g, const std::string& to) {
  if (cmd.count("--rate") > 0 && !(g.rate > 0)) {
    throw std::invalid_argument(fmt::format("--rate must be in (0, 1000] Hz, got {}", g.rate));
  }
  if (g.cycles < 1 || g.cycles > 10000) {
    throw std::invalid_argument(fmt::format("--cycles must be in [1, 10000], got {}", g.cycles));
  }
  ServoExportOptions options;
  options.to = to;
  options.rate_hz = g.rate;
  options.cycles = static_cast<int>(g.cycles);
  // The run's own start-up ramp when it learned with one: hardware starts as simulation did.
  const double run_ramp = run.resolved.setup.task.episode.ramp;
  options.ramp_s = cmd.count("--ramp") > 0 || !(run_ramp > 0) ? g.ramp : run_ramp;
  return options;
}

void AddServoPlay(CLI::App& servo, int& status) {
  struct Options {
    GaitOptions gait;
    std::string port;
    int baud = 0;
    bool dry_run = false, json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = servo.add_subcommand(
      "play",
      "Stream a run's best (or --rank K) gait to the servo controller on a serial port, one row "
      "of `servo export` every 1/rate s on absolute deadlines (no drift): the ramp in, --cycles "
      "cycles, the ramp out. Ctrl-C (or SIGTERM) ramps from where the gait is back to the "
      "standing pose before it exits (status 130). dynamixel2 servos get their torque switched "
      "on first (a Sync Write of Torque Enable). --dry-run prints each row's time and bytes "
      "instead, at once.");
  AddGaitOptions(*cmd, o->gait,
                 "ssc32 or dynamixel2 (default: the robot's [hardware] protocol; pwm robots "
                 "through an SSC-32)");
  cmd->add_option("--port", o->port, "The serial device (e.g. /dev/ttyUSB0)");
  cmd->add_option("--baud", o->baud, "Baud rate (default: [hardware] baud, or 115200)");
  cmd->add_flag("--dry-run", o->dry_run, "Print what would be sent, with times; open no port");
  cmd->add_flag("--json", o->json, "Print the timing as one JSON object at the end");
  cmd->footer(
      "Examples:\n"
      "  # what would be sent, with times, without a port\n"
      "  evogait servo play 3 --dry-run\n"
      "  # run 3's best gait on the servo controller at /dev/ttyUSB0, four cycles\n"
      "  evogait servo play 3 --port /dev/ttyUSB0 --cycles 4");
  cmd->callback([o, cmd, &status] {
    const RecordedRun run = LoadRunWithBest(o->gait.run, o->gait.db, o->gait.rank);
    const Robot& robot = run.resolved.robot();
    std::string to = cmd->count("--to") > 0 ? o->gait.to : DefaultServoFormat(robot);
    if (to == "pwm") to = "ssc32";  // an SSC-32 generates hobby servos' PWM
    if (to != "ssc32" && to != "dynamixel2") {
      throw std::invalid_argument(fmt::format(
          "--to must be ssc32 or dynamixel2 for a serial line, got '{}' (robot '{}' has {})", to,
          robot.name(),
          robot.hardware().protocol.empty() ? "no [hardware]" : robot.hardware().protocol));
    }
    const ServoExportOptions options = ExportOptionsOf(run, *cmd, o->gait, to);
    const ServoSamples samples = GaitSamples(run.resolved, run.record.best->genome, options);
    // The format is checked on the first row, before any port is opened.
    EncodeServoRow(robot, to, samples.rad.front(), samples.dt);
    std::unique_ptr<SerialPort> port;
    if (!o->dry_run) {
      if (o->port.empty()) throw std::invalid_argument("servo play: give --port DEV or --dry-run");
      const int baud = o->baud > 0                 ? o->baud
                       : robot.hardware().baud > 0 ? robot.hardware().baud
                                                   : 115200;
      port = std::make_unique<SerialPort>(o->port, baud);
    }
    // Dynamixels move only with their torque on.
    const std::vector<uint8_t> start = ServoStartBytes(robot, to);
    if (!start.empty()) {
      if (port) {
        port->Write(start);
      } else {
        std::cout << fmt::format("start {:02X}\n", fmt::join(start, " "));
      }
    }
    SignalGuard guard;
    const PlayStats stats = PlayServoRows(
        samples, options.ramp_s,
        [&](size_t, double t, const std::vector<double>& row) {
          const std::vector<uint8_t> bytes = EncodeServoRow(robot, to, row, samples.dt);
          if (port) {
            port->Write(bytes);
          } else if (to == "ssc32") {
            std::cout << fmt::format("{:.6f} {}\n", t, std::string(bytes.begin(), bytes.end() - 1));
          } else {
            std::cout << fmt::format("{:.6f} {:02X}\n", t, fmt::join(bytes, " "));
          }
        },
        [] { return SignalGuard::requested(); }, /*paced=*/!o->dry_run);
    std::cerr << fmt::format(
        "{} {} rows ({}) at {:.2f} Hz in {:.2f} s; lateness p50 {:.3f} ms, p99 {:.3f} ms, max "
        "{:.3f} ms{}{}\n",
        o->dry_run ? "printed" : "sent", stats.rows, to, 1 / samples.dt, stats.wall_s,
        stats.p50_late_ms, stats.p99_late_ms, stats.max_late_ms,
        o->dry_run || stats.realtime
            ? ""
            : " (normal priority: real-time scheduling needs root, CAP_SYS_NICE or an rtprio "
              "limit; a loaded machine may delay rows)",
        stats.stopped ? "; stopped: ramped back to standing" : "");
    if (o->json) {
      std::cout << nlohmann::json{{"rows", stats.rows},
                                  {"to", to},
                                  {"rate_hz", 1 / samples.dt},
                                  {"stopped", stats.stopped},
                                  {"p50_late_ms", stats.p50_late_ms},
                                  {"p99_late_ms", stats.p99_late_ms},
                                  {"max_late_ms", stats.max_late_ms},
                                  {"realtime", stats.realtime},
                                  {"wall_s", stats.wall_s}}
                       .dump(2)
                << "\n";
    }
    status = stats.stopped ? 130 : 0;
  });
}

void AddServoEmulate(CLI::App& servo, int& status) {
  struct Options {
    RobotChoice robot;
    std::string to;
    double seconds = 10;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = servo.add_subcommand(
      "emulate",
      "Hardware in the loop without hardware: open a pseudo-terminal (its path on stderr) that "
      "speaks the robot's servo protocol (ssc32, pwm robots through an SSC-32, or dynamixel2) "
      "and drive the MuJoCo robot with what arrives there, in lockstep with the wall clock, "
      "from the standing pose: SSC-32 group moves over their T time, Dynamixel Sync Writes of "
      "Goal Position at once, pings answered as an MX-28 does. Then report the commands, the "
      "distance walked, falls and the commands' timing. `servo play RUN --port PATH` into it "
      "is the whole path of a gait to the servos.");
  AddRobotChoice(*cmd, o->robot, "--robot");
  cmd->add_option("--to", o->to, "ssc32 or dynamixel2 (default: the robot's [hardware] protocol)");
  cmd->add_option("--seconds", o->seconds, "How long to run, s (default 10, at most 3600)")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "Print the report as one JSON object");
  cmd->footer(
      "Examples:\n"
      "  # a pseudo-terminal speaking the quadruped's servo protocol for 60 s\n"
      "  evogait servo emulate --robot quadruped --seconds 60\n"
      "  # then, in another terminal, play a gait into it (its path is printed)\n"
      "  evogait servo play 3 --port /dev/pts/5");
  cmd->callback([o, cmd, &status] {
    const std::shared_ptr<const Robot> robot =
        LoadChosenRobot(o->robot, "servo emulate", "--robot");
    const std::string to = cmd->count("--to") > 0 ? o->to : robot->hardware().protocol;
    if (!(o->seconds > 0 && o->seconds <= 3600)) {
      throw std::invalid_argument(
          fmt::format("--seconds must be in (0, 3600] (an hour), got {}", o->seconds));
    }
    ServoEmulator emulator(robot, to);
    std::cerr << "servo emulate: listening on " << emulator.port() << std::endl;
    SignalGuard guard;
    const EmulateReport r = emulator.Run(o->seconds, [] { return SignalGuard::requested(); });
    std::cerr << fmt::format(
        "servo emulate: {} commands ({} refused), {:.2f} s, {:.3f} m forward ({:.3f} m/s), "
        "fell: {}; between commands p50 {:.2f} ms, jitter p99 {:.2f} ms\n",
        r.commands, r.bad, r.seconds, r.distance_m, r.speed_mps, r.fell ? "yes" : "no",
        r.p50_interval_ms, r.p99_jitter_ms);
    if (o->json) std::cout << r.ToJson().dump(2) << "\n";
    status = SignalGuard::requested() ? 130 : 0;
  });
}

}  // namespace

void AddServo(CLI::App& app, int& status) {
  CLI::App* servo = app.add_subcommand(
      "servo", "From simulation to the servos: a recorded gait for the robot's servo controller");
  servo->require_subcommand(1);
  AddServoPlay(*servo, status);
  AddServoEmulate(*servo, status);
  struct Options {
    GaitOptions gait;
    std::string out;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = servo->add_subcommand(
      "export",
      "Write a run's best (or --rank K) gait for its servos: one exactly loopable cycle at the "
      "servo rate (--cycles unrolled), a start-up ramp from the standing pose into it and a "
      "stop ramp back (--ramp), every sample within the joint ranges, the servos' rated speed "
      "and the hard limits of robot.toml [hardware]. --to ssc32: SSC-32 group moves, one line "
      "per sample (#<ch>P<us>...T<ms><cr>); pwm: pulse widths per channel per row (CSV, and "
      "the same table as a C header FILE.h); dynamixel2: Protocol 2.0 Sync Write packets of "
      "Goal Position (binary, and a hex dump FILE.hex); joints-csv: radians with time. A side "
      "file FILE.json counts the clamped and speed-limited samples. Gait parameters outside "
      "their safe regions (seed 003) are clamped into them first, and named.");
  AddGaitOptions(*cmd, o->gait,
                 "ssc32, pwm, dynamixel2 or joints-csv (default: the robot's [hardware] "
                 "protocol; joints-csv without one)");
  cmd->add_option("-o,--out", o->out, "The file to write (default gait.<format>)");
  cmd->add_flag("--json", o->json, "Print the side file's JSON object on stdout");
  cmd->footer(
      "Examples:\n"
      "  # run 3's gait in the robot's own servo protocol\n"
      "  evogait servo export 3\n"
      "  # joint angles as CSV, 100 rows a second, from a learn output folder\n"
      "  evogait servo export evogait-out --to joints-csv --rate 100 -o gait.csv");
  cmd->callback([o, cmd, &status] {
    const RecordedRun run = LoadRunWithBest(o->gait.run, o->gait.db, o->gait.rank);
    const ServoExportOptions options = ExportOptionsOf(
        run, *cmd, o->gait,
        cmd->count("--to") > 0 ? o->gait.to : DefaultServoFormat(run.resolved.robot()));
    const std::string ext = options.to == "joints-csv" ? "csv"
                            : options.to == "ssc32"    ? "ssc32"
                            : options.to == "pwm"      ? "csv"
                                                       : "bin";
    const std::string out = !o->out.empty() ? o->out : "gait." + ext;
    // Checked before the work: the format, the robot's map, the files.
    const ServoSamples samples = GaitSamples(run.resolved, run.record.best->genome, options);
    ServoExport e = EncodeServoExport(run.resolved.robot(), samples, options);
    std::vector<std::string> written = {out, out + ".json"};
    if (!e.header.empty()) written.push_back(out + ".h");
    if (!e.bytes.empty()) written.push_back(out + ".hex");
    for (const std::string& f : written) {
      try {
        CheckWritable(f);
      } catch (const std::invalid_argument& err) {
        throw std::invalid_argument(fmt::format("--out: {}", err.what()));
      }
    }
    e.report["run_id"] = run.record.id != 0 ? nlohmann::json(run.record.id) : nullptr;
    e.report["rank"] = o->gait.rank;
    e.report["files"] = written;
    if (!e.bytes.empty()) {
      WriteFileAtomically(out, std::string(e.bytes.begin(), e.bytes.end()));
      WriteFileAtomically(out + ".hex", e.text);
    } else {
      WriteFileAtomically(out, e.text);
    }
    if (!e.header.empty()) WriteFileAtomically(out + ".h", e.header);
    WriteFileAtomically(out + ".json", e.report.dump(2) + "\n");
    std::cerr << fmt::format(
        "wrote {} ({}: {} rows at {:.2f} Hz: {} ramping in, {} x {} of the {:.3f} s cycle, {} "
        "ramping out); {} samples clamped (worst {:.3g} rad), {} held to the servo speed\n",
        fmt::join(written, ", "), options.to, samples.rad.size(), 1 / samples.dt, samples.ramp_in,
        samples.cycles, samples.cycle, samples.period, samples.ramp_out, samples.clamped,
        samples.worst_excess, samples.speed_limited);
    for (const ServoSamples::SafeClamp& c : samples.safe_clamped) {
      std::cerr << fmt::format("{} = {:.6g} is outside its safe region: exported as {:.6g}\n",
                               c.name, c.value, c.clamped);
    }
    if (o->json) std::cout << e.report.dump(2) << "\n";
    status = 0;
  });
}

}  // namespace evogait::cli
