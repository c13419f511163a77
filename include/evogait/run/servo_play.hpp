#pragma once

// Playing an exported gait to a servo controller over a serial line (`evogait servo play`):
// one row every dt on absolute deadlines (no drift over minutes), a stop request answered by
// a ramp from where the gait is back to the standing pose.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "evogait/run/servo_export.hpp"

namespace evogait {

// A serial port opened raw (termios: no echo, no line discipline, 8N1) at a baud rate. Throws
// std::invalid_argument "--port DEV: ..." for a device that does not exist or is no terminal,
// and "--baud B: ..." for a rate the driver refuses.
class SerialPort {
 public:
  SerialPort(const std::string& device, int baud);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  // All of `bytes`, or std::runtime_error naming the device.
  void Write(std::span<const uint8_t> bytes);
  int fd() const { return fd_; }

 private:
  std::string device_;
  int fd_ = -1;
};

struct PlayStats {
  int64_t rows = 0;        // rows sent, the stop ramp's included
  bool stopped = false;    // a stop request ended the gait early
  double p50_late_ms = 0;  // how late each write began against its deadline
  double p99_late_ms = 0;
  double max_late_ms = 0;
  double wall_s = 0;
  bool realtime = false;  // paced at real-time priority (SCHED_FIFO): where the system allows
};

// Sends samples.rad row by row to `send` at t0 + k dt (steady clock, absolute deadlines).
// When `stop` answers true (polled before each row), the gait gives way to a ramp of
// `ramp_s` from the current row to the last row of samples (the standing pose). `paced`
// false sends at once (a dry run); `send` gets the row's index and its scheduled time.
PlayStats PlayServoRows(
    const ServoSamples& samples, double ramp_s,
    const std::function<void(size_t row, double t, const std::vector<double>&)>& send,
    const std::function<bool()>& stop, bool paced = true);

}  // namespace evogait
