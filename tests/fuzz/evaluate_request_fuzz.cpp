// The ask/tell server of `evogait evaluate --stdio` over any line: a request either parses or
// is refused with std::invalid_argument, and the server answers every line with one line of
// JSON holding the op or an error (short episodes, so that a valid batch costs little).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "evogait/run/evaluate_server.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evogait;
  static const ResolvedRun run = [] {
    LearnConfig c;
    c.robot = "quadruped";
    c.workers = 1;
    c.Set("episode.duration=0.02");
    c.Set("episode.settle=0");
    return Resolve(c);
  }();
  static EvaluateServer server(run, 1);
  const std::string line = fuzz::Text(data, size);
  fuzz::Refused([&] { ParseEvaluateRequest(line); });
  // One line per request: the server's answers never hold a newline.
  const std::string answer = server.Handle(line);
  if (answer.find('\n') != std::string::npos) std::abort();
  const nlohmann::json a = nlohmann::json::parse(answer);
  if (!a.is_object() || !(a.contains("error") || a.contains("op")) || a["protocol"] != 1) {
    std::abort();
  }
  return 0;
}
