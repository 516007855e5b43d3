#pragma once
/// One closed-loop run of a scenario (SPEC sections 2, 6, 7): the plant at plant_dt with RK4, the
/// rider, the sensors every plant step, and at every control period the ADC readings, the outer
/// position loop, the controller and the drive (duty = -k_out U through Algorithm 2's PWM).

#include <limits>
#include <string>
#include <vector>

#include "amlfc/core/lqr.hpp"
#include "amlfc/core/pwm.hpp"
#include "sim/scenario.hpp"

namespace amlfc::sim {

enum class ControllerKind { amlfc, fuzzy, pid, pid_tuned, afsmc, lqr };
/// "amlfc", "fuzzy", "pid", "pid-tuned", "afsmc" or "lqr"; throws io::InputError naming the choices.
ControllerKind parse_controller(const std::string& name);
const char* to_string(ControllerKind k);

/// The LQG that the lqr controller runs on this scenario (design::design_lqg, SPEC section 5): the
/// nominal vehicle and rider, the scenario's sensors, outer loop and timing. The firmware gets the
/// same matrices (src/pil/). Throws std::runtime_error if the design fails.
core::LqgParams<double> lqg_params(const Scenario& s);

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

/// What a controller outside the simulator gets at a control instant: the firmware over the
/// serial link (processor-in-the-loop, src/pil/), or the same code compiled for the host. It
/// converts the counts and forms e and de itself; the host supplies the outer loop's values.
struct RemoteInput {
  double t_s;
  RawReading raw;  // ADC counts after Algorithm 1 (and a dropout fault)
  Reading reading; // the host's own conversion after every sensor fault (NaN, stuck, offset)
  double ref_deg, ref_rate_dps, ref_accel_dps2; // theta_ref and its first two derivatives
  double y_err_m, v_mps;                        // y - y_target and y' (wheel encoder)
  bool rider_present;                           // the footpad switch
};

/// What it answers: the H-bridge command, and the values the CSV records.
struct RemoteOutput {
  core::PwmCommand pwm; // Algorithm 2's register and direction, applied as they are
  bool valid = false;   // the controller's output was valid (else pwm is 0)
  double u = 0;         // the controller's output
  double duty_cmd = 0;  // the duty before Algorithm 2, after the supervisor
  // The safety supervisor, which runs where the controller runs (SPEC section 8)
  core::SafetyState safety = core::SafetyState::disabled;
  core::Fault fault = core::Fault::none;   // why it is in FAULT
  core::Fault blocked = core::Fault::none; // in READY: what withheld the engage
  double ref_offset_deg = 0;               // pushback, added to theta_ref from the next step on
};

/// A controller behind an interface, for run() below. step() fills the sample's controller
/// columns (sets, rates, p_e) and may throw (a broken link) to abort the run.
class RemoteController {
public:
  virtual ~RemoteController() = default;
  virtual RemoteOutput step(const RemoteInput& in, Sample& row) = 0;
  /// The parameter-uncertainty event (see the runner's own controllers).
  virtual void parameter_fault() = 0;
};

/// `remote`, when given, replaces the runner's own controller of kind `controller` (which then
/// only names the run); everything else, the plant, sensors, noise and metrics, is the same.
RunResult run(const Scenario& s, ControllerKind controller, bool record_samples,
              RemoteController* remote = nullptr);

/// The CSV of a run: one header line (names carry units), one row per control sample.
std::string to_csv(const RunResult& r);
/// {"scenario":..., "controller":..., "rmse_deg":..., "fell":..., ...}; NaN as null.
std::string to_json(const RunResult& r);
/// One line for people.
std::string summary_line(const RunResult& r);

} // namespace amlfc::sim
