#pragma once

// ROBOTIS Dynamixel Protocol 2.0: packets, CRC, byte stuffing, a parser (DARwIn-OP's MX-28
// servos, seed 002, at firmware 2.0). Pure: bytes in, bytes out.

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace evogait::dynamixel2 {

inline constexpr uint8_t kBroadcastId = 0xFE;
inline constexpr uint8_t kPing = 0x01;
inline constexpr uint8_t kRead = 0x02;
inline constexpr uint8_t kWrite = 0x03;
inline constexpr uint8_t kSyncWrite = 0x83;
inline constexpr uint8_t kStatus = 0x55;
// The MX-28's control table at firmware 2.0 (the X series' layout): address, size in bytes.
inline constexpr uint16_t kModelNumber = 0;            // 2, read-only: 30 for the MX-28
inline constexpr uint16_t kFirmwareVersion = 6;        // 1, read-only
inline constexpr uint16_t kTorqueEnable = 64;          // 1
inline constexpr uint16_t kProfileAcceleration = 108;  // 4, 214.577 rev/min^2 per unit, 0: none
inline constexpr uint16_t kProfileVelocity = 112;      // 4, 0.229 rev/min per unit, 0: none
inline constexpr uint16_t kGoalPosition = 116;         // 4
inline constexpr uint16_t kPresentPosition = 132;      // 4, read-only
inline constexpr uint16_t kTableSize = 147;
inline constexpr int32_t kTicksPerTurn = 4096;
// Status packet errors (the byte after the instruction).
inline constexpr uint8_t kInstructionError = 0x02;
inline constexpr uint8_t kDataLengthError = 0x05;
inline constexpr uint8_t kAccessError = 0x07;

// Protocol 2.0's CRC-16: polynomial 0x8005, initial value 0, neither input nor output
// reflected (CRC-16/BUYPASS; check value 0xFEE8 on ASCII "123456789").
uint16_t Crc16(std::span<const uint8_t> bytes);

// A whole packet: header FF FF FD 00, ID, length (little-endian: the instruction, the stuffed
// parameters and the CRC), instruction, parameters with byte stuffing (FF FF FD gets an extra
// FD), CRC low byte first. Throws std::invalid_argument for an ID above 0xFE or a packet over
// the protocol's 65535-byte length.
std::vector<uint8_t> Packet(uint8_t id, uint8_t instruction, std::span<const uint8_t> params);

// A status packet (instruction 0x55): the error byte, then the parameters.
std::vector<uint8_t> StatusPacket(uint8_t id, uint8_t error, std::span<const uint8_t> params);

// Sync Write (instruction 0x83) of `size` bytes (1, 2 or 4, little-endian) at `address` to the
// servos given, one packet to the broadcast ID. Throws std::invalid_argument for no servo, an
// ID above 0xFC or one given twice, or another size.
std::vector<uint8_t> SyncWrite(uint16_t address, uint16_t size,
                               const std::vector<std::pair<uint8_t, uint32_t>>& values);
// Sync Write of Goal Position (address 116, 4 bytes).
std::vector<uint8_t> SyncWriteGoalPosition(const std::vector<std::pair<uint8_t, int32_t>>& goals);

struct ParsedPacket {
  uint8_t id = 0;
  uint8_t instruction = 0;
  std::vector<uint8_t> params;  // unstuffed
};

// Finds packets in a byte stream fed in any pieces: resynchronizes on the header, checks the
// length and the CRC, removes the stuffing. Packets that fail are counted, never returned.
class Parser {
 public:
  std::vector<ParsedPacket> Feed(std::span<const uint8_t> bytes);
  int64_t crc_errors() const { return crc_errors_; }
  int64_t bad_packets() const { return bad_packets_; }
  // Bytes held for a packet not yet whole.
  size_t pending() const { return buffer_.size(); }
  // Gives up on them, counting a bad packet: a servo's packet timeout, when the rest of a
  // packet never comes (a sender that died mid-packet, or a corrupted length).
  void DropPending();

 private:
  std::vector<uint8_t> buffer_;
  int64_t crc_errors_ = 0;
  int64_t bad_packets_ = 0;
};

// One servo's side of the protocol, as an MX-28 at firmware 2.0 keeps it: its control table
// (model 30, firmware 41, the torque on), Ping, Read, Write and Sync Write. Pure: the caller
// sets what the servo measures (Present Position) and reads what it was told.
class ServoTable {
 public:
  explicit ServoTable(uint8_t id);
  uint8_t id() const { return id_; }
  // Applies a packet addressed to this servo (its ID, the broadcast ID, or a Sync Write that
  // names it) and returns the status packet it answers with: Ping, Read and Write to its own
  // ID are answered (errors included: an unknown instruction, a bad length, a read past the
  // table or a write to a read-only address), broadcasts and Sync Writes are not. Returns
  // whether the packet changed the table in `wrote` when given.
  std::vector<uint8_t> Handle(const ParsedPacket& packet, bool* wrote = nullptr);
  // `size` bytes (1, 2 or 4) at `address`, little-endian.
  uint32_t Get(uint16_t address, int size) const;
  void Set(uint16_t address, int size, uint32_t value);
  // Whether the last Handle() wrote bytes that include `address` (a goal, a profile).
  bool LastWriteCovers(uint16_t address) const {
    return address >= written_from_ && address < written_to_;
  }

 private:
  uint8_t Write(uint16_t address, std::span<const uint8_t> data);
  uint8_t id_;
  std::vector<uint8_t> table_;
  uint16_t written_from_ = 0, written_to_ = 0;  // the last Handle()'s write, [from, to)
};

// The Goal Positions of a Sync Write's parameters (address 116, 4 bytes each), by ID. Throws
// std::invalid_argument for a packet that is not one.
std::vector<std::pair<uint8_t, int32_t>> GoalPositions(const ParsedPacket& packet);

}  // namespace evogait::dynamixel2
