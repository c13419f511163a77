#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "evogait/run/recorded.hpp"
#include "evogait/sim/episode.hpp"
#include "evogait/sim/robot.hpp"

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace evogait {

// The best individual walked again, recorded.
struct Replay {
  std::shared_ptr<const Robot> robot;
  Trajectory trajectory;
  Metrics metrics;
};

struct ReplaySettings {
  double seconds = 0;        // episode length; 0: the run's own
  double frame_dt = 0.04;    // s between recorded frames (two 50 Hz control steps)
  bool stop_on_fall = true;  // false: keep going after a fall (a video of a fixed length)
};

// Walks the run's individual (record.best) once with its resolved robot, gait and episode
// settings on nominal physics (no randomization), recording qpos at every frame. With the
// run's own episode settings and a fitness without randomized physics this is the very episode
// that was scored.
Replay ReplayBest(const RecordedRun& run, const ReplaySettings& settings = {});

// The model's visible geoms for three.js: [{"body", "type" ("plane", "sphere", "capsule",
// "ellipsoid", "cylinder", "box", "mesh"), "size" [3], "pos" [3], "quat" [w, x, y, z] (in the
// body frame), "rgba" [4], "mesh" (index into "meshes", mesh geoms only)}] under "geoms", and
// {"vert": [x, y, z, ...], "face": [i, j, k, ...]} under "meshes". Geoms of groups 3 and above
// and fully transparent ones are left out (MuJoCo's viewer hides them too).
nlohmann::json ModelGeomsJson(const mjModel* model);
// World poses of every body (the world body excluded) at every recorded frame, from
// mj_kinematics on each qpos: {"bodies": [names], "poses": [[x, y, z, qw, qx, qy, qz] * bodies
// per frame]}. Body i of "bodies" is MuJoCo body i + 1 (the geoms' "body" minus one).
nlohmann::json BodyPosesJson(const mjModel* model, const Trajectory& trajectory);
// Time series of the replay: "time", "forward" (torso x from the start, m), "speed" (m/s,
// central differences), "height" (torso z, m), "roll", "pitch", "yaw" (rad, unwrapped), and
// "joints" {name: [rad]}.
nlohmann::json ReplaySeriesJson(const Robot& robot, const Trajectory& trajectory);

// A run's generations as the viewer draws them, one array per column: "generation",
// "evaluations", "wall_s", "best" (so far), "generation_best", "mean", "sd", and "stats"
// {name: [value or null]} for the optimizer's counters (CMA-ES's sigma, axis_ratio,
// axis_length_NN, sd_PARAMETER; the GA family's diversity, restarts; ...).
nlohmann::json LogJson(const std::vector<GenerationStats>& generations);

// The data the viewer reads: {"generator", "runs": [{"name", "config", "summary", "best",
// "parameters", "log", "replay"}], "sweep"}; "sweep" is the sweep's table as given
// ({"title", "caption", "columns": [...], "rows": [[...], ...]}, see Seed002TableJson) or null.
nlohmann::json ReportData(const std::vector<RecordedRun>& runs,
                          const nlohmann::json& sweep = nullptr);
// A page of the viewer: `data` inlined as JSON in <script id="ELEMENT_ID"> ("evogait-data": a
// report; "evogait-dashboard": a dashboard page that fetches its data), then the bundle.
std::string ViewerHtml(const std::string& title, const std::string& element_id,
                       const nlohmann::json& data);
// One self-contained HTML page (the viewer bundle and the data inlined; nothing fetched).
std::string ReportHtml(const std::vector<RecordedRun>& runs, const nlohmann::json& sweep = nullptr);
// Writes ReportHtml(runs, sweep) to `path` through a temporary file renamed into place.
void WriteReport(const std::vector<RecordedRun>& runs, const std::string& path,
                 const nlohmann::json& sweep = nullptr);

// The viewer bundle built from web/ at build time (bytes, no terminating zero counted).
std::string_view ViewerBundle();

}  // namespace evogait
