#pragma once
/// The LQR baseline's step (SPEC section 5): full-state feedback duty = -K x on the state error,
/// with K designed off-line on the nominal linearised vehicle (src/design/lqr_design.hpp).

#include <array>
#include <cmath>

#include "amlfc/core/control.hpp"

namespace amlfc::core {

/// Gain and limit of the LQR. k is in the state order (theta, omega, y, v) with units
/// [1/rad, s/rad, 1/m, s/m] (duty per unit of each state); duty_limit in (0, 1].
template <typename T> struct LqrParams {
  std::array<T, 4> k{};
  T duty_limit = T(1);
};
struct LqrState {}; // stateless; kept so every controller has Params + State + step

/// The state error x - x_ref in SI. Note the sign: theta_err_rad = theta - theta_ref, the opposite
/// of SPEC section 2's e = theta_ref - theta, because the LQR regulates the state itself.
template <typename T> struct LqrInput {
  T theta_err_rad = T(0);
  T omega_rad_s = T(0);
  T y_err_m = T(0);
  T v_mps = T(0);
};

/// One control step: u = clamp(-K x, +-duty_limit). Unlike the model-free controllers, u IS the
/// H-bridge duty in [-duty_limit, duty_limit], not U of SPEC section 2. A non-finite input gives
/// non_finite_input, a bad limit bad_parameters, a non-finite gain non_finite_output; then u = 0.
template <typename T> inline ControlOutput<T> step(const LqrParams<T>& p, LqrState&, const LqrInput<T>& in) {
  const std::array<T, 4> x{in.theta_err_rad, in.omega_rad_s, in.y_err_m, in.v_mps};
  for (const T xi : x)
    if (!std::isfinite(xi)) return {T(0), Status::non_finite_input};
  if (!std::isfinite(p.duty_limit) || !(p.duty_limit > T(0))) return {T(0), Status::bad_parameters};
  T u = T(0);
  for (std::size_t i = 0; i < 4; ++i) u -= p.k[i] * x[i];
  if (!std::isfinite(u)) return {T(0), Status::non_finite_output};
  if (u > p.duty_limit) u = p.duty_limit;
  if (u < -p.duty_limit) u = -p.duty_limit;
  return {u, Status::ok};
}

} // namespace amlfc::core
