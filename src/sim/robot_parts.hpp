#pragma once

// A Robot's parts before the Robot is made: what robot.toml says about a model (robot_toml.cpp)
// or what inference finds in a bare one (inference.cpp). Private to src/sim; robot.cpp makes the
// Robot.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "evogait/sim/robot.hpp"
#include "model_files.hpp"

namespace evogait {

// The friend named in robot.hpp.
class RobotLoader {
 public:
  using Parts = Robot::Parts;
  static std::shared_ptr<const Robot> Make(sim::ModelPtr model, Parts parts, std::string source,
                                           std::string model_text, std::string toml_text = "");
};

namespace sim {

using RobotParts = RobotLoader::Parts;

// The model's position servos, in actuator order, with their joints' ranges, torque limits and
// the speed limits the model carries (urdf.hpp's custom numerics); standing = 0 clamped into the
// range. Any other actuator is passed over, or with
// `refuse_others` (a bare model, whose actuators are all the robot has) refused: throws
// std::invalid_argument, prefixed with `where`, naming the first and why. A robot folder's
// robot.toml lists its servos, and its recorded runs were made with the others passed over.
std::vector<ActuatedJoint> CollectJoints(const mjModel* m, const std::string& where,
                                         bool refuse_others);
// The index in `joints` of the joint named `name`, -1 when absent.
int JointIndex(const std::vector<ActuatedJoint>& joints, const std::string& name);
// An object's MuJoCo name, or "#ID" when it has none.
std::string ObjectName(const mjModel* m, int type, int id);
// Loads a model file: MJCF as it is, URDF converted (urdf.hpp). `text` receives the MJCF text
// used; `notes` what the conversion added; `mesh_paths` where else a URDF's meshes may be. A
// `bare` MJCF (no robot.toml) is completed as a URDF is (bare_mjcf.hpp).
ModelPtr LoadModelFile(const std::filesystem::path& path, std::string* text,
                       std::vector<std::string>* notes,
                       const std::vector<std::filesystem::path>& mesh_paths = {},
                       bool bare = false);
// The fall limits unless robot.toml says otherwise: the torso origin under 40 % of the
// standing height, or tilted beyond 60°, for 0.2 s.
FallLimits DefaultFall(double standing_height);

}  // namespace sim

}  // namespace evogait
