#include "evogait/run/servo_play.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <thread>

#include "evogait/core/stats.hpp"
#include "evogait/sim/episode.hpp"
#include "realtime.hpp"

namespace evogait {
namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 2400:
      return B2400;
    case 9600:
      return B9600;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    case 3000000:
      return B3000000;
    case 4000000:
      return B4000000;
    default:
      return 0;
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& device, int baud) : device_(device) {
  const speed_t speed = BaudConstant(baud);
  if (speed == 0) {
    throw std::invalid_argument(fmt::format(
        "--baud {}: not a rate of the serial driver (2400, 9600, 38400, 57600, 115200, 1000000, "
        "2000000, 3000000, 4000000)",
        baud));
  }
  fd_ = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd_ < 0) {
    throw std::invalid_argument(
        fmt::format("--port {}: cannot open it: {}", device, std::strerror(errno)));
  }
  termios t{};
  if (::tcgetattr(fd_, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::invalid_argument(
        fmt::format("--port {}: not a serial port ({})", device, std::strerror(err)));
  }
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB);
  if (::cfsetispeed(&t, speed) != 0 || ::cfsetospeed(&t, speed) != 0 ||
      ::tcsetattr(fd_, TCSANOW, &t) != 0) {
    const int err = errno;
    ::close(fd_);
    throw std::invalid_argument(
        fmt::format("--baud {}: {} refuses it ({})", baud, device, std::strerror(err)));
  }
}

SerialPort::~SerialPort() {
  if (fd_ >= 0) {
    ::tcdrain(fd_);
    ::close(fd_);
  }
}

void SerialPort::Write(std::span<const uint8_t> bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("{}: write failed: {}", device_, std::strerror(errno)));
    }
    done += static_cast<size_t>(n);
  }
}

PlayStats PlayServoRows(
    const ServoSamples& samples, double ramp_s,
    const std::function<void(size_t row, double t, const std::vector<double>&)>& send,
    const std::function<bool()>& stop, bool paced) {
  using Clock = std::chrono::steady_clock;
  PlayStats stats;
  if (samples.rad.empty()) return stats;
  const double dt = samples.dt;
  std::optional<run_internal::ScopedRealtime> realtime;
  if (paced) realtime.emplace(40);
  stats.realtime = realtime && realtime->active();
  const Clock::time_point t0 = Clock::now();
  std::vector<double> late;
  size_t k = 0;
  auto emit = [&](const std::vector<double>& row) {
    // Absolute deadlines: a late row does not delay the ones after it.
    const Clock::time_point deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(
                 std::chrono::duration<double>(static_cast<double>(k) * dt));
    if (paced) std::this_thread::sleep_until(deadline);
    late.push_back(
        std::max(0.0, std::chrono::duration<double, std::milli>(Clock::now() - deadline).count()));
    send(k, static_cast<double>(k) * dt, row);
    ++k;
  };
  const size_t gait_end = samples.rad.size() - samples.ramp_out;
  for (size_t r = 0; r < samples.rad.size(); ++r) {
    if (r < gait_end && stop && stop()) {
      // Back to standing from where the gait is, not from where the cycle began.
      stats.stopped = true;
      const std::vector<double>& from = samples.rad[r > 0 ? r - 1 : 0];
      const std::vector<double>& to = samples.rad.back();
      const size_t m = std::max<size_t>(1, static_cast<size_t>(std::lround(ramp_s / dt)));
      std::vector<double> row(from.size());
      for (size_t i = 1; i <= m; ++i) {
        const double x = RampShare(static_cast<double>(i) * dt, static_cast<double>(m) * dt);
        for (size_t j = 0; j < row.size(); ++j) row[j] = from[j] + x * (to[j] - from[j]);
        emit(row);
      }
      break;
    }
    emit(samples.rad[r]);
  }
  stats.rows = static_cast<int64_t>(k);
  stats.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  stats.p50_late_ms = Quantile(late, 0.5);
  stats.p99_late_ms = Quantile(late, 0.99);
  stats.max_late_ms = *std::max_element(late.begin(), late.end());
  return stats;
}

}  // namespace evogait
