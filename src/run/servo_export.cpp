#include "evogait/run/servo_export.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "evogait/core/suggest.hpp"
#include "evogait/servo/dynamixel2.hpp"
#include "evogait/servo/ssc32.hpp"
#include "evogait/sim/episode.hpp"

namespace evogait {
namespace {

// Joint j's angle range on the hardware: its [min, max] commands as angles.
std::pair<double, double> HardwareRange(const HardwareMap& hw, size_t j) {
  const double a = hw.Angle(j, hw.servos[j].min), b = hw.Angle(j, hw.servos[j].max);
  return {std::min(a, b), std::max(a, b)};
}

// Refuses a format that is not one, or that the robot's [hardware] cannot take.
void CheckFormat(const Robot& robot, const std::string& to) {
  const std::vector<std::string> formats = ServoFormats();
  if (std::find(formats.begin(), formats.end(), to) == formats.end()) {
    throw std::invalid_argument(fmt::format("--to must be one of {}, got '{}'{}",
                                            fmt::join(formats, ", "), to, DidYouMean(to, formats)));
  }
  const HardwareMap& hw = robot.hardware();
  if (to != "joints-csv") {
    // pwm and ssc32 both speak pulse widths (an SSC-32 makes the PWM of hobby servos).
    const bool us = to == "ssc32" || to == "pwm";
    const bool fits = us ? hw.protocol == "ssc32" || hw.protocol == "pwm" : hw.protocol == to;
    if (!fits) {
      throw std::invalid_argument(
          hw.protocol.empty()
              ? fmt::format("robot '{}' has no [hardware] servo map: add one to its robot.toml "
                            "(docs/robot-toml.md) or export --to joints-csv",
                            robot.name())
              : fmt::format("robot '{}' drives its servos with {} ([hardware]), which cannot "
                            "take --to {}",
                            robot.name(), hw.protocol, to));
    }
  }
}

}  // namespace

std::vector<std::string> ServoFormats() { return {"ssc32", "pwm", "dynamixel2", "joints-csv"}; }

std::string DefaultServoFormat(const Robot& robot) {
  const std::string& p = robot.hardware().protocol;
  return p.empty() || p == "angles" ? "joints-csv" : p;
}

ServoSamples GaitSamples(const ResolvedRun& run, const Genome& genome,
                         const ServoExportOptions& options) {
  const Robot& robot = run.robot();
  const HardwareMap& hw = robot.hardware();
  const double rate = options.rate_hz > 0 ? options.rate_hz : hw.rate_hz > 0 ? hw.rate_hz : 50;
  if (!(rate > 0 && rate <= 1000)) {
    throw std::invalid_argument(fmt::format("--rate must be in (0, 1000] Hz, got {}", rate));
  }
  if (options.cycles < 1 || options.cycles > 10000) {
    throw std::invalid_argument(
        fmt::format("--cycles must be in [1, 10000], got {}", options.cycles));
  }
  if (!(options.ramp_s >= 0 && options.ramp_s <= 60)) {
    throw std::invalid_argument(fmt::format("--ramp must be in [0, 60] s, got {}", options.ramp_s));
  }
  ServoSamples out;
  const SearchSpace& space = run.setup.space;
  Genome safe = genome;
  for (size_t i = 0; i < std::min(safe.size(), space.dim()); ++i) {
    // Only the regions a gait declares: elsewhere the genome plays as it was evaluated.
    if (!space[i].safe_lo && !space[i].safe_hi) continue;
    safe[i] = std::clamp(genome[i], space.SafeLo(i), space.SafeHi(i));
    if (safe[i] != genome[i]) out.safe_clamped.push_back({space[i].name, genome[i], safe[i]});
  }
  std::unique_ptr<GaitController> controller = run.setup.task.gait->Controller(robot, safe);
  out.period = controller->period() > 0 ? controller->period() : 1.0;
  // A whole number of samples per cycle, so that the last joins the first.
  const long n = std::lround(out.period * rate);
  if (n < 2) {
    throw std::invalid_argument(fmt::format(
        "the gait's cycle of {:.3f} s is shorter than two samples at {} Hz (raise --rate)",
        out.period, rate));
  }
  out.dt = out.period / static_cast<double>(n);
  out.cycles = options.cycles;
  const auto& joints = robot.joints();
  const size_t nj = joints.size();

  // Every angle within the joint's range and the hardware's limits.
  auto keep = [&](size_t j, double a) {
    double lo = joints[j].lo, hi = joints[j].hi;
    if (!hw.protocol.empty()) {
      const auto [hlo, hhi] = HardwareRange(hw, j);
      lo = std::max(lo, hlo);
      hi = std::min(hi, hhi);
    }
    const double c = std::clamp(std::isfinite(a) ? a : joints[j].standing, lo, hi);
    if (c != a) {
      ++out.clamped;
      if (std::isfinite(a)) out.worst_excess = std::max(out.worst_excess, std::abs(c - a));
    }
    return c;
  };
  StillSensors sensors(nj, robot.feet().size());
  std::vector<double> targets(nj, 0.0);
  std::vector<std::vector<double>> cycle;
  for (long k = 0; k < n; ++k) {
    controller->Targets(sensors.At(static_cast<double>(k) * out.dt), targets);
    std::vector<double> row(nj);
    for (size_t j = 0; j < nj; ++j) row[j] = keep(j, targets[j]);
    cycle.push_back(std::move(row));
  }
  std::vector<double> standing(nj);
  for (size_t j = 0; j < nj; ++j) standing[j] = keep(j, joints[j].standing);

  // The ramps are the simulated episode's (EpisodeSettings::ramp): the gait runs on in phase
  // while its share grows from the standing pose, so the cycles after the ramp start where the
  // ramp left the phase (still whole cycles: the cycle part loops) and the stop ramp eases the
  // moving gait back out.
  const size_t ramp = static_cast<size_t>(std::lround(options.ramp_s / out.dt));
  const double ramp_s = static_cast<double>(ramp) * out.dt;
  const size_t cycle_n = cycle.size();
  auto eased = [&](size_t phase, double x) {
    std::vector<double> row(nj);
    const std::vector<double>& gait = cycle[phase % cycle_n];
    for (size_t j = 0; j < nj; ++j) row[j] = standing[j] + x * (gait[j] - standing[j]);
    return row;
  };
  for (size_t i = 0; i < ramp; ++i) {
    out.rad.push_back(eased(i, RampShare(static_cast<double>(i) * out.dt, ramp_s)));
  }
  const size_t gait_rows = cycle_n * static_cast<size_t>(options.cycles);
  for (size_t i = ramp; i < ramp + gait_rows; ++i) out.rad.push_back(cycle[i % cycle_n]);
  for (size_t i = 1; i <= ramp; ++i) {
    out.rad.push_back(
        eased(ramp + gait_rows + i - 1, 1 - RampShare(static_cast<double>(i) * out.dt, ramp_s)));
  }
  out.ramp_in = ramp;
  out.cycle = cycle.size();
  out.ramp_out = ramp;

  // No faster than the servo turns (robot.toml [servo] speed_dps).
  for (size_t r = 1; r < out.rad.size(); ++r) {
    for (size_t j = 0; j < nj; ++j) {
      if (!(joints[j].speed > 0)) continue;
      const double step = joints[j].speed * out.dt;
      const double d = out.rad[r][j] - out.rad[r - 1][j];
      if (std::abs(d) > step) {
        out.rad[r][j] = out.rad[r - 1][j] + std::copysign(step, d);
        ++out.speed_limited;
      }
    }
  }
  return out;
}

namespace {

// EncodeServoRow once the format is known to fit the robot.
std::vector<uint8_t> RowBytes(const Robot& robot, const std::string& to,
                              const std::vector<double>& rad, double dt) {
  const HardwareMap& hw = robot.hardware();
  if (to == "ssc32") {
    std::vector<std::pair<int, int>> pulses;
    for (size_t j = 0; j < rad.size(); ++j) {
      pulses.emplace_back(hw.servos[j].channel,
                          static_cast<int>(std::lround(hw.Command(j, rad[j]))));
    }
    const std::string line =
        ssc32::GroupMove(pulses, static_cast<int>(std::max(1L, std::lround(dt * 1000))));
    return {line.begin(), line.end()};
  }
  if (to == "dynamixel2") {
    std::vector<std::pair<uint8_t, int32_t>> goals;
    for (size_t j = 0; j < rad.size(); ++j) {
      goals.emplace_back(static_cast<uint8_t>(hw.servos[j].channel),
                         static_cast<int32_t>(std::lround(hw.Command(j, rad[j]))));
    }
    return dynamixel2::SyncWriteGoalPosition(goals);
  }
  throw std::invalid_argument(
      fmt::format("--to {}: a serial line takes ssc32 or dynamixel2 commands", to));
}

}  // namespace

std::vector<uint8_t> EncodeServoRow(const Robot& robot, const std::string& to,
                                    const std::vector<double>& rad, double dt) {
  CheckFormat(robot, to);
  return RowBytes(robot, to, rad, dt);
}

std::vector<uint8_t> ServoStartBytes(const Robot& robot, const std::string& to) {
  CheckFormat(robot, to);
  if (to != "dynamixel2") return {};
  std::vector<std::pair<uint8_t, uint32_t>> on;
  for (const HardwareServo& s : robot.hardware().servos) {
    on.emplace_back(static_cast<uint8_t>(s.channel), 1);
  }
  return dynamixel2::SyncWrite(dynamixel2::kTorqueEnable, 1, on);
}

ServoExport EncodeServoExport(const Robot& robot, const ServoSamples& samples,
                              const ServoExportOptions& options) {
  CheckFormat(robot, options.to);
  const HardwareMap& hw = robot.hardware();
  const auto& joints = robot.joints();
  ServoExport out;
  const double dt = samples.dt;
  auto command = [&](size_t j, double rad) { return std::lround(hw.Command(j, rad)); };
  if (options.to == "joints-csv") {
    std::vector<std::string> names;
    for (const ActuatedJoint& j : joints) names.push_back(j.name);
    out.text = fmt::format("t,{}\n", fmt::join(names, ","));
    for (size_t r = 0; r < samples.rad.size(); ++r) {
      out.text += fmt::format("{:.6f}", static_cast<double>(r) * dt);
      for (const double a : samples.rad[r]) out.text += fmt::format(",{:.6f}", a);
      out.text += "\n";
    }
  } else if (options.to == "ssc32") {
    for (const std::vector<double>& row : samples.rad) {
      const std::vector<uint8_t> line = RowBytes(robot, "ssc32", row, dt);
      out.text.append(line.begin(), line.end());
    }
  } else if (options.to == "pwm") {
    std::vector<std::string> channels;
    for (const HardwareServo& s : hw.servos) channels.push_back(fmt::format("ch{}", s.channel));
    out.text = fmt::format("t_ms,{}\n", fmt::join(channels, ","));
    out.header = fmt::format(
        "// evogait servo export: pulse widths (us) per channel, one row every {:.3f} ms; the\n"
        "// rows ramp in from standing ({} rows), play {} cycle(s) of {} rows, and ramp out ({}).\n"
        "#pragma once\n#include <stdint.h>\n\n",
        dt * 1000, samples.ramp_in, samples.cycles, samples.cycle, samples.ramp_out);
    out.header += fmt::format("#define EVOGAIT_PWM_ROWS {}\n#define EVOGAIT_PWM_CHANNELS {}\n",
                              samples.rad.size(), hw.servos.size());
    out.header += fmt::format("#define EVOGAIT_PWM_ROW_US {}\n", std::lround(dt * 1e6));
    out.header += "static const uint8_t evogait_pwm_channel[EVOGAIT_PWM_CHANNELS] = {";
    for (size_t j = 0; j < hw.servos.size(); ++j) {
      out.header += fmt::format("{}{}", j ? ", " : "", hw.servos[j].channel);
    }
    out.header +=
        "};\nstatic const uint16_t evogait_pwm[EVOGAIT_PWM_ROWS][EVOGAIT_PWM_CHANNELS] = {\n";
    for (size_t r = 0; r < samples.rad.size(); ++r) {
      out.text += fmt::format("{:.3f}", static_cast<double>(r) * dt * 1000);
      out.header += "  {";
      for (size_t j = 0; j < samples.rad[r].size(); ++j) {
        const long us = command(j, samples.rad[r][j]);
        out.text += fmt::format(",{}", us);
        out.header += fmt::format("{}{}", j ? ", " : "", us);
      }
      out.text += "\n";
      out.header += "},\n";
    }
    out.header += "};\n";
  } else {  // dynamixel2
    for (size_t r = 0; r < samples.rad.size(); ++r) {
      const std::vector<uint8_t> packet = RowBytes(robot, "dynamixel2", samples.rad[r], dt);
      out.bytes.insert(out.bytes.end(), packet.begin(), packet.end());
      out.text += fmt::format("{:.6f}", static_cast<double>(r) * dt);
      for (const uint8_t b : packet) out.text += fmt::format(" {:02X}", b);
      out.text += "\n";
    }
  }
  out.report = {{"to", options.to},
                {"robot", robot.name()},
                {"rate_hz", 1 / dt},
                {"dt_s", dt},
                {"period_s", samples.period},
                {"rows", samples.rad.size()},
                {"ramp_in_rows", samples.ramp_in},
                {"cycle_rows", samples.cycle},
                {"cycles", samples.cycles},
                {"ramp_out_rows", samples.ramp_out},
                {"clamped_samples", samples.clamped},
                {"worst_excess_rad", samples.worst_excess},
                {"speed_limited_samples", samples.speed_limited}};
  nlohmann::json safe = nlohmann::json::array();
  for (const ServoSamples::SafeClamp& c : samples.safe_clamped) {
    safe.push_back({{"parameter", c.name}, {"value", c.value}, {"exported", c.clamped}});
  }
  out.report["safe_clamped_parameters"] = safe;
  return out;
}

}  // namespace evogait
