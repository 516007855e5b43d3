#pragma once
/// One closed-loop run of a scenario (docs/SIMULATOR.md): the plant at plant_dt with RK4, the
/// rider, the sensors every plant step, and at every control period the ADC readings, the outer
/// position loop (docs/CONVENTIONS.md) and the control chain (core/chain.hpp: controller, safety
/// supervisor, Algorithm 2's PWM), whose duty the H-bridge applies.

#include <limits>
#include <string>
#include <vector>

#include "amlfc/core/chain.hpp"
#include "amlfc/core/pwm.hpp"
#include "sim/controllers.hpp"
#include "sim/scenario.hpp"

namespace amlfc::sim {

/// One control sample, for the CSV.
struct Sample {
  double t_s, theta_deg, rate_dps, y_m, v_mps, y_target_m, ref_deg, e_deg, de_dps, u, duty_cmd, duty;
  double theta_meas_deg, rate_meas_dps, current_a, force_n;
  int tilt_counts, gyro_counts, valid;
  // AMLFC's adapted sets (E means, E widths, DE means, DE widths) and rates; the fixed
  // controller's constant sets; 0 for the controllers without fuzzy sets.
  static constexpr std::size_t n_e = core::ChainSets<double>::n_e, n_de = core::ChainSets<double>::n_de;
  double e_mean[n_e], e_width[n_e], de_mean[n_de], de_width[n_de], beta_m, beta_v, p_e;
  // The safety supervisor: core::SafetyState and core::Fault (or why READY does not engage) as
  // their integer codes, and the pushback offset in theta_ref.
  int sup_state, sup_fault;
  double ref_offset_deg;
  // Riding (docs/RIDING.md): theta_deg above is the platform pitch the sensors see; com_deg the
  // pendulum's COM angle psi = theta + lean. The drive's needed duty, the battery's terminal
  // voltage and state of charge (the supply and NaN without a battery), the road and the wind.
  double speed_kmh, lean_deg, com_deg, duty_needed, battery_v, soc, grade_pct, headwind_mps;
  // AMLFC's rates as applied this step (beta_m, beta_v above are as stored), their bounds, what
  // limited beta_m (core::RateLimit's code) and the plant-gain estimate [deg/s^2 per U].
  double beta_m_applied, beta_v_applied, bound_m, bound_v, plant_accel_dps2;
  int rate_limit;
  // The supervisor's verdict (docs/SUPERVISOR.md): the warning and the pushback's reason
  // (core::Reason codes), the mode (core::Mode) and the winding's temperature (NaN without one).
  int warning, pushback_reason, sup_mode;
  double motor_temp_c;
};

/// A change of the supervisor's verdict and its reason (docs/SUPERVISOR.md, "Reasons"): what
/// changed ("state", "mode", "pushback", "warning"), its new value (a SafetyState, Mode or Reason
/// name) and why (the Fault for a state or mode change; "none" otherwise).
struct SupervisorEvent {
  double t_s = 0;
  const char* what = "";
  const char* value = "";
  const char* reason = "none";
};

/// Why a run fell (Metrics::fall_cause).
enum class FallCause {
  none,
  duty_limit,    // the drive had run out of voltage headroom (a nosedive)
  current_limit, // the motor was at its current limit
  overturn,      // neither: the controller let it go
  not_finite,    // the state stopped being a number
};
const char* to_string(FallCause c);

/// The figures of a ride (docs/RIDING.md), reported for scenarios that ride (Scenario::riding()).
struct RideMetrics {
  double max_speed_kmh = 0, mean_speed_kmh = 0; // mean: distance over the simulated time
  double distance_m = 0;                        // along the road, |v| integrated
  double peak_duty = 0;                         // largest |duty| the drive needed (current mode) or applied
  double time_above_pushback_duty_s = 0;        // time that duty spent above supervisor.pushback_duty
  double duty_margin = 0;                       // the drive's duty limit d_max (drive.duty_limit) - peak_duty
  double duty_saturated_s = 0;                  // time the drive was out of headroom (at d_max)
  double peak_current_a = 0;                    // largest |motor current|
  double energy_wh = 0;                         // from the cells (battery), or into the motor (no battery)
  double wh_per_km = std::numeric_limits<double>::quiet_NaN(); // NaN for less than 10 m
  double pitch_rmse_deg = 0; // platform pitch against theta_ref (with its pushback), every sample
  double pushback_s = 0;     // time with a pushback offset on theta_ref
  double soc_end = std::numeric_limits<double>::quiet_NaN(); // NaN without a battery
  // The supervisor's warnings and pushbacks (docs/SUPERVISOR.md)
  double warnings = 0;                                              // how many times the warning started
  double warning_s = 0;                                             // time with a warning
  double warning_lead_s = std::numeric_limits<double>::quiet_NaN(); // first warning to the fall; NaN: no fall
  double fall_speed_kmh = std::numeric_limits<double>::quiet_NaN(); // speed at the fall; NaN: no fall
  double pushback_toggles = 0; // how many times a pushback started (from none)
  double duty_pushback_t_s = std::numeric_limits<double>::quiet_NaN(); // first duty pushback; NaN: none
  double lv_pushback_t_s = std::numeric_limits<double>::quiet_NaN();   // first low-voltage pushback
  double peak_motor_temp_c = std::numeric_limits<double>::quiet_NaN(); // NaN without the thermal model
  FallCause fall_cause = FallCause::none;
};
/// The ride's numbers by their JSON names, in the order run --json and sweep rows print them
/// (fall_cause, a name, comes after them).
struct NamedValue {
  const char* name;
  double value;
};
std::vector<NamedValue> ride_values(const RideMetrics& r);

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
  // The safety supervisor (docs/SUPERVISOR.md)
  core::Fault fault = core::Fault::none; // the first fault, or why READY refused to engage
  double fault_t_s = std::numeric_limits<double>::quiet_NaN();     // when; NaN if never
  double motor_off_t_s = std::numeric_limits<double>::quiet_NaN(); // RUNNING ended (0: never ran)
  core::SafetyState final_state = core::SafetyState::running;
  // Degraded modes (docs/SUPERVISOR.md): the first one, when and why it began, how far the vehicle
  // went from then until the motor went off, and how fast it was going then.
  core::Mode mode = core::Mode::normal;
  core::Fault mode_fault = core::Fault::none;
  double mode_t_s = std::numeric_limits<double>::quiet_NaN();
  double stop_distance_m = std::numeric_limits<double>::quiet_NaN();
  double motor_off_speed_kmh = std::numeric_limits<double>::quiet_NaN();
  bool riding = false; // the scenario rides: `ride` holds its figures
  RideMetrics ride;
  // AMLFC: the fractions of adapting steps whose beta_m the cap, the bound or the dead zone set
  // (docs/CONTROLLER.md); NaN for the other controllers.
  double adapt_cap_fraction = std::numeric_limits<double>::quiet_NaN();
  double adapt_bound_fraction = std::numeric_limits<double>::quiet_NaN();
  double adapt_deadzone_fraction = std::numeric_limits<double>::quiet_NaN();
};

struct RunResult {
  std::string scenario;
  std::string controller;
  Metrics metrics;
  std::vector<Sample> samples;         // filled when asked for
  std::vector<SupervisorEvent> events; // always
};

/// What the control chain gets at a control instant. The chain runs in this process
/// (LocalChain), or on the firmware over the serial link (processor-in-the-loop, src/pil/),
/// which converts the counts itself; the host supplies the outer loop's values.
struct ControlInput {
  double t_s;
  RawReading raw;  // ADC counts after Algorithm 1 (and a dropout fault)
  Reading reading; // the host's own conversion after every sensor fault (NaN, stuck, offset)
  double ref_deg, ref_rate_dps, ref_accel_dps2; // theta_ref and its first two derivatives
  double y_err_m, v_mps;                        // y - y_target and y' (wheel encoder)
  bool rider_present;                           // the footpad: at least one half pressed
  double drive_duty;                            // current mode: the duty the drive needed last step
  bool half_pad = false;                        // the footpad: only one half pressed
  double battery_v = std::numeric_limits<double>::quiet_NaN();    // the pack's voltage; NaN: none
  double motor_temp_c = std::numeric_limits<double>::quiet_NaN(); // the winding's; NaN: none
};

/// What it answers: the H-bridge command, and the values the CSV records.
struct ControlReply {
  core::PwmCommand pwm; // Algorithm 2's register and direction, applied as they are
  bool valid = false;   // the controller's output was valid (else pwm is 0)
  double u = 0;         // the controller's output
  double duty_cmd = 0;  // the duty before Algorithm 2, after the supervisor
  // The safety supervisor, which runs in the chain (docs/SUPERVISOR.md)
  core::SafetyState safety = core::SafetyState::disabled;
  core::Fault fault = core::Fault::none;             // why it is in FAULT
  core::Fault blocked = core::Fault::none;           // in READY: what withheld the engage
  double ref_offset_deg = 0;                         // pushback, added to theta_ref from the next step on
  core::Reason warning = core::Reason::none;         // the rider's warning
  core::Reason pushback_reason = core::Reason::none; // what the pushback heads for
  core::Mode mode = core::Mode::normal;              // how RUNNING balances
  core::Fault mode_fault = core::Fault::none;        // what started a degraded mode
};

/// The control chain behind one interface, for run() below. step() fills the sample's controller
/// columns (sets, rates, p_e) and may throw (a broken link) to abort the run.
class ControlPort {
public:
  virtual ~ControlPort() = default;
  virtual ControlReply step(const ControlInput& in, Sample& row) = 0;
  /// The parameter-uncertainty event (core::ControlChain::parameter_fault).
  virtual void parameter_fault() = 0;
};

/// The chain's input at a control instant: the host's readings, references and outer loop of `in`.
core::ChainInput<double> chain_input(const ControlInput& in);
/// One step of `chain`: its reply, and the controller's columns of `row` (sets, rates, p_e).
ControlReply chain_step(core::ControlChain<double>& chain, const core::ChainInput<double>& ci, Sample& row);

/// The chain in this process, in double: what every simulation runs unless told otherwise.
class LocalChain : public ControlPort {
public:
  /// Throws std::invalid_argument if the chain refuses the configuration, or it is an external
  /// one (whose U comes from an ExternalChain's controller, sim/external.hpp).
  explicit LocalChain(const ChainSetup& setup);
  ControlReply step(const ControlInput& in, Sample& row) override;
  void parameter_fault() override;

private:
  core::ControlChain<double> chain_;
};

/// One closed-loop run. `port`, when given, runs the chain instead of a LocalChain of the
/// scenario's configuration for `controller` (which then only names the run); everything else,
/// the plant, sensors, noise and metrics, is the same. A fis: controller runs in an ExternalChain
/// (sim/external.hpp).
RunResult run(const Scenario& s, const ControllerChoice& controller, bool record_samples,
              ControlPort* port = nullptr);

/// The CSV of a run: one header line (names carry units), one row per control sample.
std::string to_csv(const RunResult& r);
/// {"scenario":..., "controller":..., "rmse_deg":..., "fell":..., ...}; NaN as null.
std::string to_json(const RunResult& r);
/// One line for people.
std::string summary_line(const RunResult& r);

} // namespace amlfc::sim
