#include "evogait/run/outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "evogait/core/files.hpp"
#include "evogait/gait/gait.hpp"

namespace evogait {
namespace {

// Every file an output folder gets (WriteOutputs, then the report and the video).
constexpr const char* kOutputFiles[] = {"best.json", "gait_cycle.csv", "generations.csv",
                                        "run.json",  "report.html",    "best.mp4"};

template <typename T>
T Get(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw std::invalid_argument(fmt::format("{}: missing key '{}'", where, key));
  }
  try {
    return j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(
        fmt::format("{}: key '{}' has the wrong type, got {}", where, key, j.at(key).dump()));
  }
}

nlohmann::json GenomeByName(const RunRecord& record) {
  nlohmann::json genome = nlohmann::json::object();
  if (!record.best) return genome;
  for (size_t i = 0; i < record.best->genome.size() && i < record.parameter_names.size(); ++i) {
    genome[record.parameter_names[i]] = record.best->genome[i];
  }
  return genome;
}

std::string GenerationsCsv(const RunRecord& record) {
  std::string log =
      "generation,evaluations,best_fitness,best_speed_mps,generation_best,generation_mean,"
      "generation_sd,wall_s\n";
  for (const GenerationStats& r : record.log) {
    log += fmt::format("{},{},{},{},{},{},{},{:.3f}\n", r.generation, r.evaluations, r.best_fitness,
                       r.best_speed_mps, r.generation_best, r.generation_mean, r.generation_sd,
                       r.wall_s);
  }
  return log;
}

}  // namespace

std::string GaitCycleCsv(const ResolvedRun& run, const Genome& genome) {
  const Robot& robot = run.robot();
  std::unique_ptr<GaitController> controller = run.setup.task.gait->Controller(robot, genome);
  const double period = controller->period() > 0 ? controller->period() : 1.0;
  const double dt = run.setup.task.episode.control_dt;
  const size_t n = robot.joints().size();
  StillSensors sensors(n, robot.feet().size());
  std::vector<double> targets(n, 0.0);
  std::string csv = "t";
  for (const ActuatedJoint& j : robot.joints()) csv += "," + j.name;
  csv += "\n";
  for (double t = 0; t < period - 1e-12; t += dt) {
    controller->Targets(sensors.At(t), targets);
    csv += fmt::format("{:.4f}", t);
    for (size_t i = 0; i < n; ++i) {
      csv += fmt::format(",{:.6f}",
                         std::clamp(targets[i], robot.joints()[i].lo, robot.joints()[i].hi));
    }
    csv += "\n";
  }
  return csv;
}

nlohmann::json RunJson(const RunRecord& record, const std::string& name) {
  nlohmann::json best = nullptr;
  if (record.best) {
    best = {{"fitness", record.best->fitness},
            {"flags", record.best->flags},
            {"metrics", record.best->metrics}};
  }
  return {{"format", "evogait-run"},
          {"format_version", 1},
          {"name", record.name.empty() ? name : record.name},
          {"run_id", record.id != 0 ? nlohmann::json(record.id) : nlohmann::json()},
          {"config", record.config},
          {"summary", record.summary},
          {"parameter_names", record.parameter_names},
          {"best_genome", record.best ? record.best->genome : std::vector<double>{}},
          {"best", best},
          {"generations", record.log},
          {"robot", {{"model_text", record.model_text}, {"toml_text", record.toml_text}}}};
}

RunRecord RunFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object() || j.value("format", std::string()) != "evogait-run") {
    throw std::invalid_argument(
        fmt::format("{}: not an evogait run (no \"format\": \"evogait-run\")", where));
  }
  RunRecord r;
  r.name = Get<std::string>(j, "name", where);
  r.config = Get<nlohmann::json>(j, "config", where);
  r.summary = Get<nlohmann::json>(j, "summary", where);
  r.parameter_names = Get<std::vector<std::string>>(j, "parameter_names", where);
  IndividualRecord best;
  best.genome = Get<std::vector<double>>(j, "best_genome", where);
  if (best.genome.size() != r.parameter_names.size()) {
    throw std::invalid_argument(fmt::format("{}: best_genome has {} values for {} parameter_names",
                                            where, best.genome.size(), r.parameter_names.size()));
  }
  const nlohmann::json b = Get<nlohmann::json>(j, "best", where);
  best.fitness = Get<double>(b, "fitness", where + ": best");
  best.flags = Get<nlohmann::json>(b, "flags", where + ": best");
  best.metrics = Get<nlohmann::json>(b, "metrics", where + ": best");
  r.best = std::move(best);
  for (const nlohmann::json& g : Get<nlohmann::json>(j, "generations", where)) {
    if (!g.is_object()) {
      throw std::invalid_argument(
          fmt::format("{}: generations: not an object, got {}", where, g.dump()));
    }
    r.log.push_back(g.get<GenerationStats>());
  }
  const nlohmann::json robot = Get<nlohmann::json>(j, "robot", where);
  r.model_text = Get<std::string>(robot, "model_text", where + ": robot");
  r.toml_text = Get<std::string>(robot, "toml_text", where + ": robot");
  const nlohmann::json resolved = r.config.value("resolved", nlohmann::json::object());
  r.robot = resolved.value("robot", r.summary.value("robot", std::string()));
  r.gait = resolved.value("gait", std::string());
  r.optimizer = resolved.value("optimizer", std::string());
  r.fitness = resolved.value("fitness", std::string());
  r.seed = r.config.value("seed", uint64_t{0});
  r.stop_reason = r.summary.value("stop_reason", std::string());
  r.evaluations = r.summary.value("evaluations", int64_t{0});
  r.wall_s = r.summary.value("wall_s", 0.0);
  r.best_fitness = r.best->fitness;
  if (!r.log.empty()) r.generations = r.log.back().generation;
  return r;
}

nlohmann::json BestJson(const RunRecord& record) {
  if (!record.best) throw std::logic_error("BestJson: the record holds no best individual");
  return {{"fitness", record.best->fitness}, {"flags", record.best->flags},
          {"genome", GenomeByName(record)},  {"genome_vector", record.best->genome},
          {"metrics", record.best->metrics}, {"summary", record.summary},
          {"config", record.config}};
}

void WriteOutputs(const RunRecord& record, const ResolvedRun& run, const std::string& dir) {
  namespace fs = std::filesystem;
  if (!record.best) throw std::logic_error("WriteOutputs: the record holds no best individual");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
    throw std::invalid_argument(fmt::format("--out: cannot create '{}': {}", dir, ec.message()));
  // What a kill during an earlier write into this folder left behind.
  for (const char* name : kOutputFiles)
    fs::remove(fs::path(dir) / (std::string(name) + ".tmp"), ec);
  WriteFileAtomically(fs::path(dir) / "best.json", BestJson(record).dump(2) + "\n");
  WriteFileAtomically(fs::path(dir) / "gait_cycle.csv", GaitCycleCsv(run, record.best->genome));
  WriteFileAtomically(fs::path(dir) / "generations.csv", GenerationsCsv(record));
  const std::string name = fs::path(dir).lexically_normal().filename().string();
  WriteFileAtomically(fs::path(dir) / "run.json", RunJson(record, name).dump() + "\n");
}

}  // namespace evogait
