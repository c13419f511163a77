// `evogait report RUN... -o report.html`: one self-contained HTML page of one or several runs,
// each a run id of the database or an output folder of learn; --sweep: a sweep's runs and table.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/report/report.hpp"
#include "evogait/store/store.hpp"
#include "evogait/store/table.hpp"

namespace evogait::cli {

void AddReport(CLI::App& app, int& status) {
  struct Options {
    std::vector<std::string> runs;
    std::string out = "report.html", db = kDefaultDbFile, sweep;
    double target = 2;
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write one self-contained HTML report (works offline from file://) of one or more runs: "
      "configuration and summary, learning curves (best so far, best of each generation, mean "
      "+- sd, against evaluations or wall time; several runs drawn together), the best "
      "individual's forward position, speed, torso height, roll/pitch/yaw and joint angles over "
      "time, and its 3-D replay (play/pause, speed, scrub bar, camera following the robot). "
      "Each RUN is a run id of the database (7, or a range 3-8) or an output folder of "
      "evogait learn (so a --no-db run has its report too). --sweep ID adds every run of the "
      "sweep and the sweep's table (seed 002 Appendix F, as `evogait table --style seed002`).");
  cmd->add_option("runs", o->runs, "Run ids or ranges (3 5 7-12), or output folders of learn");
  cmd->add_option("--sweep", o->sweep, "Every run of this sweep (after RUNS) and its table");
  AddDbOption(*cmd, o->db);
  cmd->add_option("--target", o->target,
                  "The sweep table's fitness to reach (# Individuals for f >= TARGET)")
      ->capture_default_str();
  cmd->add_option("-o,--out", o->out, "The HTML file to write")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print {\"path\", \"bytes\", \"runs\"} on stdout");
  cmd->footer(
      "Examples:\n"
      "  # report.html of run 3\n"
      "  evogait report 3\n"
      "  # two runs side by side\n"
      "  evogait report 3 5 -o compare.html");
  cmd->callback([o, &status] {
    namespace fs = std::filesystem;
    if (o->runs.empty() && o->sweep.empty()) {
      throw std::invalid_argument("report: give run ids, output folders of learn or --sweep ID");
    }
    const fs::path out(o->out);
    if (out.has_parent_path() && !fs::is_directory(out.parent_path())) {
      throw std::invalid_argument(
          fmt::format("--out: folder '{}' does not exist", out.parent_path().string()));
    }
    // Each argument in order: a folder is a learn output, anything else run ids ("7", "3-8").
    struct Source {
      std::string folder;
      int64_t run_id = 0;
    };
    std::vector<Source> sources;
    std::vector<int64_t> ids;
    for (const std::string& arg : o->runs) {
      if (IsRunFolder(arg)) {
        sources.push_back({arg, 0});
        continue;
      }
      for (const int64_t id : ParseRunList({arg})) {
        if (std::find(ids.begin(), ids.end(), id) != ids.end()) continue;
        ids.push_back(id);
        sources.push_back({"", id});
      }
    }
    std::unique_ptr<RunStore> store;
    if (!ids.empty() || !o->sweep.empty()) {
      store = std::make_unique<RunStore>(o->db, RunStore::Mode::kExisting);
    }
    nlohmann::json sweep_table = nullptr;
    if (!o->sweep.empty()) {
      const int64_t sweep_id = RunStore::ParseRunId(o->sweep);
      const nlohmann::json sweep = store->Sweep(sweep_id);
      std::vector<Seed002Row> rows;
      for (const nlohmann::json& id : sweep.at("runs")) {
        const int64_t run = id.get<int64_t>();
        rows.push_back(Seed002RowOf(*store, run, o->target));
        if (std::find(ids.begin(), ids.end(), run) != ids.end()) continue;
        ids.push_back(run);
        sources.push_back({"", run});
      }
      if (rows.empty()) throw std::invalid_argument(fmt::format("sweep {} has no run", sweep_id));
      sweep_table = Seed002TableJson(rows, o->target);
      const std::string name = sweep.value("name", std::string());
      sweep_table["title"] = name.empty() ? fmt::format("sweep {}", sweep_id)
                                          : fmt::format("sweep {} ({})", sweep_id, name);
      sweep_table["grid"] = sweep.at("grid");
    }
    std::vector<RecordedRun> runs;
    for (const Source& s : sources) {
      if (!s.folder.empty()) {
        runs.push_back(LoadRecordedRun(s.folder));
        continue;
      }
      const RunRecord stored = store->Load(s.run_id);  // an unknown id: the store's message
      if (stored.status != "finished") {
        std::cerr << fmt::format("note: run {} is {}; its report shows it so far\n", s.run_id,
                                 StatusText(stored));
      }
      runs.push_back(LoadRecordedRun(*store, s.run_id));
    }
    WriteReport(runs, o->out, sweep_table);
    const auto bytes = fs::file_size(out);
    std::cerr << fmt::format("wrote {} ({:.2f} MB, {} run{})\n", o->out, bytes / 1e6, runs.size(),
                             runs.size() == 1 ? "" : "s");
    if (o->json) {
      std::cout << nlohmann::json{{"path", o->out}, {"bytes", bytes}, {"runs", runs.size()}}.dump(2)
                << "\n";
    }
    status = 0;
  });
}

}  // namespace evogait::cli
