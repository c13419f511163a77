// `evogait export RUN --format csv|json`: a run's generations and individuals for pandas or a
// spreadsheet.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/csv.hpp"
#include "evogait/core/files.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {
namespace {

namespace fs = std::filesystem;

// Numbers as JSON writes them, booleans as 1 and 0, anything else (a string) quoted when it
// needs to be.
std::string CellOf(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number()) return v.dump();
  return CsvField(v.is_string() ? v.get<std::string>() : v.dump());
}

nlohmann::json IndividualJson(const IndividualRecord& s, const std::vector<std::string>& names) {
  nlohmann::json genome = nlohmann::json::object();
  for (size_t i = 0; i < s.genome.size() && i < names.size(); ++i) genome[names[i]] = s.genome[i];
  return {{"id", s.id},           {"generation", s.generation}, {"index", s.index},
          {"fitness", s.fitness}, {"episodes", s.episodes},     {"flags", s.flags},
          {"genome", genome},     {"normalized", s.normalized}, {"metrics", s.metrics}};
}

// Nested objects and arrays as dotted columns, at any depth: metrics.mean_speed, flags.fell,
// genome.period_s, metrics.servo_limit_share.11.
void Flatten(const std::string& prefix, const nlohmann::json& v, nlohmann::json& out) {
  if (v.is_object()) {
    for (const auto& [k, x] : v.items()) Flatten(prefix.empty() ? k : prefix + "." + k, x, out);
  } else if (v.is_array()) {
    for (size_t i = 0; i < v.size(); ++i) Flatten(fmt::format("{}.{}", prefix, i), v[i], out);
  } else {
    out[prefix] = v;
  }
}

// One row per object, its nested objects and arrays flattened into dotted columns.
std::string Csv(const std::vector<nlohmann::json>& rows) {
  // Identity first, then the rest by name.
  std::vector<std::string> columns = {"id", "generation", "index", "fitness"};
  std::set<std::string> seen(columns.begin(), columns.end());
  std::vector<nlohmann::json> flat;
  for (const nlohmann::json& r : rows) {
    nlohmann::json f = nlohmann::json::object();
    Flatten("", r, f);
    for (const auto& [k, v] : f.items()) {
      if (seen.insert(k).second) columns.push_back(k);
    }
    flat.push_back(std::move(f));
  }
  std::erase_if(columns, [&](const std::string& c) {
    return std::none_of(flat.begin(), flat.end(),
                        [&](const nlohmann::json& f) { return f.contains(c); });
  });
  std::string out = fmt::format("{}\n", fmt::join(columns, ","));
  for (const nlohmann::json& f : flat) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) out += ",";
      if (f.contains(columns[c])) out += CellOf(f[columns[c]]);
    }
    out += "\n";
  }
  return out;
}

}  // namespace

void AddExport(CLI::App& app, int& status) {
  struct Options {
    std::string run, db = kDefaultDbFile, format = "csv", output;
    bool force = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Export a recorded run's generations and individuals (genome, fitness, flags, every "
      "episode metric): --format csv writes generations.csv and individuals.csv into a folder, "
      "--format json one object {run, generations, individuals} to a file or stdout. Files "
      "already there are kept unless --force.");
  cmd->add_option("RUN", o->run, "Run id (see evogait runs)")->required();
  AddDbOption(*cmd, o->db);
  cmd->add_option("--format", o->format, "csv or json")->capture_default_str();
  cmd->add_option("-o,--out", o->output,
                  "csv: the folder (default run-RUN); json: the file (default: stdout)");
  cmd->add_option("--output", o->output)->group("");  // the earlier spelling
  cmd->add_flag("--force", o->force, "Overwrite files already there");
  cmd->footer(
      "Examples:\n"
      "  # generations.csv and individuals.csv in run-3/\n"
      "  evogait export 3\n"
      "  # one JSON file\n"
      "  evogait export 3 --format json -o 3.json\n"
      "  # replace what out/ holds\n"
      "  evogait export 3 -o out --force");
  cmd->callback([o, &status] {
    if (o->format != "csv" && o->format != "json") {
      throw std::invalid_argument(fmt::format("--format must be csv or json, got '{}'", o->format));
    }
    // Refused before anything is read, so that nothing is half-replaced.
    auto refuse_existing = [&](const fs::path& file) {
      if (!o->force && fs::exists(file)) {
        throw std::invalid_argument(
            fmt::format("-o: '{}' exists; --force overwrites it", file.string()));
      }
    };
    const int64_t id_checked = RunStore::ParseRunId(o->run);
    if (o->format == "json" && !o->output.empty()) refuse_existing(o->output);
    if (o->format == "csv") {
      const fs::path dir =
          o->output.empty() ? fs::path(fmt::format("run-{}", id_checked)) : fs::path(o->output);
      refuse_existing(dir / "generations.csv");
      refuse_existing(dir / "individuals.csv");
    }
    const int64_t id = RunStore::ParseRunId(o->run);
    const RunStore store(o->db, RunStore::Mode::kExisting);
    const RunRecord run = store.Load(id);
    std::vector<nlohmann::json> generations, individuals;
    for (const GenerationStats& g : store.Generations(id)) {
      nlohmann::json j = g;
      j.erase("sim_s");  // not kept by the store
      generations.push_back(std::move(j));
    }
    for (const IndividualRecord& s : store.Individuals(id)) {
      individuals.push_back(IndividualJson(s, run.parameter_names));
    }
    if (o->format == "json") {
      nlohmann::json run_json = RunRowJson(run);
      run_json["config"] = run.config;
      run_json["summary"] = run.summary;
      const nlohmann::json j = {
          {"run", run_json}, {"generations", generations}, {"individuals", individuals}};
      if (o->output.empty()) {
        std::cout << j.dump(2) << "\n";
      } else {
        WriteFileAtomically(o->output, j.dump(2) + "\n");
        std::cerr << fmt::format("wrote {}\n", o->output);
      }
    } else {
      const fs::path dir =
          o->output.empty() ? fs::path(fmt::format("run-{}", id)) : fs::path(o->output);
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec || !fs::is_directory(dir)) {
        throw std::invalid_argument(fmt::format("-o: cannot create the folder '{}'", dir.string()));
      }
      for (nlohmann::json& i : individuals) i.erase("normalized");
      WriteFileAtomically(dir / "generations.csv", Csv(generations));
      WriteFileAtomically(dir / "individuals.csv", Csv(individuals));
      std::cerr << fmt::format("wrote {}/generations.csv, individuals.csv ({} individuals)\n",
                               dir.string(), individuals.size());
    }
    status = 0;
  });
}

}  // namespace evogait::cli
