// What the commands share: the options of a run, the run database options, the progress line
// and Ctrl-C while learning, and a finished run's outputs and closing lines.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "evogait/eval/mpi.hpp"
#include "evogait/run/config.hpp"
#include "evogait/run/recorded.hpp"
#include "evogait/run/recording.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/store/store.hpp"

namespace evogait::cli {

// "running or killed" for a run the database says is running: its process may have died.
std::string StatusText(const RunRecord& run);

// --db FILE on a command (default evogait.db in the working folder).
CLI::Option* AddDbOption(CLI::App& cmd, std::string& db);

// Every integer option of `app` and its subcommands (--budget, --seed, --workers, ...) refuses
// text that is not an integer in its range, naming the text given. Call after defining them all.
void CheckIntegerOptions(CLI::App& app);

// The options that make a run's configuration (learn and sweep): --robot, --model, --task,
// --gait, --optimizer, --fitness, --budget, --time-limit, --workers, --seed, --set, --config.
struct ConfigOptions {
  LearnConfig given;  // what the options parsed into
  std::vector<std::string> sets;
  std::string config_file;
  bool no_stand = false;
  CLI::App* cmd = nullptr;
  bool Given(const char* option) const { return cmd->count(option) > 0; }
  // The file first, then the options actually given on the command line over it.
  LearnConfig Build() const;
};
// `what` words the budget's help ("Evaluations", "Evaluations per run").
void AddConfigOptions(CLI::App& cmd, ConfigOptions& o, const std::string& budget_help);

// The robot a command looks at without learning (`stand`, `robot check`): a robot (`robot_option`
// names its option or positional) or --model, one of the two.
struct RobotChoice {
  std::string robot, model;
  std::vector<std::string> mesh_paths;
};
void AddRobotChoice(CLI::App& cmd, RobotChoice& choice, const std::string& robot_option);
// Loads it; throws std::invalid_argument "COMMAND: give ROBOT_OPTION or --model" for neither.
std::shared_ptr<const Robot> LoadChosenRobot(const RobotChoice& choice, const std::string& command,
                                             const std::string& robot_option);

// `evogait robot check`'s table of a robot: what was read or inferred of it, warnings last.
void PrintRobotCheck(const Robot& robot, std::ostream& out);

// Where a new run goes, as `learn` and `live` take it: --out, --db, --no-db, --name and
// --reference-from.
struct RecordingOptions {
  std::string out = "evogait-out";
  std::string db = kDefaultDbFile;
  std::string name, reference_from;
  bool no_db = false;
};
void AddRecordingOptions(CLI::App& cmd, RecordingOptions& o);
// --reference-from RUN (seed 003 3.1's pre-stage run) applied to `config`, with a line on
// stderr. Throws std::invalid_argument with --no-db.
void ApplyReferenceFrom(LearnConfig& config, const RecordingOptions& o);
// An existing database, opened at once; none (to be created once the run starts) otherwise.
std::unique_ptr<RunStore> OpenExistingStore(const RecordingOptions& o);

// Learns a resolved run with the progress line on stderr (one live line on a terminal, a line
// per generation otherwise); Ctrl-C (SIGINT) or SIGTERM ends it at once, at its last complete
// generation (the generation under way is abandoned), with stop reason "Interrupted".
RunRecord LearnWithProgress(const ResolvedRun& run, Recording& recording,
                            const LearnCheckpoint* resume = nullptr, mpi::World* world = nullptr,
                            const mpi::Settings* mpi = nullptr);

// --mpi, --mpi-no-work-on-root, --mpi-timeout (learn, resume, sweep).
struct MpiOptions {
  bool enabled = false;
  bool no_work_on_root = false;
  double timeout_s = 60;
  mpi::Settings Settings(int workers) const;
};
void AddMpiOptions(CLI::App& cmd, MpiOptions& o);
// The MPI world of a command given --mpi (null without it): every rank calls it first thing.
// Throws std::invalid_argument when evogait was built without MPI or not started by mpirun.
std::unique_ptr<mpi::World> StartMpi(const MpiOptions& o);
// True for a rank other than 0 of a --mpi command: it prints nothing of bad input and exits 0
// (rank 0 says it once and exits 2 for the job). Read from the launcher's environment.
bool QuietRank(int argc, char** argv);

// The closing lines on stderr, the outputs in `out` (best.json, gait_cycle.csv,
// generations.csv, run.json, report.html and with `video` best.mp4), and with `json` the
// summary on stdout. Returns the exit status (130 when interrupted).
int FinishLearning(const RunRecord& record, const ResolvedRun& run, const Recording& recording,
                   const std::string& out, bool json, bool video = false);

// A RUN argument of report and video: true for an output folder of learn (any folder: it is
// checked when read), false for run ids ("7", "3-8"); throws "'X' is neither a run id (7, 3-8)
// nor an output folder of evogait learn" for anything else.
bool IsRunFolder(const std::string& arg);

// Refuses, before parsing, a command or an option that does not exist, naming it and the nearest
// that does ("unknown command 'lern'; did you mean 'learn'?", "learn: unknown option
// '--bugdet'; did you mean '--budget'?"), where CLI11 alone would say "A subcommand is
// required" or list the leftover words.
void CheckWords(CLI::App& app, int argc, const char* const* argv);

// Ctrl-C (SIGINT) and SIGTERM request a stop while a guard lives (the previous handlers are
// put back after it): requested() tells.
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
  static bool requested();

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

// `text` safe for a terminal: control characters (newlines, tabs, escape sequences) written as
// C escapes (\n, \t, \x1b), a backslash doubled; what the database keeps is not changed.
std::string Printable(std::string_view text);

// RUN as `video` and `servo` take it: a run id of `db` with its `rank`-th best individual, or
// an output folder of learn (rank 1 only). Throws std::invalid_argument for a bad rank and for
// a run with no individual yet.
RecordedRun LoadRunWithBest(const std::string& arg, const std::string& db, int64_t rank);

// Refuses an unusable output folder before spending a minute learning.
void CheckOutFolder(const std::string& out);

}  // namespace evogait::cli
