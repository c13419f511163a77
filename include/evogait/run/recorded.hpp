#pragma once

// Recorded runs read back and resolved: what replay, report and video work on.

#include <cstdint>
#include <string>

#include "evogait/eval/evaluator.hpp"
#include "evogait/run/resolve.hpp"
#include "evogait/store/store.hpp"

namespace evogait {

// A recorded run with one of its individuals (record.best: the best unless asked otherwise),
// resolved again from what it recorded.
struct RecordedRun {
  std::string label;  // how a report names it: "name #7", or "name (folder)" without an id
  RunRecord record;   // with its generation log
  ResolvedRun resolved;
};

// Run `run_id` of the store with its `rank`-th best individual (1: the best; none when the run
// has no complete generation yet). A run not finished (killed, or still running) gets a summary
// made from its counters so far. Throws the
// store's std::invalid_argument for an unknown id or a rank beyond the individuals.
RecordedRun LoadRecordedRun(const RunStore& store, int64_t run_id, int64_t rank = 1);
// The run an output folder of `evogait learn` holds (its run.json). Throws
// std::invalid_argument naming the folder or the file when it is not one.
RecordedRun LoadRecordedRun(const std::string& folder);

// The individual of `store` scored again as it was when recorded: the same episodes, the same
// randomness (seed, generation, index). A live run's trial began where the trials before it
// left the robot: the session is restored from the checkpoint of the generation before and
// walks the trials of the generation up to this one again.
Evaluation Reevaluate(const ResolvedRun& run, const RunStore& store,
                      const IndividualRecord& individual);

}  // namespace evogait
