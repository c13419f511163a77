#pragma once

// Real-time scheduling for the threads that keep a serial line's time (the player's pacing,
// the emulator's reader): SCHED_FIFO while the guard lives, where the system allows it (root,
// CAP_SYS_NICE, or an rtprio limit); otherwise nothing changes. Both threads sleep between
// commands, so they take the processor only when a command is due.

#include <pthread.h>
#include <sched.h>

namespace evogait::run_internal {

class ScopedRealtime {
 public:
  explicit ScopedRealtime(int priority) {
    if (pthread_getschedparam(pthread_self(), &policy_, &param_) != 0) return;
    sched_param p{};
    p.sched_priority = priority;
    active_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
  }
  ~ScopedRealtime() {
    if (active_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }
  ScopedRealtime(const ScopedRealtime&) = delete;
  ScopedRealtime& operator=(const ScopedRealtime&) = delete;
  bool active() const { return active_; }

 private:
  int policy_ = SCHED_OTHER;
  sched_param param_{};
  bool active_ = false;
};

}  // namespace evogait::run_internal
