#pragma once

// A bare MJCF model made walkable (private to src/sim): what a URDF's conversion adds, for MJCF.

#include <filesystem>
#include <string>
#include <vector>

#include "model_files.hpp"

namespace evogait::sim {

// Loads the MJCF file at `path` as a bare model (no robot.toml) and completes it as the URDF
// import does: a floor plane when the world has no plane or height field, and a free joint on
// the robot's root body when that body is welded to the world (it has no joint). `text`
// receives the MJCF used (the file's text, or the completed one), `notes` one line per addition.
// Throws std::invalid_argument naming the file and the body for a root body held by joints that
// are not a free joint (a planar model or a mechanism cannot be made free-floating) or one not in
// the file itself (an <include>), and for MuJoCo's errors.
ModelPtr LoadBareMjcf(const std::filesystem::path& path, std::string* text,
                      std::vector<std::string>* notes);

}  // namespace evogait::sim
