// The commands of the evogait program, one source file each (src/cli/<command>_cmd.cpp). Each
// Add* registers its subcommand; its callback sets `status` (0 on success) and throws
// std::invalid_argument for bad input, which main() turns into one line and exit status 2.
#pragma once

#include <CLI/CLI.hpp>

namespace evogait::cli {

void AddLearn(CLI::App& app, int& status);
void AddResume(CLI::App& app, int& status);
void AddRuns(CLI::App& app, int& status);
void AddShow(CLI::App& app, int& status);
void AddExport(CLI::App& app, int& status);
void AddReplay(CLI::App& app, int& status);
void AddReport(CLI::App& app, int& status);
void AddVideo(CLI::App& app, int& status);
void AddSweep(CLI::App& app, int& status);
void AddTable(CLI::App& app, int& status);
void AddBenchOptimizers(CLI::App& bench, int& status);
void AddBenchThroughput(CLI::App& bench, int& status);
void AddBenchGetup(CLI::App& bench, int& status);
void AddLive(CLI::App& app, int& status);

}  // namespace evogait::cli
