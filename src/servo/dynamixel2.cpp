#include "evogait/servo/dynamixel2.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace evogait::dynamixel2 {
namespace {

constexpr uint8_t kHeader[] = {0xFF, 0xFF, 0xFD, 0x00};
constexpr size_t kHeaderSize = 4;
// Header, ID, two length bytes: the length counts what follows.
constexpr size_t kPrefix = kHeaderSize + 3;

void PutLe(std::vector<uint8_t>& out, uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
}

}  // namespace

uint16_t Crc16(std::span<const uint8_t> bytes) {
  uint16_t crc = 0;
  for (const uint8_t b : bytes) {
    crc ^= static_cast<uint16_t>(b) << 8;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000) ? static_cast<uint16_t>((crc << 1) ^ 0x8005)
                           : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

std::vector<uint8_t> Packet(uint8_t id, uint8_t instruction, std::span<const uint8_t> params) {
  if (id > kBroadcastId) {
    throw std::invalid_argument(fmt::format("dynamixel2: ID must be in [0, 254], got {}", id));
  }
  // The instruction and the parameters, stuffed: FF FF FD becomes FF FF FD FD.
  std::vector<uint8_t> body = {instruction};
  for (const uint8_t b : params) {
    body.push_back(b);
    const size_t n = body.size();
    if (n >= 3 && body[n - 3] == 0xFF && body[n - 2] == 0xFF && body[n - 1] == 0xFD) {
      body.push_back(0xFD);
    }
  }
  const size_t length = body.size() + 2;  // + CRC
  if (length > 0xFFFF) {
    throw std::invalid_argument(fmt::format(
        "dynamixel2: a packet holds at most 65535 bytes after its length, got {}", length));
  }
  std::vector<uint8_t> out(std::begin(kHeader), std::end(kHeader));
  out.push_back(id);
  PutLe(out, static_cast<uint32_t>(length), 2);
  out.insert(out.end(), body.begin(), body.end());
  PutLe(out, Crc16(out), 2);
  return out;
}

std::vector<uint8_t> StatusPacket(uint8_t id, uint8_t error, std::span<const uint8_t> params) {
  std::vector<uint8_t> p = {error};
  p.insert(p.end(), params.begin(), params.end());
  return Packet(id, kStatus, p);
}

std::vector<uint8_t> SyncWrite(uint16_t address, uint16_t size,
                               const std::vector<std::pair<uint8_t, uint32_t>>& values) {
  if (values.empty()) throw std::invalid_argument("dynamixel2: a Sync Write needs a servo");
  if (size != 1 && size != 2 && size != 4) {
    throw std::invalid_argument(
        fmt::format("dynamixel2: a Sync Write writes 1, 2 or 4 bytes, got {}", size));
  }
  std::vector<uint8_t> params;
  PutLe(params, address, 2);
  PutLe(params, size, 2);
  std::vector<uint8_t> seen;
  for (const auto& [id, value] : values) {
    if (id > 0xFC) {
      throw std::invalid_argument(
          fmt::format("dynamixel2: a servo's ID must be in [0, 252], got {}", id));
    }
    if (std::find(seen.begin(), seen.end(), id) != seen.end()) {
      throw std::invalid_argument(fmt::format("dynamixel2: ID {} given twice", id));
    }
    seen.push_back(id);
    params.push_back(id);
    PutLe(params, value, size);
  }
  return Packet(kBroadcastId, kSyncWrite, params);
}

std::vector<uint8_t> SyncWriteGoalPosition(const std::vector<std::pair<uint8_t, int32_t>>& goals) {
  std::vector<std::pair<uint8_t, uint32_t>> values;
  for (const auto& [id, position] : goals) values.emplace_back(id, static_cast<uint32_t>(position));
  return SyncWrite(kGoalPosition, 4, values);
}

std::vector<ParsedPacket> Parser::Feed(std::span<const uint8_t> bytes) {
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  std::vector<ParsedPacket> out;
  size_t at = 0;
  for (;;) {
    // The next header.
    const auto start = std::search(buffer_.begin() + static_cast<ptrdiff_t>(at), buffer_.end(),
                                   std::begin(kHeader), std::end(kHeader));
    if (start == buffer_.end()) {
      // No header: keep what could be the beginning of one (but nothing already read).
      at = std::max(at, buffer_.size() > kHeaderSize - 1 ? buffer_.size() - (kHeaderSize - 1) : 0);
      break;
    }
    at = static_cast<size_t>(start - buffer_.begin());
    if (buffer_.size() - at < kPrefix) break;
    const size_t length = buffer_[at + 5] | (buffer_[at + 6] << 8);
    if (length < 3) {  // an instruction and the CRC at least
      ++bad_packets_;
      at += 1;
      continue;
    }
    if (buffer_.size() - at < kPrefix + length) break;  // the rest has not arrived
    const std::span<const uint8_t> packet(buffer_.data() + at, kPrefix + length);
    const uint16_t crc = packet[packet.size() - 2] | (packet[packet.size() - 1] << 8);
    if (Crc16(packet.first(packet.size() - 2)) != crc) {
      ++crc_errors_;
      at += 1;  // a header inside a damaged packet may start the next good one
      continue;
    }
    // The instruction and the parameters, with the stuffing removed: an FD right after
    // FF FF FD (as received, within the instruction and parameters) is not data.
    std::vector<uint8_t> body;
    for (size_t i = kPrefix; i + 2 < packet.size(); ++i) {
      const bool stuffing = packet[i] == 0xFD && i >= kPrefix + 3 && packet[i - 3] == 0xFF &&
                            packet[i - 2] == 0xFF && packet[i - 1] == 0xFD;
      if (!stuffing) body.push_back(packet[i]);
    }
    ParsedPacket p;
    p.id = packet[4];
    p.instruction = body[0];
    p.params.assign(body.begin() + 1, body.end());
    out.push_back(std::move(p));
    at += packet.size();
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<ptrdiff_t>(at));
  return out;
}

void Parser::DropPending() {
  if (buffer_.empty()) return;
  buffer_.clear();
  ++bad_packets_;
}

namespace {

// The addresses a Write may change: the EEPROM's settings after the model information and the
// ID (kept, so that the emulated bus stays the robot's), the RAM up to Goal Position; what
// follows (Realtime Tick, Moving, Present ...) is measured.
bool Writable(uint16_t address, size_t size) { return address >= 8 && address + size <= 120; }

}  // namespace

ServoTable::ServoTable(uint8_t id) : id_(id), table_(kTableSize, 0) {
  Set(kModelNumber, 2, 30);
  Set(kFirmwareVersion, 1, 41);
  Set(7, 1, id);
  Set(kTorqueEnable, 1, 1);
}

uint32_t ServoTable::Get(uint16_t address, int size) const {
  uint32_t v = 0;
  for (int i = 0; i < size; ++i) v |= static_cast<uint32_t>(table_.at(address + i)) << (8 * i);
  return v;
}

void ServoTable::Set(uint16_t address, int size, uint32_t value) {
  for (int i = 0; i < size; ++i) table_.at(address + i) = static_cast<uint8_t>(value >> (8 * i));
}

uint8_t ServoTable::Write(uint16_t address, std::span<const uint8_t> data) {
  if (data.empty()) return kDataLengthError;
  if (!Writable(address, data.size())) return kAccessError;
  std::copy(data.begin(), data.end(), table_.begin() + address);
  written_from_ = address;
  written_to_ = static_cast<uint16_t>(address + data.size());
  return 0;
}

std::vector<uint8_t> ServoTable::Handle(const ParsedPacket& p, bool* wrote) {
  if (wrote) *wrote = false;
  written_from_ = written_to_ = 0;
  const std::vector<uint8_t>& a = p.params;
  auto u16 = [&](size_t i) { return static_cast<uint16_t>(a[i] | (a[i + 1] << 8)); };
  if (p.instruction == kSyncWrite) {
    if (a.size() < 4) return {};
    const uint16_t address = u16(0), size = u16(2);
    if (size == 0) return {};
    for (size_t i = 4; i + 1 + size <= a.size(); i += 1 + size) {
      if (a[i] != id_) continue;
      const bool ok = Write(address, std::span(a).subspan(i + 1, size)) == 0;
      if (wrote) *wrote = ok;
    }
    return {};  // a Sync Write is never answered
  }
  if (p.id != id_ && p.id != kBroadcastId) return {};
  std::vector<uint8_t> answer;
  uint8_t error = 0;
  if (p.instruction == kPing) {
    answer = {static_cast<uint8_t>(Get(kModelNumber, 2)),
              static_cast<uint8_t>(Get(kModelNumber, 2) >> 8),
              static_cast<uint8_t>(Get(kFirmwareVersion, 1))};
  } else if (p.instruction == kRead) {
    if (a.size() != 4) {
      error = kDataLengthError;
    } else if (u16(0) + u16(2) > kTableSize || u16(2) == 0) {
      error = kAccessError;
    } else {
      answer.assign(table_.begin() + u16(0), table_.begin() + u16(0) + u16(2));
    }
  } else if (p.instruction == kWrite) {
    error = a.size() < 3 ? kDataLengthError : Write(u16(0), std::span(a).subspan(2));
    if (wrote) *wrote = error == 0;
  } else {
    error = kInstructionError;
  }
  // A broadcast is answered only by pings (each servo in turn); here a servo answers for itself.
  if (p.id == kBroadcastId && p.instruction != kPing) return {};
  return StatusPacket(id_, error, answer);
}

std::vector<std::pair<uint8_t, int32_t>> GoalPositions(const ParsedPacket& packet) {
  const std::vector<uint8_t>& p = packet.params;
  if (packet.instruction != kSyncWrite || p.size() < 4 || (p[0] | (p[1] << 8)) != kGoalPosition ||
      (p[2] | (p[3] << 8)) != 4 || (p.size() - 4) % 5 != 0) {
    throw std::invalid_argument("dynamixel2: not a Sync Write of Goal Position (116, 4 bytes)");
  }
  std::vector<std::pair<uint8_t, int32_t>> out;
  for (size_t i = 4; i < p.size(); i += 5) {
    const uint32_t v =
        p[i + 1] | (p[i + 2] << 8) | (p[i + 3] << 16) | (static_cast<uint32_t>(p[i + 4]) << 24);
    out.emplace_back(p[i], static_cast<int32_t>(v));
  }
  return out;
}

}  // namespace evogait::dynamixel2
