// `evogait report OUT... -o report.html`: one self-contained HTML page of one or several runs.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "evogait/report.hpp"

namespace evogait::cli {

void AddReport(CLI::App& app, int& status) {
  struct Options {
    std::vector<std::string> runs;
    std::string out = "report.html";
    bool json = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Write one self-contained HTML report (works offline from file://) of one or more runs: "
      "configuration and summary, learning curves (best so far, best of each generation, mean "
      "+- sd, against evaluations or wall time; several runs drawn together), the best "
      "individual's forward position, speed, torso height, roll/pitch/yaw and joint angles over "
      "time, and its 3-D replay (play/pause, speed, scrub bar, camera following the robot).");
  cmd->add_option("runs", o->runs, "Output folders of evogait learn (--out)")->required();
  cmd->add_option("-o,--out", o->out, "The HTML file to write")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print {\"path\", \"bytes\", \"runs\"} on stdout");
  cmd->callback([o, &status] {
    std::vector<ReportRun> runs;
    for (const std::string& dir : o->runs) runs.push_back(LoadReportRun(dir));
    const std::filesystem::path out(o->out);
    if (out.has_parent_path() && !std::filesystem::is_directory(out.parent_path())) {
      throw std::invalid_argument(
          fmt::format("--out: folder '{}' does not exist", out.parent_path().string()));
    }
    WriteReport(runs, o->out);
    const auto bytes = std::filesystem::file_size(out);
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
