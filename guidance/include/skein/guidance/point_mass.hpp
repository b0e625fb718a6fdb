// The 3D point-mass vehicle of GUIDANCE.md §2: first-order lags on V, γ and ψ with limits,
// exact discrete lag update, explicit Euler for position; and the exact inversion of the
// discrete lag that turns a commanded rate into a commanded angle (§2.2).
#pragma once

#include "skein/guidance/params.hpp"
#include "skein/guidance/types.hpp"

namespace skein::guidance {

class VehicleModel {
 public:
  // Throws std::invalid_argument when validate(limits) reports a problem or dt ≤ 0.
  VehicleModel(const VehicleLimits& limits, double dt);

  const VehicleLimits& limits() const { return limits_; }
  double dt() const { return dt_; }

  // One step of Δt. Non-finite state or command: returns the state unchanged.
  VehicleState step(const VehicleState& x, const VehicleCommand& u) const;

  // ψ_c that makes the next step turn by exactly ω Δt (unsaturated): ψ + ωΔt / (1 − e^{−Δt/τ_ψ}).
  double heading_command_for_rate(double psi, double omega) const;
  // γ_c that changes γ by exactly γ̇ Δt (unsaturated), clamped to ±γ_max.
  double gamma_command_for_rate(double gamma, double gamma_rate) const;

  // ω_eff = min(ω_max, a_lat,max / (V cos γ)) [rad/s].
  double omega_eff(const VehicleState& x) const;

 private:
  VehicleLimits limits_;
  double dt_;
  double k_v_;      // 1 − e^{−Δt/τ_V}
  double k_gamma_;  // 1 − e^{−Δt/τ_γ}
  double k_psi_;    // 1 − e^{−Δt/τ_ψ}
};

}  // namespace skein::guidance
