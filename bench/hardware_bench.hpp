#pragma once

// `evogait bench hardware`: what the way to the servos costs a gait. The same gait, from the
// same start (the export's ramp from standing), walked in plain simulation, under the
// hardware's effects on the commands (the servo rate, quantization to the servo's step, the
// serial line's transmission time as latency), and for real through `servo play` into
// `servo emulate` over a pseudo-terminal in wall-clock time; plus seed 000 Table 5's
// comparison of sequential and parallel servo updates.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "evogait/run/resolve.hpp"

namespace evogait::bench {

struct HardwareBenchOptions {
  std::string robot = "quadruped";  // when no gait is given: learned first with its defaults
  int64_t budget = 1800;            // evaluations of that learn run
  uint64_t seed = 1;
  int workers = 0;     // of that learn run (0: one per core); results do not depend on it
  double seconds = 0;  // gait seconds walked (whole cycles, at least); 0: the run's episode
  double ramp = -1;    // s of the start-up ramp; < 0: the run's episode.ramp, else 1
};

// A recorded gait to measure instead of learning one: the run resolved, its genome, its id.
struct HardwareBenchGait {
  const ResolvedRun* run = nullptr;
  const Genome* genome = nullptr;
  int64_t run_id = 0;
};

// Throws std::invalid_argument for bad options, or a robot whose [hardware] no serial
// protocol drives (ssc32, pwm through an SSC-32, dynamixel2), naming it.
nlohmann::json RunHardwareBench(const HardwareBenchOptions& options, const HardwareBenchGait& gait,
                                std::ostream* progress);
void PrintHardwareBench(const nlohmann::json& result, std::ostream& out);

}  // namespace evogait::bench
