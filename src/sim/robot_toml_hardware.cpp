// robot.toml's [hardware]: the servo map that turns joint angles into the commands of the
// robot's servo controller (an SSC-32 for seed 001's BRAT, 50 Hz hobby PWM for seed 000's
// quadruped, Dynamixel Protocol 2.0 for seed 002's DARwIn-OP, an angle table for seed 003's
// AIBO, whose servo protocol is not public).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "evogait/core/suggest.hpp"
#include "toml_reader.hpp"

namespace evogait {
namespace {

struct Protocol {
  const char* name;
  const char* unit;
  double lo, hi;           // the commands it can carry
  int max_channel;         // -1: no channels
  std::vector<int> bauds;  // empty: not a serial line
  double max_rate_hz;
};

const std::vector<Protocol>& Protocols() {
  static const std::vector<Protocol> kAll = {
      // SSC-32 manual: 500-2500 µs, 32 channels, 2400/9600/38400/115200 baud.
      {"ssc32", "us", 500, 2500, 31, {2400, 9600, 38400, 115200}, 500},
      // Hobby servos on PWM: one pulse per frame, 50 Hz (seed 000's Propeller).
      {"pwm", "us", 500, 2500, 31, {}, 50},
      // Dynamixel Protocol 2.0, position mode: 0-4095 over a turn, IDs 0-252.
      {"dynamixel2",
       "ticks",
       0,
       4095,
       252,
       {9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000},
       1000},
      {"angles", "deg", -360, 360, -1, {}, 1000},
  };
  return kAll;
}

const Protocol* FindProtocol(const std::string& name) {
  for (const Protocol& p : Protocols()) {
    if (name == p.name) return &p;
  }
  return nullptr;
}

}  // namespace

std::vector<std::string> HardwareProtocols() {
  std::vector<std::string> names;
  for (const Protocol& p : Protocols()) names.emplace_back(p.name);
  return names;
}

std::string HardwareMap::unit() const {
  const Protocol* p = FindProtocol(protocol);
  return p ? p->unit : "";
}

double HardwareMap::Command(size_t j, double rad, bool* clamped) const {
  const HardwareServo& s = servos.at(j);
  const double raw = s.zero + s.direction * s.per_rad * rad;
  const double c = std::clamp(std::isfinite(raw) ? raw : s.zero, s.min, s.max);
  if (clamped) *clamped = c != raw;
  return c;
}

double HardwareMap::Angle(size_t j, double command) const {
  const HardwareServo& s = servos.at(j);
  return (std::clamp(command, s.min, s.max) - s.zero) / (s.direction * s.per_rad);
}

namespace sim {

HardwareMap ReadHardware(const toml::table& root, const TomlReader& r,
                         const std::vector<ActuatedJoint>& joints) {
  HardwareMap map;
  const toml::node* hn = root.get("hardware");
  if (!hn) return map;
  const toml::table* t = hn->as_table();
  if (!t) r.Fail("'hardware' must be a table", hn);
  r.CheckKeys(*t, "hardware", {"protocol", "baud", "rate_hz", "source", "servo"});
  map.protocol = r.String(*t, "hardware", "protocol", true);
  const Protocol* p = FindProtocol(map.protocol);
  if (!p) {
    r.Fail(fmt::format("[hardware] protocol '{}' is not one of {}{}", map.protocol,
                       fmt::join(HardwareProtocols(), ", "),
                       DidYouMean(map.protocol, HardwareProtocols())),
           t->get("protocol"));
  }
  map.source = r.String(*t, "hardware", "source", false);
  const double baud = r.Number(*t, "hardware", "baud", 0);
  if (p->bauds.empty()) {
    if (t->get("baud"))
      r.Fail("[hardware] " + map.protocol + " is no serial line: no 'baud'", t->get("baud"));
  } else {
    if (std::find(p->bauds.begin(), p->bauds.end(), baud) == p->bauds.end()) {
      r.Fail(fmt::format("[hardware] baud must be one of {} for {}, got {}",
                         fmt::join(p->bauds, ", "), map.protocol, baud),
             t->get("baud"));
    }
    map.baud = static_cast<int>(baud);
  }
  map.rate_hz = r.Number(*t, "hardware", "rate_hz", 50);
  if (!(map.rate_hz > 0 && map.rate_hz <= p->max_rate_hz)) {
    r.Fail(fmt::format("[hardware] rate_hz must be in (0, {}] for {}, got {}", p->max_rate_hz,
                       map.protocol, map.rate_hz),
           t->get("rate_hz"));
  }

  const toml::table* st = t->get("servo") ? t->get("servo")->as_table() : nullptr;
  if (!st) r.Fail("[hardware] needs a [hardware.servo.JOINT] table for every servo", hn);
  map.servos.assign(joints.size(), HardwareServo{});
  std::vector<bool> given(joints.size(), false);
  std::vector<int> channels;
  std::vector<std::string> names;
  for (const ActuatedJoint& j : joints) names.push_back(j.name);
  for (auto&& [key, value] : *st) {
    const std::string name(key.str());
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      r.Fail(fmt::format("[hardware.servo] '{}' is not a servo of the robot{}", name,
                         DidYouMean(name, names)),
             &value);
    }
    const size_t i = static_cast<size_t>(it - names.begin());
    const toml::table* vt = value.as_table();
    if (!vt) r.Fail("[hardware.servo] '" + name + "' must be a table", &value);
    const std::string where = "hardware.servo." + name;
    r.CheckKeys(*vt, where, {"channel", "zero", "per_rad", "direction", "min", "max"});
    HardwareServo& s = map.servos[i];
    given[i] = true;
    auto in_range = [&](const char* k, double v) {
      if (!(v >= p->lo && v <= p->hi)) {
        r.Fail(fmt::format("[{}] {} must be in [{}, {}] {} for {}, got {}", where, k, p->lo, p->hi,
                           p->unit, map.protocol, v),
               vt->get(k));
      }
      return v;
    };
    if (p->max_channel >= 0) {
      const double ch = r.Number(*vt, where, "channel", -1);
      if (!(ch >= 0 && ch <= p->max_channel && ch == std::floor(ch))) {
        r.Fail(fmt::format("[{}] channel must be an integer in [0, {}] for {}, got {}", where,
                           p->max_channel, map.protocol, ch),
               vt->get("channel") ? vt->get("channel") : &value);
      }
      s.channel = static_cast<int>(ch);
      if (std::find(channels.begin(), channels.end(), s.channel) != channels.end()) {
        r.Fail(fmt::format("[{}] channel {} is another servo's too", where, s.channel),
               vt->get("channel"));
      }
      channels.push_back(s.channel);
    } else if (vt->get("channel")) {
      r.Fail("[" + where + "] " + map.protocol + " has no channels", vt->get("channel"));
    }
    s.min = in_range("min", r.Number(*vt, where, "min", p->lo));
    s.max = in_range("max", r.Number(*vt, where, "max", p->hi));
    if (!(s.min < s.max)) {
      r.Fail(fmt::format("[{}] min {} must be below max {}", where, s.min, s.max), vt->get("min"));
    }
    s.zero = r.Number(*vt, where, "zero", std::nan(""));
    if (!(s.zero >= s.min && s.zero <= s.max)) {
      r.Fail(fmt::format("[{}] zero (the command at angle 0) must be in [min, max] = [{}, {}], "
                         "got {}",
                         where, s.min, s.max, s.zero),
             vt->get("zero") ? vt->get("zero") : &value);
    }
    s.per_rad = r.Number(*vt, where, "per_rad", 0);
    if (!(s.per_rad > 0)) {
      r.Fail(fmt::format("[{}] per_rad ({} per radian) must be > 0, got {}", where, p->unit,
                         s.per_rad),
             vt->get("per_rad") ? vt->get("per_rad") : &value);
    }
    const double dir = r.Number(*vt, where, "direction", 1);
    if (dir != 1 && dir != -1) {
      r.Fail(fmt::format("[{}] direction must be 1 or -1, got {}", where, dir),
             vt->get("direction"));
    }
    s.direction = static_cast<int>(dir);
  }
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!given[i]) {
      r.Fail(fmt::format("[hardware] servo '{}' has no [hardware.servo.{}]: every servo needs "
                         "one",
                         joints[i].name, joints[i].name),
             hn);
    }
  }
  return map;
}

}  // namespace sim
}  // namespace evogait
