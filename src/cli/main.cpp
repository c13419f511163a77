// The evogait program: registers the commands (src/cli/*_cmd.cpp), parses, reports errors.
// Exit status: 0 on success, 2 on bad input (one line on stderr), 1 on an internal failure.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "common.hpp"
#include "evogait/core/version.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 1;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "evogait: evolves walking gaits and get-up motions for legged robots in MuJoCo, with the "
      "optimizers of four papers (micro-segmented GA, GA with command-string genes, CMA-ES, "
      "directed GA).",
      "evogait"};
  app.set_version_flag("--version", fmt::format("evogait {}", evogait::kVersion));
  app.require_subcommand(1);
  int status = 0;

  evogait::cli::AddLearn(app, status);
  evogait::cli::AddResume(app, status);
  evogait::cli::AddRuns(app, status);
  evogait::cli::AddShow(app, status);
  evogait::cli::AddExport(app, status);
  evogait::cli::AddReplay(app, status);
  evogait::cli::AddEvaluate(app, status);
  evogait::cli::AddReport(app, status);
  evogait::cli::AddDashboard(app, status);
  evogait::cli::AddVideo(app, status);
  evogait::cli::AddSweep(app, status);
  evogait::cli::AddTable(app, status);
  evogait::cli::AddStand(app, status);
  evogait::cli::AddRobot(app, status);
  evogait::cli::AddLive(app, status);
  evogait::cli::AddServo(app, status);
  CLI::App* bench = app.add_subcommand(
      "bench", "Measured figures: optimizers, throughput, getup, hardware, robustness, mpi");
  bench->require_subcommand(1);
  evogait::cli::AddBenchOptimizers(*bench, status);
  evogait::cli::AddBenchThroughput(*bench, status);
  evogait::cli::AddBenchGetup(*bench, status);
  evogait::cli::AddBenchHardware(*bench, status);
  evogait::cli::AddBenchRobustness(*bench, status);
  evogait::cli::AddBenchMpi(*bench, status);

  evogait::cli::CheckIntegerOptions(app);
  // The other ranks of an MPI job would repeat rank 0's line about bad input, and exiting
  // non-zero before rank 0 makes mpirun kill it before it says why: rank 0 reports for the job.
  const bool quiet = evogait::cli::QuietRank(argc, argv);
  try {
    evogait::cli::CheckWords(app, argc, argv);
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (quiet) return 0;
    std::cerr << "evogait: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    if (quiet) return 0;
    std::cerr << "evogait: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "evogait: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return status;
}
