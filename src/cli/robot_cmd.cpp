// `evogait robot check`: what evogait reads of a robot, or infers of a bare model.
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/eval/stand.hpp"
#include "evogait/run/config.hpp"
#include "evogait/sim/robot.hpp"
#include "evogait/sim/robot_folder.hpp"

namespace evogait::cli {

namespace {

std::string Name(const mjModel* m, int type, int id) {
  const char* n = mj_id2name(m, type, id);
  return n ? n : fmt::format("#{}", id);
}

// Angles in degrees for hinges, lengths in m for slides.
double Shown(const mjModel* m, const ActuatedJoint& j, double v) {
  return m->jnt_type[j.joint_id] == mjJNT_HINGE ? v * 180 / std::numbers::pi : v;
}

// What a user should look at before learning: each line names the part and what to do.
std::vector<std::string> Warnings(const Robot& r) {
  std::vector<std::string> w;
  const mjModel* m = r.model();
  for (const std::string& note : r.model_notes()) {
    if (note.rfind("warning: ", 0) == 0) w.push_back(note.substr(9));
  }
  if (r.standing_source() == "qpos0") {
    w.push_back(
        "standing pose: qpos0 (no keyframe): `learn --model` searches one first; `evogait stand` "
        "shows it");
  }
  for (const ActuatedJoint& j : r.joints()) {
    const double span = j.hi - j.lo;
    if (span > 0 && std::min(j.standing - j.lo, j.hi - j.standing) < 0.02 * span) {
      w.push_back(
          fmt::format("joint '{}' stands at an end of its range ({:.1f} in [{:.1f}, {:.1f}])",
                      j.name, Shown(m, j, j.standing), Shown(m, j, j.lo), Shown(m, j, j.hi)));
    }
    if (!(j.torque > 0)) {
      w.push_back(
          fmt::format("joint '{}' has no torque limit: its servo is as strong as needed", j.name));
    }
  }
  if (r.mirror().empty()) {
    w.push_back("no mirror pairs: symmetric gaits search every joint on its own");
  }
  if (r.accelerometer_adr() < 0 || r.gyro_adr() < 0) {
    w.push_back("no accelerometer or gyro in the model: evogait's own IMU at the torso's origin");
  }
  return w;
}

nlohmann::json CheckJson(const Robot& r) {
  const mjModel* m = r.model();
  nlohmann::json joints = nlohmann::json::array();
  for (const ActuatedJoint& j : r.joints()) {
    joints.push_back({{"name", j.name},
                      {"lo", j.lo},
                      {"hi", j.hi},
                      {"standing", j.standing},
                      {"torque_nm", j.torque},
                      {"speed", j.speed},
                      {"hinge", m->jnt_type[j.joint_id] == mjJNT_HINGE}});
  }
  nlohmann::json legs = nlohmann::json::array();
  for (const Leg& leg : r.legs()) {
    nlohmann::json names = nlohmann::json::array();
    for (int i : leg.joints) names.push_back(r.joints()[i].name);
    legs.push_back({{"name", leg.name},
                    {"joints", names},
                    {"foot", leg.foot >= 0 ? Name(m, mjOBJ_GEOM, r.feet()[leg.foot]) : ""}});
  }
  nlohmann::json mirror = nlohmann::json::array();
  for (const MirrorPair& p : r.mirror()) {
    mirror.push_back(
        {{"left", r.joints()[p.left].name}, {"right", r.joints()[p.right].name}, {"sign", p.sign}});
  }
  nlohmann::json feet = nlohmann::json::array();
  for (int g : r.feet()) feet.push_back(Name(m, mjOBJ_GEOM, g));
  auto sensor = [&](int adr, int type) -> nlohmann::json {
    for (int s = 0; s < m->nsensor; ++s) {
      if (m->sensor_adr[s] == adr && m->sensor_type[s] == type) return Name(m, mjOBJ_SENSOR, s);
    }
    return nullptr;
  };
  // [hardware]: the servo map, each joint's command at its standing angle.
  nlohmann::json hardware = nullptr;
  const HardwareMap& hw = r.hardware();
  if (!hw.protocol.empty()) {
    nlohmann::json servos = nlohmann::json::array();
    for (size_t i = 0; i < hw.servos.size(); ++i) {
      const HardwareServo& s = hw.servos[i];
      servos.push_back({{"joint", r.joints()[i].name},
                        {"channel", s.channel >= 0 ? nlohmann::json(s.channel) : nullptr},
                        {"zero", s.zero},
                        {"per_rad", s.per_rad},
                        {"direction", s.direction},
                        {"min", s.min},
                        {"max", s.max},
                        {"standing", hw.Command(i, r.joints()[i].standing)}});
    }
    hardware = {{"protocol", hw.protocol}, {"unit", hw.unit()},   {"baud", hw.baud},
                {"rate_hz", hw.rate_hz},   {"source", hw.source}, {"servos", servos}};
  }
  return {{"robot", r.name()},
          {"source", r.source()},
          {"mass_kg", r.total_mass()},
          {"torso", Name(m, mjOBJ_BODY, r.torso_body())},
          {"accelerometer", sensor(r.accelerometer_adr(), mjSENS_ACCELEROMETER)},
          {"gyro", sensor(r.gyro_adr(), mjSENS_GYRO)},
          {"standing_source", r.standing_source()},
          {"standing_height_m", r.standing_height()},
          {"model_notes", r.model_notes()},
          {"joints", joints},
          {"feet", feet},
          {"legs", legs},
          {"mirror", mirror},
          {"hardware", hardware},
          {"warnings", Warnings(r)}};
}

// What two loads of one robot must agree on for their runs to agree: every part by id and value
// (names aside: robot init may name a foot the bare model left unnamed), and the servo gains.
nlohmann::json Comparable(const Robot& r) {
  nlohmann::json j = CheckJson(r);
  for (const char* k : {"source", "standing_source", "warnings", "feet", "legs", "torso",
                        "accelerometer", "gyro", "model_notes"}) {
    j.erase(k);
  }
  j["feet"] = r.feet();
  j["torso"] = r.torso_body();
  j["imu"] = {r.accelerometer_adr(), r.gyro_adr()};
  for (const Leg& leg : r.legs()) j["legs"].push_back({leg.joints, leg.foot});
  j["fall"] = {r.fall().min_torso_height, r.fall().max_tilt, r.fall().min_duration};
  const mjModel* m = r.model();
  for (int a = 0; a < m->nu; ++a) {
    j["actuators"].push_back({m->actuator_gainprm[a * mjNGAIN],
                              m->actuator_biasprm[a * mjNBIAS + 1], m->actuator_forcerange[2 * a],
                              m->actuator_forcerange[2 * a + 1], m->actuator_gear[6 * a]});
  }
  j["damping"] = std::vector<double>(m->dof_damping, m->dof_damping + m->nv);
  return j;
}

// Writes the folder of `model` to `dir` as a whole or not at all: into a temporary folder beside
// it, checked to load as the bare model does, then renamed.
void InitFolder(const std::filesystem::path& model, const std::filesystem::path& dir,
                const std::vector<std::filesystem::path>& mesh_paths, uint64_t seed, int workers,
                bool stand) {
  namespace fs = std::filesystem;
  if (fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir))) {
    throw std::invalid_argument(dir.string() + ": already exists; robot init writes a new folder");
  }
  std::vector<std::string> inferred;
  std::shared_ptr<const Robot> robot = Robot::FromModel(model, &inferred, mesh_paths);
  std::vector<double> pose;
  std::string source;
  if (robot->standing_source() == "qpos0" && stand) {
    StandSettings settings;
    settings.workers = workers;
    const StandResult found = FindStandingPose(robot, settings, seed);
    if (found.time_up < settings.hold_s) {
      throw std::invalid_argument(fmt::format(
          "{}: no standing pose: the best of {} poses stayed up {:.2f} s of {} s (give the model "
          "a keyframe 'home', or run robot init with --no-stand and edit [standing])",
          model.string(), found.evaluations, found.time_up, settings.hold_s));
    }
    pose = found.pose;
    source = fmt::format("found by `evogait stand --seed {}` ({} evaluations; {} for {} s)", seed,
                         found.evaluations, found.stands ? "stands" : "stays up", settings.hold_s);
    robot = robot->WithStandingPose(pose, "found by stand");
    std::cerr << "robot init: standing pose " << source << "\n";
  }
  const RobotFolder folder = RobotFolderOf(model, pose, source, mesh_paths);
  for (const std::string& line : inferred) {
    if (line.rfind("warning: ", 0) == 0) std::cerr << "robot init: " << line << "\n";
  }

  const fs::path tmp = dir.string() + ".evogait-tmp";
  fs::remove_all(tmp);
  try {
    fs::create_directories(tmp);
    std::ofstream(tmp / "model.xml", std::ios::binary) << folder.model_xml;
    std::ofstream(tmp / "robot.toml", std::ios::binary) << folder.robot_toml;
    for (const auto& [from, to] : folder.files) {
      fs::create_directories((tmp / to).parent_path());
      fs::copy_file(from, tmp / to, fs::copy_options::overwrite_existing);
    }
    const std::shared_ptr<const Robot> written = Robot::Load((tmp / "robot.toml").string());
    if (Comparable(*written) != Comparable(*robot)) {
      throw std::runtime_error(fmt::format(
          "robot init: the folder written for {} does not load as the model does (please "
          "report): {} vs {}",
          model.string(), Comparable(*written).dump(), Comparable(*robot).dump()));
    }
    if (fs::exists(dir)) fs::remove(dir);  // empty, checked above
    fs::create_directories(fs::absolute(dir).parent_path());
    fs::rename(tmp, dir);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  for (const std::string& n : folder.notes) std::cerr << "robot init: " << n << "\n";
  std::cerr << fmt::format(
      "robot init: wrote {} (model.xml, robot.toml{}); `evogait learn --robot {}`\n", dir.string(),
      folder.files.empty() ? "" : fmt::format(" and {} files", folder.files.size()), dir.string());
}

}  // namespace

void PrintRobotCheck(const Robot& r, std::ostream& out) {
  const mjModel* m = r.model();
  out << fmt::format("robot '{}' from {}: {:.2f} kg\n", r.name(), r.source(), r.total_mass());
  out << fmt::format("torso     body '{}'\n", Name(m, mjOBJ_BODY, r.torso_body()));
  const nlohmann::json j = CheckJson(r);
  out << fmt::format("IMU       accelerometer {}, gyro {}\n",
                     j["accelerometer"].is_null() ? "evogait's own" : j["accelerometer"].dump(),
                     j["gyro"].is_null() ? "evogait's own" : j["gyro"].dump());
  out << fmt::format("standing  {}, torso at {:.3f} m\n", r.standing_source(), r.standing_height());
  out << fmt::format("joints    {} servos (degrees, m for slides)\n", r.joints().size());
  out << fmt::format("  {:<24} {:>9} {:>9} {:>9} {:>11} {:>12}\n", "name", "lo", "hi", "standing",
                     "torque N·m", "speed deg/s");
  for (const ActuatedJoint& a : r.joints()) {
    out << fmt::format(
        "  {:<24} {:>9.1f} {:>9.1f} {:>9.1f} {:>11.3g} {:>12}\n", a.name, Shown(m, a, a.lo),
        Shown(m, a, a.hi), Shown(m, a, a.standing), a.torque,
        a.speed > 0 ? fmt::format("{:.0f}", a.speed * 180 / std::numbers::pi) : std::string("-"));
  }
  out << fmt::format("legs      {}\n", r.legs().size());
  for (const nlohmann::json& leg : j["legs"]) {
    std::string names;
    for (const nlohmann::json& n : leg["joints"]) {
      names += (names.empty() ? "" : ", ") + n.get<std::string>();
    }
    out << fmt::format("  {}: {} -> foot '{}'\n", leg["name"].get<std::string>(), names,
                       leg["foot"].get<std::string>());
  }
  std::string pairs;
  for (const MirrorPair& p : r.mirror()) {
    pairs += fmt::format("{}{}/{}{}", pairs.empty() ? "" : ", ", r.joints()[p.left].name,
                         r.joints()[p.right].name, p.sign < 0 ? " (-1)" : "");
  }
  out << fmt::format("mirror    {} pairs{}{}\n", r.mirror().size(), pairs.empty() ? "" : ": ",
                     pairs);
  if (const nlohmann::json& hw = j["hardware"]; !hw.is_null()) {
    const std::string unit = hw["unit"].get<std::string>();
    out << fmt::format("hardware  {}{}, {} Hz, commands in {}\n", hw["protocol"].get<std::string>(),
                       hw["baud"].get<int>() > 0 ? fmt::format(" at {} baud", hw["baud"].get<int>())
                                                 : std::string(),
                       hw["rate_hz"].get<double>(), unit);
    out << fmt::format("  {:<24} {:>7} {:>9} {:>9} {:>4} {:>9} {:>9} {:>9}\n", "joint", "channel",
                       "zero", "per rad", "dir", "min", "max", "standing");
    for (const nlohmann::json& s : hw["servos"]) {
      out << fmt::format("  {:<24} {:>7} {:>9.6g} {:>9.6g} {:>4} {:>9.6g} {:>9.6g} {:>9.6g}\n",
                         s["joint"].get<std::string>(),
                         s["channel"].is_null() ? std::string("-") : s["channel"].dump(),
                         s["zero"].get<double>(), s["per_rad"].get<double>(),
                         s["direction"].get<int>() > 0 ? "+1" : "-1", s["min"].get<double>(),
                         s["max"].get<double>(), s["standing"].get<double>());
    }
  }
  bool first = true;
  for (const std::string& note : r.model_notes()) {
    if (note.rfind("warning: ", 0) == 0) continue;  // among the warnings below
    out << (first ? "model     " : "          ") << note << "\n";
    first = false;
  }
  const std::vector<std::string> warnings = Warnings(r);
  if (!warnings.empty()) out << fmt::format("warnings  {}\n", warnings.size());
  for (const std::string& w : warnings) out << "  - " << w << "\n";
}

void AddRobot(CLI::App& app, int& status) {
  struct Options {
    RobotChoice robot;
    bool json = false;
    std::string init_model, init_out;
    std::vector<std::string> mesh_paths;
    uint64_t seed = 1;
    int workers = 0;
    bool no_stand = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* robot = app.add_subcommand("robot", "Look at a robot as evogait reads it");
  robot->require_subcommand(1);
  CLI::App* check = robot->add_subcommand(
      "check",
      "What evogait reads of a robot folder, or infers of a bare model: torso, IMU, standing pose "
      "and height, the servos with their ranges and limits, legs with their joints and feet, "
      "mirror pairs, mass; warnings last (joints standing at a limit, no torque limit, no mirror "
      "pairs, no IMU, no keyframe).");
  AddRobotChoice(*check, o->robot, "ROBOT");
  check->add_flag("--json", o->json, "Print one JSON object");
  check->footer(
      "Examples:\n"
      "  # what evogait reads of a built-in robot\n"
      "  evogait robot check darwin\n"
      "  # what it infers of a bare MJCF or URDF, as JSON\n"
      "  evogait robot check --model my_robot.xml --json");
  check->callback([o, &status] {
    const std::shared_ptr<const Robot> loaded = LoadChosenRobot(o->robot, "robot check", "ROBOT");
    if (o->json) {
      std::cout << CheckJson(*loaded).dump(2) << "\n";
    } else {
      PrintRobotCheck(*loaded, std::cout);
    }
    status = 0;
  });

  CLI::App* init = robot->add_subcommand(
      "init",
      "Write a robot folder for a bare model (MJCF or URDF): DIR/model.xml (the model, with names "
      "given to unnamed feet; a URDF's MJCF with its meshes in DIR/meshes) and DIR/robot.toml "
      "holding every value evogait infers, each with where it came from (torso, IMU, feet, legs, "
      "mirror pairs, standing pose and height, falls, torque motors' gains). Without a keyframe "
      "it searches a standing pose first as learn does (evogait stand). `evogait learn --robot "
      "DIR` then runs as `evogait learn --model FILE` (same seed, same run).");
  init->add_option("--model", o->init_model, "The model file (.xml or .urdf)")->required();
  init->add_option("-o,--out", o->init_out, "The folder to write (new, or empty)")->required();
  init->add_option("--mesh-path", o->mesh_paths,
                   "With a URDF: a folder to look for its meshes in (a ROS package, or a folder of "
                   "packages, as ROS_PACKAGE_PATH); repeatable");
  init->add_option("--seed", o->seed, "Seed of the standing-pose search (learn's --seed)")
      ->capture_default_str();
  init->add_option("--workers", o->workers,
                   "Worker threads of the standing-pose search; the pose does not depend on it")
      ->capture_default_str();
  init->add_flag(
      "--no-stand", o->no_stand,
      "Do not search a standing pose: write the model's (qpos0) as learn --no-stand uses");
  init->footer(
      "Examples:\n"
      "  # a robot folder for a URDF whose meshes are in a ROS package\n"
      "  evogait robot init --model robot.urdf --mesh-path ~/ros2_ws/src -o my_robot\n"
      "  # then learn on it\n"
      "  evogait learn --robot my_robot/robot.toml");
  init->callback([o, &status] {
    CheckWorkers(o->workers, "--workers");
    const int workers =
        o->workers > 0 ? o->workers
                       : static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 64u));
    InitFolder(o->init_model, o->init_out, {o->mesh_paths.begin(), o->mesh_paths.end()}, o->seed,
               workers, !o->no_stand);
    status = 0;
  });
}

}  // namespace evogait::cli
