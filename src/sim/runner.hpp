#pragma once
/// One closed-loop run of a scenario (SPEC sections 2, 6, 7): the plant at plant_dt with RK4, the
/// rider, the sensors every plant step, and at every control period the ADC readings, the outer
/// position loop, the controller and the drive (duty = -k_out U through Algorithm 2's PWM).

#include <limits>
#include <string>
#include <vector>

#include "sim/scenario.hpp"

namespace amlfc::sim {

enum class ControllerKind { amlfc, fuzzy, pid, pid_tuned, afsmc, lqr };
/// "amlfc", "fuzzy", "pid", "pid-tuned", "afsmc" or "lqr"; throws io::InputError naming the choices.
ControllerKind parse_controller(const std::string& name);
const char* to_string(ControllerKind k);

/// One control sample, for the CSV.
struct Sample {
  double t_s, theta_deg, rate_dps, y_m, v_mps, y_target_m, ref_deg, e_deg, de_dps, u, duty_cmd, duty;
  double theta_meas_deg, rate_meas_dps, current_a, force_n;
  int tilt_counts, gyro_counts, valid;
  // AMLFC's adapted sets (E means, E widths, DE means, DE widths) and rates; the fixed
  // controller's constant ones.
  double e_mean[5], e_width[5], de_mean[5], de_width[5], beta_m, beta_v, p_e;
  // The safety supervisor: core::SafetyState and core::Fault (or why READY does not engage) as
  // their integer codes, and the pushback offset in theta_ref.
  int sup_state, sup_fault;
  double ref_offset_deg;
};

struct Metrics {
  double rmse_deg = 0;        // eq. 23 over the first rmse_samples control samples, true angle error
  bool fell = false;          // |theta| passed fall_angle_deg (the run stops there)
  double settling_s = 0;      // from then on |theta - theta_ref| <= settle_band_deg; NaN if never
  double peak_theta_deg = 0;  // largest |theta|
  double final_y_error_m = 0; // target - y at the end
  double rms_duty = 0;        // of the duty the H-bridge applied
  double saturated_s = 0;     // time with |duty command| >= 1 or the current limit active
  int invalid_outputs = 0;    // control steps whose output was invalid (the motor got 0)
  double simulated_s = 0;
  // The safety supervisor (SPEC section 8)
  core::Fault fault = core::Fault::none; // the first fault, or why READY refused to engage
  double fault_t_s = std::numeric_limits<double>::quiet_NaN();     // when; NaN if never
  double motor_off_t_s = std::numeric_limits<double>::quiet_NaN(); // RUNNING ended (0: never ran)
  core::SafetyState final_state = core::SafetyState::running;
};

struct RunResult {
  std::string scenario;
  std::string controller;
  Metrics metrics;
  std::vector<Sample> samples; // filled when asked for
};

RunResult run(const Scenario& s, ControllerKind controller, bool record_samples);

/// The CSV of a run: one header line (names carry units), one row per control sample.
std::string to_csv(const RunResult& r);
/// {"scenario":..., "controller":..., "rmse_deg":..., "fell":..., ...}; NaN as null.
std::string to_json(const RunResult& r);
/// One line for people.
std::string summary_line(const RunResult& r);

} // namespace amlfc::sim
