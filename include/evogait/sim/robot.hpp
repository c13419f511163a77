#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace evogait {

// One actuated joint: a MuJoCo position actuator driving a hinge or slide joint.
struct ActuatedJoint {
  std::string name;       // the joint's name
  int joint_id = -1;      // MuJoCo joint id
  int actuator_id = -1;   // MuJoCo actuator id (targets are written to ctrl[actuator_id])
  int qpos_adr = -1;      // index into qpos
  int dof_adr = -1;       // index into qvel / qfrc
  double lo = 0, hi = 0;  // joint range, radians
  double standing = 0;    // standing pose, radians
  double torque = 0;      // stall torque, N·m (the actuator's force limit)
  double speed = 0;       // no-load speed, rad/s (targets are rate-limited to it)
};

struct Leg {
  std::string name;
  std::vector<int> joints;  // indices into Robot::joints(), body outwards
  int foot = -1;            // index into Robot::feet()
};

// A left/right pair for symmetric gaits: right = sign * left (about the standing pose).
struct MirrorPair {
  int left = -1, right = -1;  // indices into Robot::joints()
  double sign = 1;
};

// An axis of the torso body's frame (x forward, y left, z up, as every built-in robot's torso is
// drawn): index 0..2 and sign.
struct TorsoAxis {
  int axis = 2;
  double sign = 1;
};

struct FallLimits {
  double min_torso_height = 0;  // m
  double max_tilt = 1.0;        // rad, torso up axis from vertical
  double min_duration = 0.2;    // s
  // The accelerometer classifier (FallClassifier): its low-pass time constant, and when a
  // fallen robot counts as at rest (gyro norm under rest_speed for rest_time).
  double filter = 0.1;      // s
  double rest_speed = 0.5;  // rad/s
  double rest_time = 0.3;   // s
  // How the robot lies after each kind of fall: the torso axis that points up, used
  // to place an episode lying (EpisodeSettings::start_lying). A biped lies face down with its
  // back (-x) up and face up with its front (+x) up; a flat quadruped on its back lies upside
  // down (-z up). On the left side -y points up; the right side mirrors it (+y).
  TorsoAxis up_on_front{0, -1}, up_on_back{0, 1}, up_on_left{1, -1};
};

// Which sensor axis points forward, left and up when the robot stands (the fall classifier
// uses them): axis index 0..2 and sign.
struct ImuMounting {
  int forward_axis = 0, left_axis = 1, up_axis = 2;
  double forward_sign = 1, left_sign = 1, up_sign = 1;
};

// One value of a gait's starting genome from robot.toml's [defaults.start.GAIT] table.
struct StartValue {
  std::string parameter;  // a parameter name of the gait's search space on this robot
  double value = 0;       // in the gait's own units
  std::string where;      // "robots/x/robot.toml:12", for error messages
};

// One gait setting from robot.toml's [defaults.gait_settings.GAIT] table: what `--set
// gait.KEY=VALUE` sets, for this robot unless the run sets it.
struct GaitSettingValue {
  std::string key;
  std::variant<int64_t, double, bool, std::string> value;
  std::string where;
};

// One parameter's search bounds from robot.toml's [defaults.bounds.GAIT] table: a narrower
// window than the gait's own (which follows the joint ranges), so a range widened for one
// motion, say a get-up, does not change what the walk searches.
struct BoundsValue {
  std::string parameter;
  double lo = 0, hi = 0;  // in the gait's own units
  std::string where;
};

// A keyframe motion (the gait `keyframes` plays it): joint targets at times. Each frame gives
// the targets of `joints` and the time to reach them from the previous frame (the first: from
// wherever the joints are when the motion starts); the joints not listed move to and hold the
// standing pose.
struct Keyframe {
  double duration = 0;         // s
  std::vector<double> angles;  // rad, one per GetupMotion::joints entry
};
struct GetupMotion {
  std::string name;         // front, back, side
  std::vector<int> joints;  // indices into Robot::joints()
  std::vector<Keyframe> frames;
  double stand_time = 0.5;  // s from the last frame into the standing pose
  std::string then;         // a motion that follows this one (a side roll: "front")
  std::string made;         // how it was made and measured
};
// [getup]: when a get-up succeeded (torso at least stand_height_share of the standing height,
// tilt within upright_tilt, for hold seconds, within time_limit), and the robot's motions.
struct GetupSettings {
  double stand_height_share = 0.85;
  double upright_tilt = 0.35;  // rad (20°)
  double hold = 0.5;           // s
  double time_limit = 10;      // s
  std::vector<GetupMotion> motions;
  const GetupMotion* Find(const std::string& name) const {
    for (const GetupMotion& m : motions) {
      if (m.name == name) return &m;
    }
    return nullptr;
  }
};

struct RobotDefaults {
  std::string gait, fitness, optimizer;
  double episode_s = 0;  // episode length for `evogait learn` (0: EpisodeSettings' 10 s)
  // Starting genomes by gait name: a designed gait to learn from instead of the gait's generic
  // initial values (parameters not named keep theirs).
  std::map<std::string, std::vector<StartValue>> start;
  // Search bounds by gait name (parameters not named keep the gait's own).
  std::map<std::string, std::vector<BoundsValue>> bounds;
  // Gait settings by gait name, for example a waveform shape that suits this robot's servos.
  std::map<std::string, std::vector<GaitSettingValue>> gait_settings;
  // [defaults.realism]: the robot's own realism limits by fitness key (crawl_share,
  // min_clearance, max_slip, max_limit_share, max_heat, max_stall_share).
  std::map<std::string, double> realism;
};

// One joint's servo on the hardware (robot.toml [hardware.servo.JOINT]): the command for angle
// a (rad) is zero + direction * per_rad * a, within [min, max], in the protocol's unit.
struct HardwareServo {
  int channel = -1;         // SSC-32 or PWM channel, Dynamixel ID; -1 for an angle table
  double zero = 0;          // the command at the joint's zero angle
  double per_rad = 0;       // command units per radian
  int direction = 1;        // +1, or -1 for a servo mounted the other way round
  double min = 0, max = 0;  // the hard limits, never commanded past
};
// [hardware]: how the robot's servos are driven. protocol "" means none is given.
struct HardwareMap {
  std::string protocol;  // "ssc32", "pwm", "dynamixel2", "angles" (a joint-angle table)
  int baud = 0;          // serial protocols only
  double rate_hz = 0;    // command updates per second
  std::string source;    // where the numbers come from, in the robot.toml's words
  std::vector<HardwareServo> servos;  // one per actuated joint, in Robot::joints() order
  // The protocol's unit: "us" (pulse width), "ticks" (Dynamixel position) or "deg".
  std::string unit() const;
  // Joint `j`'s command for angle `rad`, clamped into its [min, max]; `clamped` (when given)
  // is set when the clamp changed it.
  double Command(size_t j, double rad, bool* clamped = nullptr) const;
  // The angle joint `j`'s command stands for (the map backwards), the command first clamped
  // into [min, max].
  double Angle(size_t j, double command) const;
};
// The protocols [hardware] knows, and for each the command range, the channels and the serial
// rates it allows (the SSC-32 manual's bauds, Dynamixel's).
std::vector<std::string> HardwareProtocols();

// A robot: one loaded MuJoCo model (shared, read-only once loaded) plus what robot.toml says
// about it, with every name resolved to MuJoCo ids. Thread-safe to share between workers.
class Robot {
 public:
  // Loads a built-in robot by name (robots/NAME/robot.toml under the data directory) or a
  // robot.toml by path. Throws std::invalid_argument naming the file and the key or name that
  // is wrong, and MuJoCo's message with the file for MJCF errors.
  static std::shared_ptr<const Robot> Load(const std::string& name_or_path);
  // A model with no robot.toml (MJCF, or URDF converted and completed): infers the torso (the
  // root body), the actuated joints and the feet (lowest geoms of the leaf bodies). `inferred`
  // receives one line per inference for the user. A URDF's meshes are looked for in
  // `mesh_paths` too (folders of ROS packages, as ROS_PACKAGE_PATH, which is searched after).
  static std::shared_ptr<const Robot> FromModel(
      const std::filesystem::path& model, std::vector<std::string>* inferred = nullptr,
      const std::vector<std::filesystem::path>& mesh_paths = {});
  // For tests: an inline MJCF string and robot.toml text.
  static std::shared_ptr<const Robot> FromStrings(const std::string& mjcf,
                                                  const std::string& robot_toml);
  // FromModel() over MJCF text already read (the run store reloads a --model run from the text
  // it recorded); `name` stands for the file in messages.
  static std::shared_ptr<const Robot> FromModelString(const std::string& mjcf,
                                                      const std::string& name,
                                                      std::vector<std::string>* inferred = nullptr);
  // The names of the built-in robots.
  static std::vector<std::string> BuiltIn();

  // This robot standing in another pose (one angle per actuated joint, clamped into the
  // ranges): its standing height measured again in it (the torso origin with the lowest geom on
  // the floor) and the fall height limit scaled with it. `source` says where the pose came from.
  // Throws std::invalid_argument for a pose of the wrong size.
  std::shared_ptr<const Robot> WithStandingPose(const std::vector<double>& pose,
                                                std::string source) const;

  ~Robot();
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  const std::string& name() const { return parts_.name; }
  const mjModel* model() const { return model_.get(); }
  int torso_body() const { return parts_.torso_body; }
  int accelerometer_adr() const { return parts_.accel_adr; }  // index into sensordata
  int gyro_adr() const { return parts_.gyro_adr; }
  const ImuMounting& imu() const { return parts_.imu; }
  const std::vector<ActuatedJoint>& joints() const { return parts_.joints; }
  int JointIndex(const std::string& name) const;                // -1 when absent
  const std::vector<int>& feet() const { return parts_.feet; }  // MuJoCo geom ids
  const std::vector<Leg>& legs() const { return parts_.legs; }
  const std::vector<MirrorPair>& mirror() const { return parts_.mirror; }
  double standing_height() const { return parts_.standing_height; }
  // Where the standing pose came from: "robot.toml", "keyframe 'NAME'", "qpos0", or what
  // WithStandingPose() was told.
  const std::string& standing_source() const { return parts_.standing_source; }
  // What evogait added to or changed in a bare model before inferring (a floor, a free joint, a
  // URDF's servos, a box for a missing mesh: "warning: ..."), one line each; empty otherwise.
  const std::vector<std::string>& model_notes() const { return parts_.model_notes; }
  const FallLimits& fall() const { return parts_.fall; }
  const RobotDefaults& defaults() const { return parts_.defaults; }
  const GetupSettings& getup() const { return parts_.getup; }
  const HardwareMap& hardware() const { return parts_.hardware; }
  // The robot.toml this robot came from ("robot.toml" for FromStrings, the model for FromModel).
  const std::string& source() const { return source_; }
  double total_mass() const { return total_mass_; }
  double timestep() const;  // the model's physics step, s
  // The MJCF and robot.toml text as loaded (the run store keeps them).
  const std::string& model_text() const { return model_text_; }
  const std::string& toml_text() const { return toml_text_; }

 private:
  Robot() = default;
  friend class RobotLoader;

  // What robot.toml says about the model, or what inference finds in a bare one: filled in by
  // the loader's parts in src/sim before the Robot is made.
  struct Parts {
    std::string name;
    int torso_body = -1;
    int accel_adr = -1, gyro_adr = -1;
    ImuMounting imu;
    std::vector<ActuatedJoint> joints;
    std::vector<int> feet;
    std::vector<Leg> legs;
    std::vector<MirrorPair> mirror;
    double standing_height = 0;
    std::string standing_source = "robot.toml";
    std::vector<std::string> model_notes;
    FallLimits fall;
    RobotDefaults defaults;
    GetupSettings getup;
    HardwareMap hardware;
  };
  struct ModelDeleter {
    void operator()(mjModel* m) const;
  };
  std::unique_ptr<mjModel, ModelDeleter> model_;
  Parts parts_;
  std::string source_;
  double total_mass_ = 0;
  std::string model_text_, toml_text_;
};

}  // namespace evogait
