// The robot loader: MJCF (or URDF, converted) + robot.toml, or a bare model with what robot.toml
// would say inferred, -> Robot with every name resolved.
//
// Choices (docs/robot-toml.md is the user's reference):
// - Robot::joints() are the position actuators (gain fixed, bias affine with bias = -kp * q)
//   that drive a hinge or slide joint, in actuator order.
// - A joint's range is its MJCF range, narrowed by the actuator's ctrlrange when that is limited
//   too; an unlimited hinge gets [-pi, pi], an unlimited slide [-1, 1] m.

#include "evogait/sim/robot.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include "bare_mjcf.hpp"
#include "evogait/core/suggest.hpp"
#include "inference.hpp"
#include "model_files.hpp"
#include "motors.hpp"
#include "robot_parts.hpp"
#include "robot_toml.hpp"
#include "text.hpp"
#include "urdf.hpp"

namespace evogait {

namespace sim {

namespace {

bool IsPositionServo(const mjModel* m, int a) {
  if (m->actuator_trntype[a] != mjTRN_JOINT) return false;
  // An integrator turns ctrl into a rate (intvelocity): its target is no joint angle.
  if (m->actuator_dyntype[a] != mjDYN_NONE && m->actuator_dyntype[a] != mjDYN_FILTER) return false;
  if (m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_biastype[a] != mjBIAS_AFFINE) {
    return false;
  }
  const double kp = m->actuator_gainprm[a * mjNGAIN];
  const double* bias = m->actuator_biasprm + a * mjNBIAS;
  if (!(kp > 0) || bias[0] != 0 || std::abs(bias[1] + kp) > 1e-12 * kp) return false;
  const int j = m->actuator_trnid[2 * a];
  return m->jnt_type[j] == mjJNT_HINGE || m->jnt_type[j] == mjJNT_SLIDE;
}

// Why actuator a is not a position servo on a hinge or slide joint, in words for the user.
std::string NotAServo(const mjModel* m, int a) {
  const int trn = m->actuator_trntype[a];
  const int target = m->actuator_trnid[2 * a];
  if (trn == mjTRN_TENDON) {
    return "drives tendon '" + ObjectName(m, mjOBJ_TENDON, target) + "', not a joint";
  }
  if (trn != mjTRN_JOINT && trn != mjTRN_JOINTINPARENT) return "drives a site or a slider-crank";
  if (m->jnt_type[target] != mjJNT_HINGE && m->jnt_type[target] != mjJNT_SLIDE) {
    return "drives a ball or free joint";
  }
  if (m->actuator_dyntype[a] == mjDYN_MUSCLE || m->actuator_gaintype[a] == mjGAIN_MUSCLE) {
    return "is a muscle";
  }
  if (m->actuator_dyntype[a] == mjDYN_INTEGRATOR) return "has integrator dynamics (intvelocity)";
  const double* bias = m->actuator_biasprm + a * mjNBIAS;
  if (m->actuator_biastype[a] == mjBIAS_NONE) return "is a <motor> (torque)";
  if (m->actuator_biastype[a] == mjBIAS_AFFINE && bias[1] == 0 && bias[2] < 0) {
    return "is a <velocity> servo";
  }
  return "is a <general> actuator that is not a position servo (gain kp, bias 0 -kp)";
}

}  // namespace

std::vector<ActuatedJoint> CollectJoints(const mjModel* m, const std::string& where,
                                         bool refuse_others) {
  std::vector<ActuatedJoint> joints;
  for (int a = 0; a < m->nu; ++a) {
    if (!IsPositionServo(m, a)) {
      if (!refuse_others) continue;
      // A gait commands joint angles; only a position servo holds one.
      throw std::invalid_argument(
          fmt::format("{}: actuator '{}' {}; evogait drives joints with <position> servos only",
                      where, ObjectName(m, mjOBJ_ACTUATOR, a), NotAServo(m, a)));
    }
    const int j = m->actuator_trnid[2 * a];
    ActuatedJoint aj;
    aj.name = ObjectName(m, mjOBJ_JOINT, j);
    aj.joint_id = j;
    aj.actuator_id = a;
    aj.qpos_adr = m->jnt_qposadr[j];
    aj.dof_adr = m->jnt_dofadr[j];
    const bool hinge = m->jnt_type[j] == mjJNT_HINGE;
    aj.lo = hinge ? -std::numbers::pi : -1.0;
    aj.hi = hinge ? std::numbers::pi : 1.0;
    if (m->jnt_limited[j]) aj.lo = m->jnt_range[2 * j], aj.hi = m->jnt_range[2 * j + 1];
    if (m->actuator_ctrllimited[a]) {
      aj.lo = std::max(aj.lo, m->actuator_ctrlrange[2 * a]);
      aj.hi = std::min(aj.hi, m->actuator_ctrlrange[2 * a + 1]);
    }
    if (aj.lo > aj.hi) aj.lo = aj.hi = 0.5 * (aj.lo + aj.hi);
    aj.standing = std::clamp(0.0, aj.lo, aj.hi);
    // A speed limit the model carries (a URDF's <limit velocity>, urdf.hpp).
    const std::string speed = kSpeedPrefix + aj.name;
    if (const int n = mj_name2id(m, mjOBJ_NUMERIC, speed.c_str());
        n >= 0 && m->numeric_size[n] > 0) {
      aj.speed = std::max(0.0, m->numeric_data[m->numeric_adr[n]]);
    }
    if (m->actuator_forcelimited[a]) {
      aj.torque = std::max(std::abs(m->actuator_forcerange[2 * a]),
                           std::abs(m->actuator_forcerange[2 * a + 1]));
    }
    joints.push_back(std::move(aj));
  }
  return joints;
}

int JointIndex(const std::vector<ActuatedJoint>& joints, const std::string& name) {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::string ObjectName(const mjModel* m, int type, int id) {
  if (const char* n = mj_id2name(m, type, id)) return n;
  std::string unnamed = "#";
  unnamed += std::to_string(id);
  return unnamed;
}

ModelPtr LoadModelFile(const std::filesystem::path& path, std::string* text,
                       std::vector<std::string>* notes,
                       const std::vector<std::filesystem::path>& mesh_paths, bool bare) {
  if (!std::filesystem::is_regular_file(path)) {
    throw std::invalid_argument(path.string() + ": no such model file");
  }
  if (Lower(path.extension().string()) == ".urdf") {
    *text = UrdfToMjcf(path, notes, mesh_paths);
    // Meshes of the URDF resolve against its folder: load the converted text from a file there
    // would write into the user's folder, so load through the VFS (mesh-free URDFs) instead.
    return LoadFromText(*text, path.stem().string() + ".xml", path.string());
  }
  if (bare) return LoadBareMjcf(path, text, notes);
  *text = ReadFile(path, "the model");
  return LoadFromFile(path);
}

FallLimits DefaultFall(double standing_height) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  FallLimits fall;
  fall.min_torso_height = 0.4 * standing_height;
  fall.max_tilt = 60 * kDeg;
  fall.min_duration = 0.2;
  return fall;
}

}  // namespace sim

void Robot::ModelDeleter::operator()(mjModel* m) const { mj_deleteModel(m); }

Robot::~Robot() = default;

double Robot::timestep() const { return model_->opt.timestep; }

int Robot::JointIndex(const std::string& name) const {
  return sim::JointIndex(parts_.joints, name);
}

std::shared_ptr<const Robot> RobotLoader::Make(sim::ModelPtr model, Parts parts, std::string source,
                                               std::string model_text, std::string toml_text) {
  if (!(model->opt.timestep > 0) || !std::isfinite(model->opt.timestep)) {
    throw std::invalid_argument(
        fmt::format("{}: <option timestep=\"{}\"> must be > 0 (every episode would last no time)",
                    source, model->opt.timestep));
  }
  std::unique_ptr<Robot> robot(new Robot());
  robot->model_.reset(model.release());
  robot->parts_ = std::move(parts);
  robot->source_ = std::move(source);
  robot->total_mass_ = mj_getTotalmass(robot->model_.get());
  robot->model_text_ = std::move(model_text);
  robot->toml_text_ = std::move(toml_text);
  return std::shared_ptr<const Robot>(robot.release());
}

namespace {

// Where the built-in robots are: $EVOGAIT_DATA, else the source tree the library was built
// from while it is there, else where `cmake --install` put them.
std::filesystem::path DataDir() {
  if (const char* d = std::getenv("EVOGAIT_DATA"); d && *d) return d;
#ifdef EVOGAIT_DATA_DIR
  std::error_code ec;
  if (std::filesystem::is_directory(std::filesystem::path(EVOGAIT_DATA_DIR) / "robots", ec)) {
    return EVOGAIT_DATA_DIR;
  }
#endif
#ifdef EVOGAIT_INSTALL_DATA_DIR
  return EVOGAIT_INSTALL_DATA_DIR;
#else
  return ".";
#endif
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::shared_ptr<const Robot> LoadToml(const std::filesystem::path& toml_path) {
  std::string toml_text = sim::ReadFile(toml_path, "the robot description");
  const std::filesystem::path model = sim::ModelFileOf(toml_text, toml_path);
  std::string model_text;
  sim::ModelPtr m = sim::LoadModelFile(model, &model_text, nullptr);
  sim::RobotParts parts = sim::ReadRobotToml(toml_text, toml_path.string(), m.get());
  return RobotLoader::Make(std::move(m), std::move(parts), toml_path.string(),
                           sim::LocatedText(model_text, model), std::move(toml_text));
}

}  // namespace

std::shared_ptr<const Robot> Robot::Load(const std::string& name_or_path) {
  const std::filesystem::path p(name_or_path);
  const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                               EndsWith(name_or_path, ".toml") || EndsWith(name_or_path, ".xml") ||
                               EndsWith(name_or_path, ".urdf");
  // A built-in name means the built-in robot even when the working folder holds something of
  // that name (an output folder called darwin/, say); ./darwin names the folder.
  const auto built_in = DataDir() / "robots" / name_or_path / "robot.toml";
  const bool is_built_in = !looks_like_path && std::filesystem::exists(built_in);
  if (looks_like_path || (!is_built_in && std::filesystem::exists(p))) {
    if (std::filesystem::is_directory(p)) return LoadToml(p / "robot.toml");
    const std::string ext = sim::Lower(p.extension().string());
    if (ext == ".xml" || ext == ".urdf") return FromModel(p);
    if (!std::filesystem::exists(p)) throw std::invalid_argument(name_or_path + ": no such file");
    return LoadToml(p);
  }
  if (!is_built_in) {
    std::string list;
    for (const std::string& n : BuiltIn()) list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        "unknown robot '" + name_or_path + "' (built-in: " +
        (list.empty() ? "none found under " + (DataDir() / "robots").string() : list) + ")" +
        DidYouMean(name_or_path, BuiltIn()));
  }
  return LoadToml(built_in);
}

std::shared_ptr<const Robot> Robot::FromModel(
    const std::filesystem::path& model, std::vector<std::string>* inferred,
    const std::vector<std::filesystem::path>& mesh_paths) {
  std::string text;
  std::vector<std::string> notes;
  sim::ModelPtr m = sim::LoadModelFile(model, &text, &notes, mesh_paths, /*bare=*/true);
  if (inferred) inferred->insert(inferred->end(), notes.begin(), notes.end());
  sim::ServosFromMotors(m.get(), model.string(), inferred);
  sim::RobotParts parts = sim::InferRobot(m.get(), model.stem().string(), model.string(), inferred);
  parts.model_notes = std::move(notes);
  // A URDF's MJCF names its meshes absolutely already.
  if (sim::Lower(model.extension().string()) != ".urdf") text = sim::LocatedText(text, model);
  return RobotLoader::Make(std::move(m), std::move(parts), model.string(), std::move(text));
}

std::shared_ptr<const Robot> Robot::FromStrings(const std::string& mjcf,
                                                const std::string& robot_toml) {
  sim::ModelPtr m = sim::LoadFromText(mjcf, "model.xml", "model.xml");
  sim::RobotParts parts = sim::ReadRobotToml(robot_toml, "robot.toml", m.get());
  return RobotLoader::Make(std::move(m), std::move(parts), "robot.toml", mjcf, robot_toml);
}

std::shared_ptr<const Robot> Robot::FromModelString(const std::string& mjcf,
                                                    const std::string& name,
                                                    std::vector<std::string>* inferred) {
  sim::ModelPtr m = sim::LoadFromText(mjcf, name + ".xml", name);
  sim::ServosFromMotors(m.get(), name, inferred);
  sim::RobotParts parts = sim::InferRobot(m.get(), name, name, inferred);
  return RobotLoader::Make(std::move(m), std::move(parts), name, mjcf);
}

std::shared_ptr<const Robot> Robot::WithStandingPose(const std::vector<double>& pose,
                                                     std::string source) const {
  if (pose.size() != parts_.joints.size()) {
    throw std::invalid_argument(
        fmt::format("robot '{}': a standing pose of {} angles for {} joints", parts_.name,
                    pose.size(), parts_.joints.size()));
  }
  sim::ModelPtr m(mj_copyModel(nullptr, model_.get()));
  if (!m) throw std::runtime_error("robot: MuJoCo could not copy the model");
  Parts parts = parts_;
  for (size_t i = 0; i < pose.size(); ++i) {
    ActuatedJoint& j = parts.joints[i];
    j.standing = std::clamp(pose[i], j.lo, j.hi);
  }
  const double height = sim::StandingHeight(m.get(), parts.joints);
  if (height > 0) {
    if (parts.standing_height > 0) {
      parts.fall.min_torso_height *= height / parts.standing_height;
    }
    parts.standing_height = height;
  }
  parts.standing_source = std::move(source);
  return RobotLoader::Make(std::move(m), std::move(parts), source_, model_text_, toml_text_);
}

std::vector<std::string> Robot::BuiltIn() {
  std::vector<std::string> names;
  const auto dir = DataDir() / "robots";
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_directory() && std::filesystem::exists(e.path() / "robot.toml")) {
      names.push_back(e.path().filename().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace evogait
