// The commands of the evogait program, one source file each (src/cli/<command>_cmd.cpp). Each
// Add* registers its subcommand; its callback sets `status` (0 on success) and throws
// std::invalid_argument for bad input, which main() turns into one line and exit status 2.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <ostream>

namespace evogait::cli {

void AddLearn(CLI::App& app, int& status);
void AddResume(CLI::App& app, int& status);
void AddRuns(CLI::App& app, int& status);
void AddShow(CLI::App& app, int& status);
void AddExport(CLI::App& app, int& status);
void AddReplay(CLI::App& app, int& status);
void AddEvaluate(CLI::App& app, int& status);
void AddReport(CLI::App& app, int& status);
void AddDashboard(CLI::App& app, int& status);
void AddVideo(CLI::App& app, int& status);
void AddSweep(CLI::App& app, int& status);
void AddTable(CLI::App& app, int& status);
void AddBenchOptimizers(CLI::App& bench, int& status);
void AddBenchThroughput(CLI::App& bench, int& status);
void AddBenchGetup(CLI::App& bench, int& status);
void AddBenchHardware(CLI::App& bench, int& status);
void AddBenchRobustness(CLI::App& bench, int& status);
void AddBenchMpi(CLI::App& bench, int& status);
void AddLive(CLI::App& app, int& status);
void AddStand(CLI::App& app, int& status);
void AddRobot(CLI::App& app, int& status);
void AddServo(CLI::App& app, int& status);

// The common end of the bench commands: a --json flag and a callback that runs the bench
// (progress on stderr) and prints its JSON object with --json, else its tables.
void AddBenchRun(CLI::App& cmd, int& status, std::function<nlohmann::json()> run,
                 std::function<void(const nlohmann::json&, std::ostream&)> print);

}  // namespace evogait::cli
