#pragma once

// What a learning run leaves in its output folder, and run.json read back.

#include <nlohmann/json.hpp>
#include <string>

#include "evogait/run/resolve.hpp"
#include "evogait/store/records.hpp"

namespace evogait {

// Writes into `dir` (created when missing) best.json (the best genome by parameter name, its
// fitness, flags, metrics, the summary and the configuration), gait_cycle.csv (one gait cycle
// of joint targets at the control rate), generations.csv and run.json (RunJson), each through a
// temporary file renamed into place, so nothing half-written is left (the temporaries an
// interrupted earlier write left in `dir` are removed). `record` holds the run's summary, log
// and best individual.
void WriteOutputs(const RunRecord& record, const ResolvedRun& run, const std::string& dir);
// best.json's object: the best genome by parameter name and as a vector, its fitness, flags and
// metrics, the summary and the configuration.
nlohmann::json BestJson(const RunRecord& record);

// One gait cycle of a genome's joint targets, radians, at the control rate: "t,joint,..." rows,
// as a servo script would replay them.
std::string GaitCycleCsv(const ResolvedRun& run, const Genome& genome);

// run.json: {"format": "evogait-run", "format_version": 1, "name", "config", "summary",
// "parameter_names", "best_genome", "best" {"fitness", "flags", "metrics"}, "generations",
// "robot" {"model_text", "toml_text"}, "run_id" (null for a --no-db run)}: everything the
// report and the video need. "name" is the run's name, `name` when the record has none.
nlohmann::json RunJson(const RunRecord& record, const std::string& name);
// The inverse; throws std::invalid_argument naming `where` and the missing or bad key.
RunRecord RunFromJson(const nlohmann::json& j, const std::string& where);

}  // namespace evogait
