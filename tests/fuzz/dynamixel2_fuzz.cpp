// The Dynamixel Protocol 2.0 parser over any bytes, in any pieces: every packet it returns has
// a good CRC, and written again with Packet() it is the same packet; a servo's control table
// takes every such packet, and whatever it answers is one whole status packet of its own ID.
#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "evogait/servo/dynamixel2.hpp"
#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace evogait::dynamixel2;
  const std::span<const uint8_t> bytes(data, size);
  Parser whole, pieces;
  const std::vector<ParsedPacket> got = whole.Feed(bytes);
  size_t again = 0;
  for (size_t i = 0; i < size; i += 5)
    again += pieces.Feed(bytes.subspan(i, std::min<size_t>(5, size - i))).size();
  if (again != got.size()) std::abort();
  ServoTable servo(1);
  for (const ParsedPacket& p : got) {
    const std::vector<uint8_t> answer = servo.Handle(p);
    if (!answer.empty()) {
      Parser status;
      const std::vector<ParsedPacket> a = status.Feed(answer);
      if (a.size() != 1 || a[0].id != 1 || a[0].instruction != kStatus) std::abort();
    }
    if (p.id > kBroadcastId) continue;  // 0xFF: no packet of ours, but a parser reads it
    Parser reread;
    const std::vector<ParsedPacket> back = reread.Feed(Packet(p.id, p.instruction, p.params));
    if (back.size() != 1 || back[0].params != p.params || back[0].instruction != p.instruction) {
      std::abort();
    }
    if (p.instruction == kSyncWrite) {
      evogait::fuzz::Refused([&] { GoalPositions(p); });
    }
  }
  return 0;
}
