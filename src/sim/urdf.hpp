#pragma once

// URDF -> complete MJCF (private to src/sim).

#include <filesystem>
#include <string>
#include <vector>

namespace evogait::sim {

// The MJCF custom numeric that holds a servo's speed limit (rad/s, m/s for a slide), from a URDF
// <limit velocity>: "evogait_speed_" + the joint's name. Read where robot.toml gives no speed.
inline constexpr const char* kSpeedPrefix = "evogait_speed_";

// Reads the URDF at `path` and returns complete MJCF text: MuJoCo's own import of it, with a
// free joint on the root body, a floor when the model has no plane, and one position servo per
// hinge or slide joint (kp = 10 x the URDF effort limit: full torque at 0.1 rad of error; force
// range = the effort limit), <mimic> joints held to their master by a joint equality (and given
// no servo). Collision meshes are looked for as FindMesh says (with `mesh_paths`); one not found
// gives way to a box spanning its link, with a warning. Each servo's <limit velocity> goes
// along as a custom numeric (kSpeedPrefix). `notes` receives one line per addition, and one for
// the elements MuJoCo ignores (<transmission>, <gazebo>, <contact>). Throws
// std::invalid_argument naming the file (and line) for XML that is not well-formed, a root
// element other than <robot>, links that are no tree (two parents, a loop, several roots, a
// joint naming a missing link), a moving link of mass 0 or a negative mass, a bad effort limit
// or <mimic>, or MuJoCo's message.
std::string UrdfToMjcf(const std::filesystem::path& path, std::vector<std::string>* notes,
                       const std::vector<std::filesystem::path>& mesh_paths = {});

}  // namespace evogait::sim
