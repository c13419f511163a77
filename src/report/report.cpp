// The HTML report: a run's data, its best individual walked again and turned into body poses
// and geoms for the three.js viewer in web/, all in one HTML page.
#include "evogait/report/report.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "evogait/core/files.hpp"
#include "evogait/core/version.hpp"
#include "evogait/gait/gait.hpp"
#include "geom_groups.hpp"

namespace evogait {
namespace {

// Four decimals (0.1 mm, 0.1 mrad) are far below what a replay shows and keep the page small.
double Round(double x, double scale = 1e4) {
  return std::isfinite(x) ? std::round(x * scale) / scale : 0.0;
}

// Six significant digits: the optimizer's counters span many decades (a step size of 1e-9,
// a condition number of 1e14), far more than a plot tells apart.
double Significant(double x) {
  if (x == 0 || !std::isfinite(x)) return x;
  const double scale = std::pow(10.0, 5 - std::floor(std::log10(std::abs(x))));
  return std::round(x * scale) / scale;
}

const char* GeomTypeName(int type) {
  switch (type) {
    case mjGEOM_PLANE:
      return "plane";
    case mjGEOM_SPHERE:
      return "sphere";
    case mjGEOM_CAPSULE:
      return "capsule";
    case mjGEOM_ELLIPSOID:
      return "ellipsoid";
    case mjGEOM_CYLINDER:
      return "cylinder";
    case mjGEOM_BOX:
      return "box";
    case mjGEOM_MESH:
      return "mesh";
    default:
      return nullptr;  // height fields are not drawn
  }
}

double Wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

Replay ReplayBest(const RecordedRun& run, const ReplaySettings& settings) {
  if (!run.record.best) {
    throw std::invalid_argument(fmt::format("run '{}': no individual to replay", run.label));
  }
  const LearnSetup& setup = run.resolved.setup;
  Replay out;
  out.robot = setup.task.robot;
  EpisodeSettings episode = setup.task.episode;
  episode.stop_on_fall = episode.stop_on_fall && settings.stop_on_fall;
  if (settings.seconds > 0) episode.duration = settings.seconds;
  episode.record = true;
  episode.record_dt = settings.frame_dt;
  std::unique_ptr<GaitController> controller =
      setup.task.gait->Controller(*out.robot, run.record.best->genome);
  Episode ep(out.robot);
  out.metrics = ep.Run(*controller, episode, {}, nullptr, &out.trajectory);
  return out;
}

nlohmann::json ModelGeomsJson(const mjModel* m) {
  nlohmann::json geoms = nlohmann::json::array();
  nlohmann::json meshes = nlohmann::json::array();
  std::vector<int> mesh_index(m->nmesh, -1);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* type = GeomTypeName(m->geom_type[g]);
    if (!type || !report::DrawsGroup(m, m->geom_group[g])) continue;
    const float* rgba = report::GeomRgba(m, g);
    if (rgba[3] <= 0) continue;
    nlohmann::json geom = {
        {"body", m->geom_bodyid[g]},
        {"type", type},
        {"size",
         {Round(m->geom_size[3 * g]), Round(m->geom_size[3 * g + 1]),
          Round(m->geom_size[3 * g + 2])}},
        {"pos",
         {Round(m->geom_pos[3 * g]), Round(m->geom_pos[3 * g + 1]), Round(m->geom_pos[3 * g + 2])}},
        {"quat",
         {Round(m->geom_quat[4 * g]), Round(m->geom_quat[4 * g + 1]),
          Round(m->geom_quat[4 * g + 2]), Round(m->geom_quat[4 * g + 3])}},
        {"rgba",
         {Round(rgba[0], 1e3), Round(rgba[1], 1e3), Round(rgba[2], 1e3), Round(rgba[3], 1e3)}}};
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name) geom["name"] = name;
    if (m->geom_type[g] == mjGEOM_MESH) {
      const int id = m->geom_dataid[g];
      if (id < 0) continue;
      if (mesh_index[id] < 0) {
        nlohmann::json vert = nlohmann::json::array(), face = nlohmann::json::array();
        for (int v = 0; v < 3 * m->mesh_vertnum[id]; ++v) {
          vert.push_back(Round(m->mesh_vert[3 * m->mesh_vertadr[id] + v]));
        }
        for (int f = 0; f < 3 * m->mesh_facenum[id]; ++f) {
          face.push_back(m->mesh_face[3 * m->mesh_faceadr[id] + f]);
        }
        mesh_index[id] = static_cast<int>(meshes.size());
        meshes.push_back({{"vert", vert}, {"face", face}});
      }
      geom["mesh"] = mesh_index[id];
    }
    geoms.push_back(geom);
  }
  return {{"geoms", geoms}, {"meshes", meshes}};
}

nlohmann::json BodyPosesJson(const mjModel* m, const Trajectory& trajectory) {
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  if (!d) throw std::runtime_error("report: MuJoCo could not allocate mjData");
  nlohmann::json bodies = nlohmann::json::array();
  for (int b = 1; b < m->nbody; ++b) {
    const char* name = mj_id2name(m, mjOBJ_BODY, b);
    bodies.push_back(name ? std::string(name) : fmt::format("body{}", b));
  }
  nlohmann::json poses = nlohmann::json::array();
  for (const std::vector<double>& qpos : trajectory.qpos) {
    if (static_cast<int>(qpos.size()) != m->nq) {
      throw std::invalid_argument(
          fmt::format("report: a frame has {} qpos values, the model {}", qpos.size(), m->nq));
    }
    std::copy(qpos.begin(), qpos.end(), d->qpos);
    mj_kinematics(m, d.get());
    nlohmann::json frame = nlohmann::json::array();
    for (int b = 1; b < m->nbody; ++b) {
      for (int k = 0; k < 3; ++k) frame.push_back(Round(d->xpos[3 * b + k]));
      for (int k = 0; k < 4; ++k) frame.push_back(Round(d->xquat[4 * b + k]));
    }
    poses.push_back(std::move(frame));
  }
  return {{"bodies", bodies}, {"poses", poses}};
}

nlohmann::json ReplaySeriesJson(const Robot& robot, const Trajectory& trajectory) {
  const mjModel* m = robot.model();
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  if (!d) throw std::runtime_error("report: MuJoCo could not allocate mjData");
  const int torso = robot.torso_body();
  const size_t frames = trajectory.qpos.size();
  std::vector<double> x(frames), z(frames), roll(frames), pitch(frames), yaw(frames);
  double roll_prev = 0, yaw_prev = 0;
  for (size_t f = 0; f < frames; ++f) {
    std::copy(trajectory.qpos[f].begin(), trajectory.qpos[f].end(), d->qpos);
    mj_kinematics(m, d.get());
    x[f] = d->xpos[3 * torso];
    z[f] = d->xpos[3 * torso + 2];
    // The same angles as the episode's metrics (ZYX Euler of the torso), unwrapped over time.
    const double* q = d->xquat + 4 * torso;
    const double qw = q[0], qx = q[1], qy = q[2], qz = q[3];
    const double r = std::atan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy));
    const double p = std::asin(std::clamp(2 * (qw * qy - qz * qx), -1.0, 1.0));
    const double yw = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
    roll[f] = f == 0 ? r : roll[f - 1] + Wrap(r - roll_prev);
    yaw[f] = f == 0 ? yw : yaw[f - 1] + Wrap(yw - yaw_prev);
    pitch[f] = p;  // asin: never wraps
    roll_prev = r;
    yaw_prev = yw;
  }
  auto rounded = [](const std::vector<double>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (double y : v) a.push_back(Round(y));
    return a;
  };
  std::vector<double> forward(frames), speed(frames);
  for (size_t f = 0; f < frames; ++f) forward[f] = x[f] - x[0];
  for (size_t f = 0; f < frames; ++f) {
    const size_t a = f > 0 ? f - 1 : f, b = f + 1 < frames ? f + 1 : f;
    const double dt = trajectory.time.size() == frames ? trajectory.time[b] - trajectory.time[a]
                                                       : (b - a) * trajectory.dt;
    speed[f] = dt > 0 ? (x[b] - x[a]) / dt : 0.0;
  }
  nlohmann::json joints = nlohmann::json::object();
  for (const ActuatedJoint& j : robot.joints()) {
    std::vector<double> v(frames);
    for (size_t f = 0; f < frames; ++f) v[f] = trajectory.qpos[f][j.qpos_adr];
    joints[j.name] = rounded(v);
  }
  nlohmann::json fallen = nlohmann::json::array();
  for (size_t f = 0; f < frames; ++f) {
    fallen.push_back(f < trajectory.fallen.size() ? int{trajectory.fallen[f]} : 0);
  }
  return {{"time", rounded(trajectory.time)},
          {"forward", rounded(forward)},
          {"speed", rounded(speed)},
          {"height", rounded(z)},
          {"roll", rounded(roll)},
          {"pitch", rounded(pitch)},
          {"yaw", rounded(yaw)},
          {"joints", joints},
          {"fallen", fallen}};
}

nlohmann::json LogJson(const std::vector<GenerationStats>& generations) {
  nlohmann::json out = {{"generation", nlohmann::json::array()},
                        {"evaluations", nlohmann::json::array()},
                        {"wall_s", nlohmann::json::array()},
                        {"best", nlohmann::json::array()},
                        {"generation_best", nlohmann::json::array()},
                        {"mean", nlohmann::json::array()},
                        {"sd", nlohmann::json::array()}};
  // The optimizer's counters, one array per name over the generations (null where a
  // generation lacks it: a restart may change what is counted).
  nlohmann::json stats = nlohmann::json::object();
  for (const GenerationStats& r : generations) {
    for (const auto& [name, value] : r.stats) stats[name] = nlohmann::json::array();
  }
  for (const GenerationStats& r : generations) {
    for (auto& [name, values] : stats.items()) {
      const auto it = r.stats.find(name);
      values.push_back(it != r.stats.end() && std::isfinite(it->second)
                           ? nlohmann::json(Significant(it->second))
                           : nlohmann::json());
    }
    out["generation"].push_back(r.generation);
    out["evaluations"].push_back(r.evaluations);
    out["wall_s"].push_back(Round(r.wall_s, 1e3));
    out["best"].push_back(Round(r.best_fitness, 1e6));
    out["generation_best"].push_back(Round(r.generation_best, 1e6));
    out["mean"].push_back(Round(r.generation_mean, 1e6));
    out["sd"].push_back(Round(r.generation_sd, 1e6));
  }
  out["stats"] = std::move(stats);
  return out;
}

nlohmann::json ReportData(const std::vector<RecordedRun>& runs, const nlohmann::json& sweep) {
  // Every run its own name in legends and selectors, even the same run given twice.
  std::vector<std::string> names;
  for (const RecordedRun& run : runs) {
    std::string name = run.label;
    for (int k = 2; std::find(names.begin(), names.end(), name) != names.end(); ++k) {
      name = fmt::format("{} ({})", run.label, k);
    }
    names.push_back(name);
  }
  nlohmann::json out_runs = nlohmann::json::array();
  for (const RecordedRun& run : runs) {
    const RunRecord& record = run.record;
    const nlohmann::json log = LogJson(record.log);
    nlohmann::json parameters = nlohmann::json::object();
    const std::vector<double>& genome = record.best ? record.best->genome : std::vector<double>{};
    for (size_t i = 0; i < genome.size() && i < record.parameter_names.size(); ++i) {
      parameters[record.parameter_names[i]] = genome[i];
    }
    // A run stopped inside its first generation has nothing to replay yet: shown as far as it
    // got.
    nlohmann::json r = nullptr;
    if (record.best) {
      const Replay replay = ReplayBest(run);
      const mjModel* m = replay.robot->model();
      r = ModelGeomsJson(m);
      r.update(BodyPosesJson(m, replay.trajectory));
      r["dt"] = replay.trajectory.dt;
      r["torso"] = replay.robot->torso_body() - 1;  // index into "bodies"
      r["series"] = ReplaySeriesJson(*replay.robot, replay.trajectory);
      r["metrics"] = replay.metrics.ToJson();
    }
    nlohmann::json best = nullptr;
    if (record.best) {
      best = {{"fitness", record.best->fitness},
              {"flags", record.best->flags},
              {"metrics", record.best->metrics}};
    }
    out_runs.push_back({{"name", names[out_runs.size()]},
                        {"config", record.config},
                        {"summary", record.summary},
                        {"best", best},
                        {"parameters", parameters},
                        {"log", log},
                        {"replay", r}});
  }
  return {{"generator", fmt::format("evogait {}", kVersion)}, {"runs", out_runs}, {"sweep", sweep}};
}

std::string ViewerHtml(const std::string& title, const std::string& element_id,
                       const nlohmann::json& data) {
  const std::string text = data.dump();
  // Inside <script> only "</" could end the element early; "<\/" is the same JSON string.
  std::string safe;
  safe.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += text[i];
    }
  }
  std::string escaped_title;
  for (char ch : title) {
    if (ch == '<') {
      escaped_title += "&lt;";
    } else if (ch == '&') {
      escaped_title += "&amp;";
    } else {
      escaped_title += ch;
    }
  }
  std::string html;
  const std::string_view bundle = ViewerBundle();
  html.reserve(safe.size() + bundle.size() + 1024);
  html += "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + escaped_title + "</title>\n</head>\n<body>\n";
  html += "<div id=\"app\"></div>\n";
  html += "<script type=\"application/json\" id=\"" + element_id + "\">";
  html += safe;
  html += "</script>\n<script>\n";
  html += bundle;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

std::string ReportHtml(const std::vector<RecordedRun>& runs, const nlohmann::json& sweep) {
  if (runs.empty()) throw std::invalid_argument("report: no run given");
  const nlohmann::json data = ReportData(runs, sweep);
  std::string title = "evogait report: ";
  for (size_t i = 0; i < data["runs"].size(); ++i) {
    title += (i ? ", " : "") + data["runs"][i]["name"].get<std::string>();
  }
  return ViewerHtml(title, "evogait-data", data);
}

void WriteReport(const std::vector<RecordedRun>& runs, const std::string& path,
                 const nlohmann::json& sweep) {
  WriteFileAtomically(path, ReportHtml(runs, sweep));
}

}  // namespace evogait
