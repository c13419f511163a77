#pragma once

namespace evogait {

// Randomized physics for robust evaluation (seed 002, Algorithm 1). Each episode draws its own
// values from these ranges with the evaluation's RNG.
struct Randomization {
  double friction_lo = 1.0, friction_hi = 1.0;  // multipliers of every geom's sliding friction
  double mass_lo = 1.0, mass_hi = 1.0;          // multipliers of every body's mass
  double gain_lo = 1.0, gain_hi = 1.0;          // multipliers of every servo's kp
  double latency_lo = 0, latency_hi = 0;        // s of actuation delay (whole control steps)
  // Multipliers of every servo's stall torque (its forcerange): the supply voltage, as a battery
  // sags. The back-EMF (joint damping) stays, so the no-load speed falls with it.
  double torque_lo = 1.0, torque_hi = 1.0;
  // Common random numbers: every candidate of a generation meets the same worlds (the draws
  // depend on the run's seed, the generation and the episode, not on the candidate), so that
  // the ranking compares gaits, not luck. Off: each candidate draws its own.
  bool common = false;
  bool active() const;
  bool SagsTorque() const { return torque_lo != 1 || torque_hi != 1; }
  // The ranges a share `width` (0..1) of their width away from the nominal world: multipliers
  // towards 1, latency towards 0 (a curriculum's stage; 0 is nominal physics, 1 these ranges).
  Randomization Narrowed(double width) const;
};

}  // namespace evogait
