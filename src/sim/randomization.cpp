// Randomized physics for robust evaluation (seed 002, Algorithm 1): one multiplier each for
// friction, mass and servo gain and one latency, drawn in that order (always four draws); then,
// only when its range is not [1, 1], one for every servo's stall torque (the supply voltage),
// so that runs without it keep their random streams.

#include "evogait/sim/randomization.hpp"

#include <algorithm>
#include <stdexcept>

#include "randomize.hpp"

namespace evogait {

bool Randomization::active() const {
  return friction_lo != 1 || friction_hi != 1 || mass_lo != 1 || mass_hi != 1 || gain_lo != 1 ||
         gain_hi != 1 || latency_lo != 0 || latency_hi != 0 || SagsTorque();
}

Randomization Randomization::Narrowed(double width) const {
  const double w = std::clamp(width, 0.0, 1.0);
  auto towards = [w](double v, double nominal) { return nominal + w * (v - nominal); };
  Randomization r = *this;
  r.friction_lo = towards(friction_lo, 1);
  r.friction_hi = towards(friction_hi, 1);
  r.mass_lo = towards(mass_lo, 1);
  r.mass_hi = towards(mass_hi, 1);
  r.gain_lo = towards(gain_lo, 1);
  r.gain_hi = towards(gain_hi, 1);
  r.torque_lo = towards(torque_lo, 1);
  r.torque_hi = towards(torque_hi, 1);
  r.latency_lo = towards(latency_lo, 0);
  r.latency_hi = towards(latency_hi, 0);
  return r;
}

namespace sim {

PhysicsDraw DrawPhysics(const Randomization& r, Rng& rng) {
  if (!(r.friction_lo > 0 && r.friction_lo <= r.friction_hi && r.mass_lo > 0 &&
        r.mass_lo <= r.mass_hi && r.gain_lo > 0 && r.gain_lo <= r.gain_hi && r.latency_lo >= 0 &&
        r.latency_lo <= r.latency_hi && r.torque_lo > 0 && r.torque_lo <= r.torque_hi)) {
    throw std::invalid_argument(
        "episode: randomization ranges need 0 < lo <= hi (latency 0 <= lo <= hi)");
  }
  PhysicsDraw draw;
  draw.friction = rng.Uniform(r.friction_lo, r.friction_hi);
  draw.mass = rng.Uniform(r.mass_lo, r.mass_hi);
  draw.gain = rng.Uniform(r.gain_lo, r.gain_hi);
  draw.latency = rng.Uniform(r.latency_lo, r.latency_hi);
  if (r.SagsTorque()) draw.torque_scale = rng.Uniform(r.torque_lo, r.torque_hi);
  return draw;
}

void ApplyPhysics(const PhysicsDraw& draw, const mjModel* base, std::span<const int> servos,
                  mjModel* out) {
  for (int g = 0; g < base->ngeom; ++g) {
    out->geom_friction[3 * g] = base->geom_friction[3 * g] * draw.friction;
  }
  for (int i = 0; i < base->nbody; ++i) {
    out->body_mass[i] = base->body_mass[i] * draw.mass;
    for (int k = 0; k < 3; ++k) {
      out->body_inertia[3 * i + k] = base->body_inertia[3 * i + k] * draw.mass;
    }
  }
  for (int a : servos) {
    out->actuator_gainprm[a * mjNGAIN] = base->actuator_gainprm[a * mjNGAIN] * draw.gain;
    out->actuator_biasprm[a * mjNBIAS + 1] = base->actuator_biasprm[a * mjNBIAS + 1] * draw.gain;
    for (int k = 0; k < 2; ++k) {
      out->actuator_forcerange[2 * a + k] =
          base->actuator_forcerange[2 * a + k] * draw.torque_scale;
    }
  }
}

}  // namespace sim

}  // namespace evogait
