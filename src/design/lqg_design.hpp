#pragma once
/// Host-only design of the LQR baseline as the simulator runs it: an LQR gain, with integral action
/// on the measured angle error, on the state that a steady-state Kalman filter estimates through the
/// sensor path (the fourth-order Butterworth the sensors run, the gyro bias, the rider's sway), plus
/// the check that the linearised closed loop of plant + filters + controller is stable. Why: theta and its
/// rate reach the controller ~20 ms late through the filters, and the plant-only gain of lqr_design.hpp
/// limit-cycles against that delay. Eigen, may allocate and throw std::runtime_error / std::invalid_argument.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "amlfc/core/butterworth.hpp"
#include "amlfc/core/lqr.hpp"
#include "model/plant.hpp"
#include "model/sensors.hpp"

namespace amlfc::design {

/// A biquad cascade as a state space with the direct form II transposed delays as its state, two
/// per section in section order: s+ = a s + b x, y = c s + d x (the output of the same sample).
struct FilterStateSpace {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  Eigen::RowVectorXd c;
  double d = 0;
};
FilterStateSpace state_space(const core::Cascade<double, 2>& f);

/// What the design knows, each with its home: the nominal vehicle, the board's sensors (the filter
/// it runs, its datasheet noise), the rider's sway as a disturbance model, the shared outer loop of
/// docs/CONVENTIONS.md, the timing, and the weights.
struct LqgSetup {
  sim::WipParams vehicle;     // nominal: 100 kg rider, whatever a scenario's rider is
  sim::SensorParams sensors;  // filter cutoff and rate, noise, ADC
  sim::RiderParams sway;      // the rider force's spectrum (first-order Gauss-Markov)
  double k_y_deg_per_m = 3;   // outer loop (sim::OuterLoop): theta_ref = k_y (y_t - y) - k_v v,
  double k_v_deg_per_mps = 4; //   low-passed with ref_filter_s
  double ref_filter_s = 0.3;
  // Current (torque) drive, docs/RIDING.md: > 0, the input is a share of this current (the
  // chain's command in current mode); 0: the paper's duty.
  double current_full_a = 0;
  // Riding: the weight on the speed (Bryson: the speed error that costs as much as e_max). 0: none,
  // the outer loop brings the vehicle to its target. Without an outer loop a small weight keeps the
  // speed mode detectable in the cost; the rider's lean overrides it.
  double v_max_mps = 0;
  double ts_s = 0.005;       // control period
  double plant_dt_s = 0.001; // the sensors sample, and the filters step, once per plant step
  // Bryson's rule: the largest acceptable angle error theta - theta_ref, rate, duty, and integral
  // of the angle error (e_max held for integral_time_s). Rate and duty as the plant-only design;
  // a tight e_max and the integral, which also absorbs the nominal model's error for other riders,
  // are round values near the measured best (table in docs/BASELINES.md).
  double e_max_deg = 0.5;
  double omega_max_dps = 20;
  double duty_max = 0.5;
  double integral_time_s = 0.5;
  // Kalman: gyro bias random walk assumed when the sensors say there is none. Non-zero so that the
  // estimate keeps adapting (with none its gain would fade to 0 and the first error would stay);
  // slow, 0.1 deg/s over 100 s, because the bias is nearly constant (docs/BASELINES.md).
  // [deg/s per sqrt(s)]
  double bias_walk_dps_per_sqrt_s = 0.01;
  // Encoder speed (exact in the simulator): a small noise keeps the innovation covariance well posed.
  double encoder_v_sigma_mps = 1e-3;
};

/// The observer's model of core::lqg (13 states, order core::lqg::*) lifted from the sensor rate
/// to ts: x[k+1] = a x[k] + b duty[k], measurement y = c x (theta, omega readings [rad, rad/s],
/// v [m/s]). q and r: covariances of the process noise over one control period and of the
/// measurement.
/// Timing as sim::run: the reading at a control instant is the filters' output for the plant state
/// of that instant; the duty then holds for ts while plant and filters take ts / plant_dt steps.
struct SensorPathModel {
  Eigen::MatrixXd a, b, c, q, r;
  int substeps = 0; // ts / plant_dt
};
/// The model on a given vehicle (the design uses setup.vehicle; the closed-loop check others).
SensorPathModel sensor_path_model(const sim::WipParams& vehicle, const LqgSetup& setup);

/// Steady-state Kalman filter for x+ = a x + w, y = c x + v (cov w = q, cov v = r): p the prior
/// covariance (the DARE dual to the LQR's), l = p c' (c p c' + r)^-1 the measurement update.
struct Kalman {
  Eigen::MatrixXd p, l;
  double residual = 0; // dare_residual of the Riccati equation, states scaled to unit process noise
};
Kalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c, const Eigen::MatrixXd& q,
                           const Eigen::MatrixXd& r);

struct LqgDesign {
  LqgSetup setup;
  // LQR on (theta, omega, y_err, v, force, tilt filter x 4, theta_ref, integral of e): the plant,
  // the sway force (uncontrollable, stable: the gain on it is the feed-forward of the estimated
  // push), the tilt filter (the integral sees the reading), the outer loop's filtered reference, so
  // that the cost weighs theta - theta_ref, the error eq. 23 measures, and its integral.
  Eigen::MatrixXd ad, bd, q; // 11 x 11, 11 x 1, 11 x 11
  double r = 0;
  Eigen::RowVectorXd k;       // duty = -k x, units [1/rad, s/rad, 1/m, s/m, 1/N, 1/rad x 5, 1/(rad s)]
  Eigen::VectorXcd lqr_poles; // of ad - bd k, sorted by |z| descending
  double riccati_residual = 0;
  // Kalman filter on the 13-state sensor-path model
  SensorPathModel model;
  Kalman kalman;
  Eigen::VectorXcd estimator_poles; // of a (I - l c): the estimation error's dynamics
  // The linearised closed loop of plant + filters + this controller (closed_loop()) on the nominal
  // vehicle, and the worst over the rider sweep of sim::rider_sweep.
  double spectral_radius = 0;
  double spectral_radius_rider_sweep = 0;
  // For comparison: lqr_design.hpp's plant-only gain on the filtered readings.
  double plant_only_gain_spectral_radius = 0;
};

LqgDesign design_lqg(const LqgSetup& setup);

/// The fixed-size matrices of core::step(LqgParams).
core::LqgParams<double> lqg_params(const LqgDesign& d, double duty_limit = 1);

/// The linearised closed loop at the control rate, state (plant theta, omega, y, v; the two
/// filters' 8 delays; the controller's 13 estimates; the outer loop's last theta_ref; the integral),
/// built from the sensor-path model of `truth` without the force and the bias (inputs from outside,
/// not part of the loop) and the controller as core::step runs it, from lqg_params() (outer loop
/// unclamped, duty unsaturated).
/// With `duty_offset` given, it receives the loop's input column for a duty added at the plant that
/// the controller does not know of (a motor or model error): X+ = A X + duty_offset d.
Eigen::MatrixXd closed_loop(const LqgDesign& d, const sim::WipParams& truth,
                            Eigen::VectorXd* duty_offset = nullptr);
/// The same loop with a static gain on the readings, duty = -k (theta, omega readings, y_err, v),
/// as the plant-only design of lqr_design.hpp runs; with `filtered` false the gain sees the true
/// state instead.
Eigen::MatrixXd static_gain_closed_loop(const Eigen::RowVector4d& k, const sim::WipParams& truth,
                                        const LqgSetup& setup, bool filtered);
/// max |eigenvalue|; < 1 for a stable discrete loop.
double spectral_radius(const Eigen::MatrixXd& a);
/// Eigenvalues sorted by |z| descending, then by imaginary part.
Eigen::VectorXcd sorted_eigenvalues(const Eigen::MatrixXd& a);

/// The rider grid of `amlfc compare --sweep rider`: mass 50..150 kg x COM height 0.8, 1, 1.2 x
/// nominal, on the nominal vehicle (the paper's unless given) otherwise.
std::vector<sim::WipParams> rider_grid(const sim::WipParams& nominal = {});

/// JSON object: the LQR part under the keys of lqr_design_json (ad, bd, q, r, k, closed_loop_poles,
/// ts_s, riccati_residual) plus states, observer {states, measurements, a, b, c, q, r, l,
/// estimator_poles, residual}, closed_loop {states, spectral_radius, spectral_radius_rider_sweep,
/// plant_only_gain_spectral_radius}.
std::string lqg_design_json(const LqgDesign& d);
/// A readable report with units.
std::string lqg_design_text(const LqgDesign& d);

} // namespace amlfc::design
