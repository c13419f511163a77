#pragma once

// A bare model written out as a robot folder (`evogait robot init`): model.xml and a robot.toml
// that says everything evogait inferred, so that `learn --robot DIR` runs as `learn --model FILE`
// did, and the user has every inferred value in front of them to edit.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace evogait {

struct RobotFolder {
  std::string model_xml;   // DIR/model.xml
  std::string robot_toml;  // DIR/robot.toml, every value with a comment saying where it came from
  // The files the model refers to (meshes, textures, included MJCF): from (absolute) -> to
  // (relative to DIR, where model.xml finds them).
  std::vector<std::pair<std::filesystem::path, std::filesystem::path>> files;
  // What was changed on the way, for the user: a name given to an unnamed foot geom, say.
  std::vector<std::string> notes;
};

// The robot folder of the bare model at `model` (MJCF or URDF), as Robot::FromModel infers it.
// `pose` (radians, in Robot::joints() order; empty: the model's own standing pose) replaces the
// standing pose, with `pose_source` saying where it came from (a stand search, say). The model
// is copied as it is unless an unnamed part robot.toml must name (a foot geom, the torso body, an
// IMU sensor) needs a name; a URDF's model.xml is its MJCF with the meshes in meshes/.
// `mesh_paths`: as Robot::FromModel's. Throws std::invalid_argument naming the model and what is
// wrong: the model's own errors, a file it refers to outside its folder, a part that cannot be
// named.
RobotFolder RobotFolderOf(const std::filesystem::path& model, const std::vector<double>& pose = {},
                          const std::string& pose_source = "",
                          const std::vector<std::filesystem::path>& mesh_paths = {});

}  // namespace evogait
