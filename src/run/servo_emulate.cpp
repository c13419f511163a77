#include "evogait/run/servo_emulate.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <vector>

#include "evogait/core/stats.hpp"
#include "evogait/servo/dynamixel2.hpp"
#include "evogait/servo/ssc32.hpp"
#include "evogait/sim/episode.hpp"
#include "realtime.hpp"

namespace evogait {
namespace {

using Clock = std::chrono::steady_clock;

// s of silence after which a Dynamixel gives up on a packet's missing rest.
constexpr double kPacketTimeout = 0.1;

// 0 for no values (no command arrived): a report, not an error.
double QuantileOr0(const std::vector<double>& v, double q) {
  return v.empty() ? 0 : Quantile(v, q);
}

// The servo controller: reads the pseudo-terminal at each control step (waiting for the wall
// clock to reach the step's time first) and holds every joint's target, moving it as the
// protocol says.
class Emulated : public GaitController {
 public:
  Emulated(const Robot& robot, const std::string& protocol, int fd,
           const std::function<bool()>& stop, EmulateReport& report)
      : hw_(robot.hardware()),
        dynamixel_(protocol == "dynamixel2"),
        fd_(fd),
        stop_(stop),
        report_(report) {
    const size_t n = robot.joints().size();
    from_.resize(n);
    to_.resize(n);
    for (size_t j = 0; j < n; ++j) from_[j] = to_[j] = robot.joints()[j].standing;
    if (dynamixel_) {
      for (size_t j = 0; j < n; ++j) {
        servos_.emplace_back(static_cast<uint8_t>(hw_.servos[j].channel));
        servos_[j].Set(dynamixel2::kGoalPosition, 4, Ticks(j, to_[j]));
      }
      goal_ = to_;
      speed_.assign(n, 0.0);
    }
    t0_ = Clock::now();
    reader_ = std::thread([this] { Read(); });
  }
  ~Emulated() override {
    done_ = true;
    reader_.join();
  }
  Emulated(const Emulated&) = delete;
  Emulated& operator=(const Emulated&) = delete;

  void Targets(const SensorReadings& s, std::span<double> targets) override {
    // Lockstep: simulated time does not run ahead of the wall clock.
    std::this_thread::sleep_until(
        t0_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s.time)));
    if (stop_ && stop_()) throw EpisodeInterrupted();
    std::vector<Chunk> chunks;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      chunks.swap(chunks_);
    }
    // What a Read answers: the joints where they are now (only when something arrived).
    if (dynamixel_ && !chunks.empty()) {
      for (size_t j = 0; j < servos_.size(); ++j)
        servos_[j].Set(dynamixel2::kPresentPosition, 4, Ticks(j, s.q[j]));
    }
    for (const Chunk& c : chunks) {
      last_byte_ = s.time;
      arrival_ = c.t;
      if (dynamixel_) {
        Dynamixel({reinterpret_cast<const uint8_t*>(c.bytes.data()), c.bytes.size()});
      } else {
        for (const ssc32::Command& command : ssc32_.Feed(c.bytes)) Ssc32(command, s.time);
      }
    }
    // Protocol 2.0 servos drop a packet whose rest does not follow within their timeout.
    if (dynamixel_ && dxl_.pending() > 0 && s.time - last_byte_ > kPacketTimeout) {
      dxl_.DropPending();
    }
    report_.bad = ssc32_.bad_lines() + dxl_.crc_errors() + dxl_.bad_packets();
    if (dynamixel_) Profile(s.time - last_step_);
    last_step_ = s.time;
    const double x = Progress(s.time);
    for (size_t j = 0; j < targets.size(); ++j) targets[j] = from_[j] + x * (to_[j] - from_[j]);
  }

 private:
  // How far the move under way is at time t: 0 at its start, 1 from its T on.
  double Progress(double t) const {
    return move_s_ > 0 ? std::clamp((t - since_) / move_s_, 0.0, 1.0) : 1.0;
  }
  // Timestamps what arrives on the line as it arrives, for the control steps to take: the
  // arrival times are the line's, not the control step's.
  void Read() {
    const run_internal::ScopedRealtime realtime(41);
    pollfd p{fd_, POLLIN, 0};
    char buf[4096];
    while (!done_) {
      if (::poll(&p, 1, 5) <= 0) continue;
      const ssize_t n = ::read(fd_, buf, sizeof buf);
      if (n <= 0) continue;
      const double t = std::chrono::duration<double>(Clock::now() - t0_).count();
      std::lock_guard<std::mutex> lock(mutex_);
      chunks_.push_back({t, std::string(buf, static_cast<size_t>(n))});
    }
  }
  void Arrived() {
    if (report_.commands > 0) intervals_.push_back(1000 * (arrival_ - last_));
    last_ = arrival_;
    report_.arrivals_s.push_back(arrival_);
    ++report_.commands;
  }
  // An angle as the servo's position in ticks (a Present Position), within its limits.
  uint32_t Ticks(size_t j, double rad) const {
    return static_cast<uint32_t>(static_cast<int32_t>(std::lround(hw_.Command(j, rad))));
  }
  int JointOf(int channel) const {
    for (size_t j = 0; j < hw_.servos.size(); ++j) {
      if (hw_.servos[j].channel == channel) return static_cast<int>(j);
    }
    return -1;
  }
  // A group move: every servo named starts from where it is and arrives after T.
  void Ssc32(const ssc32::Command& c, double t) {
    if (c.pulses.empty()) return;
    const double x = Progress(t);
    for (size_t j = 0; j < from_.size(); ++j) {
      from_[j] = from_[j] + x * (to_[j] - from_[j]);
      to_[j] = from_[j];
    }
    for (const ssc32::Pulse& p : c.pulses) {
      const int j = JointOf(p.channel);
      if (j >= 0) to_[static_cast<size_t>(j)] = hw_.Angle(static_cast<size_t>(j), p.us);
    }
    since_ = t;
    move_s_ = c.time_ms ? *c.time_ms / 1000.0 : 0;
    Arrived();
  }
  // Dynamixel: every servo of the map keeps its control table and answers for itself; a goal
  // written (Write or Sync Write) is followed through the servo's velocity profile.
  void Dynamixel(std::span<const uint8_t> bytes) {
    for (const dynamixel2::ParsedPacket& p : dxl_.Feed(bytes)) {
      bool moved = false;
      for (size_t j = 0; j < servos_.size(); ++j) {
        bool wrote = false;
        const std::vector<uint8_t> status = servos_[j].Handle(p, &wrote);
        if (!status.empty() && ::write(fd_, status.data(), status.size()) > 0) {
          ++report_.answered;
        }
        // A write that covers Goal Position is a command.
        if (wrote && servos_[j].LastWriteCovers(dynamixel2::kGoalPosition)) {
          goal_[j] =
              hw_.Angle(j, static_cast<int32_t>(servos_[j].Get(dynamixel2::kGoalPosition, 4)));
          moved = true;
        }
      }
      if (moved) Arrived();
    }
  }
  // Each servo's set point one control step of `dt` on towards its goal: at once without a
  // profile, else at most Profile Velocity and, with Profile Acceleration, a trapezoid that
  // brakes to arrive at rest (the MX-28's velocity-based profile).
  void Profile(double dt) {
    constexpr double kRpm = 0.229 * 2 * std::numbers::pi / 60;       // rad/s per unit
    constexpr double kRpm2 = 214.577 * 2 * std::numbers::pi / 3600;  // rad/s^2 per unit
    for (size_t j = 0; j < servos_.size(); ++j) {
      const double v_max = servos_[j].Get(dynamixel2::kProfileVelocity, 4) * kRpm;
      const double a_max = servos_[j].Get(dynamixel2::kProfileAcceleration, 4) * kRpm2;
      const double d = goal_[j] - to_[j];
      if (!(v_max > 0) || dt == 0) {
        to_[j] = goal_[j];
        speed_[j] = 0;
        continue;
      }
      double want = std::copysign(v_max, d);
      if (a_max > 0) {
        want = std::copysign(std::min(v_max, std::sqrt(2 * a_max * std::abs(d))), d);
        want = std::clamp(want, speed_[j] - a_max * dt, speed_[j] + a_max * dt);
      }
      const double step = want * dt;
      if (step * d >= 0 && std::abs(step) >= std::abs(d)) {
        to_[j] = goal_[j];
        speed_[j] = 0;
      } else {
        to_[j] += step;
        speed_[j] = want;
      }
      from_[j] = to_[j];
    }
  }

 public:
  std::vector<double> intervals_;

 private:
  const HardwareMap& hw_;
  bool dynamixel_;
  int fd_;
  const std::function<bool()>& stop_;
  EmulateReport& report_;
  Clock::time_point t0_;
  ssc32::Parser ssc32_;
  dynamixel2::Parser dxl_;
  std::vector<double> from_, to_;
  std::vector<dynamixel2::ServoTable> servos_;  // Dynamixel: one per joint of the map
  std::vector<double> goal_, speed_;            // Dynamixel: each servo's goal and profile speed
  double since_ = 0, move_s_ = 0, last_ = 0;
  double last_byte_ = 0;  // s, when the last byte arrived
  double last_step_ = 0;  // s, the previous control step
  double arrival_ = 0;    // s, when the bytes being parsed arrived
  struct Chunk {
    double t;  // s since t0_
    std::string bytes;
  };
  std::mutex mutex_;
  std::vector<Chunk> chunks_;  // read, not yet parsed
  std::atomic<bool> done_{false};
  std::thread reader_;
};

}  // namespace

ScheduleLateness LatenessAgainstSchedule(const std::vector<double>& arrivals_s, double dt) {
  ScheduleLateness out;
  if (arrivals_s.empty() || !(dt > 0)) return out;
  double start = arrivals_s[0];
  for (size_t k = 0; k < arrivals_s.size(); ++k) {
    start = std::min(start, arrivals_s[k] - static_cast<double>(k) * dt);
  }
  std::vector<double> late;
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (size_t k = 0; k < arrivals_s.size(); ++k) {
    const double t = static_cast<double>(k) * dt;
    const double l = 1000 * (arrivals_s[k] - t - start);
    late.push_back(l);
    st += t;
    sl += l;
    stt += t * t;
    stl += t * l;
  }
  const double n = static_cast<double>(late.size());
  const double var = stt - st * st / n;
  if (var > 0) out.drift_ms_per_min = 60 * (stl - st * sl / n) / var;
  out.max_ms = *std::max_element(late.begin(), late.end());
  out.p50_ms = QuantileOr0(late, 0.5);
  out.p99_ms = QuantileOr0(late, 0.99);
  return out;
}

nlohmann::json EmulateReport::ToJson() const {
  return {{"commands", commands},
          {"bad", bad},
          {"answered", answered},
          {"seconds", seconds},
          {"distance_m", distance_m},
          {"speed_mps", speed_mps},
          {"fell", fell},
          {"p50_interval_ms", p50_interval_ms},
          {"p99_jitter_ms", p99_jitter_ms}};
}

ServoEmulator::ServoEmulator(std::shared_ptr<const Robot> robot, const std::string& protocol)
    : robot_(std::move(robot)), protocol_(protocol == "pwm" ? "ssc32" : protocol) {
  const HardwareMap& hw = robot_->hardware();
  const bool fits = protocol_ == "ssc32"        ? hw.protocol == "ssc32" || hw.protocol == "pwm"
                    : protocol_ == "dynamixel2" ? hw.protocol == "dynamixel2"
                                                : false;
  if (!fits) {
    throw std::invalid_argument(fmt::format(
        "servo emulate: robot '{}' ({}) cannot be driven with {}; ssc32 needs an ssc32 or pwm "
        "[hardware] map, dynamixel2 a dynamixel2 one",
        robot_->name(), hw.protocol.empty() ? "no [hardware]" : hw.protocol, protocol));
  }
  char name[256] = "";
  termios raw{};
  ::cfmakeraw(&raw);
  if (::openpty(&master_, &slave_, name, &raw, nullptr) != 0) {
    throw std::runtime_error("servo emulate: cannot open a pseudo-terminal");
  }
  ::fcntl(master_, F_SETFL, ::fcntl(master_, F_GETFL) | O_NONBLOCK);
  port_ = name;
}

ServoEmulator::~ServoEmulator() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

EmulateReport ServoEmulator::Run(double seconds, const std::function<bool()>& stop) {
  if (!(seconds > 0 && seconds <= 3600)) {
    throw std::invalid_argument(
        fmt::format("--seconds must be in (0, 3600] (an hour), got {}", seconds));
  }
  EmulateReport report;
  EpisodeSettings settings;
  settings.duration = seconds;
  settings.settle = 0;
  settings.stop_on_fall = false;
  settings.control_dt = std::max(robot_->timestep(), 0.002);
  Emulated controller(*robot_, protocol_, master_, stop, report);
  Episode episode(robot_);
  Metrics m;
  try {
    m = episode.Run(controller, settings);
  } catch (const EpisodeInterrupted&) {
    // Stopped early: what was measured so far is not kept by the episode.
  }
  report.distance_m = m.torso_forward;
  report.speed_mps = m.mean_speed;
  report.fell = m.fell;
  report.seconds = m.duration;
  const double median = QuantileOr0(controller.intervals_, 0.5);
  std::vector<double> jitter;
  for (const double i : controller.intervals_) jitter.push_back(std::abs(i - median));
  report.p50_interval_ms = median;
  report.p99_jitter_ms = QuantileOr0(jitter, 0.99);
  return report;
}

}  // namespace evogait
