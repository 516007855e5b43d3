// LQG design: the sensor-path model, the Kalman filter, the LQR on plant + sway + outer loop, and
// the closed-loop check; see lqg_design.hpp.
#include "design/lqg_design.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "design/lqr_design.hpp"

namespace amlfc::design {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180;
constexpr Eigen::Index kN = static_cast<Eigen::Index>(core::kLqgStates);
constexpr Eigen::Index kM = static_cast<Eigen::Index>(core::kLqgMeasurements);
// The full physical model: the observer's states with the position y inserted at index 2.
constexpr Eigen::Index kFull = 14;
constexpr Eigen::Index kTheta = 0, kOmega = 1, kY = 2, kV = 3, kForce = 4, kBias = 5, kTilt = 6, kGyro = 10;
static_assert(core::lqg::theta == 0 && core::lqg::omega == 1 && core::lqg::v == 2 && core::lqg::force == 3 &&
                  core::lqg::gyro_bias == 4 && core::lqg::tilt_filter == 5 && core::lqg::gyro_filter == 9,
              "the observer's states are the full model's without y");
constexpr Eigen::Index kFullMeas = 4; // theta reading, omega reading, y_err, v
// LQR state: theta, omega, y, v, force (as the full model), the tilt filter's 4 delays, theta_ref,
// the integral of the angle error.
constexpr Eigen::Index kLqrTilt = 5, kRef = 9, kInt = 10, kLqr = 11;

/// The outer loop's exact first-order low-pass per control period, as sim::run applies it.
double ref_alpha(const LqgSetup& s) {
  return s.ref_filter_s > 0 ? -std::expm1(-s.ts_s / s.ref_filter_s) : 1.0;
}

/// theta_ref before the low-pass as a row on (theta, omega, y, v) [rad per unit]:
/// -k_y y_err - k_v v (docs/CONVENTIONS.md, unclamped).
Eigen::RowVector4d raw_ref_row(const LqgSetup& s) {
  return {0, 0, -s.k_y_deg_per_m * kRadPerDeg, -s.k_v_deg_per_mps * kRadPerDeg};
}

core::Cascade<double, 2> sensor_filter(const sim::SensorParams& sp) {
  // The very design sim::Sensors runs: the controller knows the filter on its own board.
  const auto d = core::butterworth_lowpass<double, 4>(sp.filter_cutoff_hz, sp.sample_hz);
  if (!d.ok) throw std::invalid_argument("lqg design: no Butterworth at this cutoff and sample rate");
  return d.cascade;
}

int substeps(const LqgSetup& s) {
  const double n = s.ts_s / s.plant_dt_s;
  const long k = std::lround(n);
  if (!(s.ts_s > 0) || !(s.plant_dt_s > 0) || k < 1 || std::abs(n - static_cast<double>(k)) > 1e-9 * n)
    throw std::invalid_argument("lqg design: the control period must be a whole number of plant steps");
  return static_cast<int>(k);
}

nlohmann::json complex_list(const Eigen::VectorXcd& z) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& x : z) j.push_back({x.real(), x.imag()});
  return j;
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

const char* const kLqrStateNames[kLqr] = {
    "theta [rad]",   "omega [rad/s]", "y_err [m]",     "v [m/s]",         "rider force [N]", "tilt filter 1",
    "tilt filter 2", "tilt filter 3", "tilt filter 4", "theta_ref [rad]", "int e dt [rad s]"};
const char* const kLqrGainUnits[kLqr] = {"[1/rad]", "[s/rad]", "[1/m]",   "[s/m]",   "[1/N]",      "[1/rad]",
                                         "[1/rad]", "[1/rad]", "[1/rad]", "[1/rad]", "[1/(rad s)]"};
const char* const kObserverStateNames[kN] = {
    "theta [rad]",   "omega [rad/s]", "v [m/s]",       "rider force [N]", "gyro bias [rad/s]",
    "tilt filter 1", "tilt filter 2", "tilt filter 3", "tilt filter 4",   "gyro filter 1",
    "gyro filter 2", "gyro filter 3", "gyro filter 4"};
const char* const kMeasurementNames[kM] = {"theta reading [rad]", "omega reading [rad/s]", "v [m/s]"};

std::vector<Eigen::Index> observer_states() {
  std::vector<Eigen::Index> idx{kTheta, kOmega};
  for (Eigen::Index i = kV; i < kFull; ++i) idx.push_back(i);
  return idx;
}
const std::vector<Eigen::Index> kObserverMeas{0, 1, 3};

} // namespace

FilterStateSpace state_space(const core::Cascade<double, 2>& f) {
  // One section, delays (s1, s2), from core::step's DF II transposed:
  //   y = b0 x + s1,  s1+ = b1 x - a1 y + s2,  s2+ = b2 x - a2 y.
  // Sections in series: the next section's input is this one's output y = c s + d x.
  FilterStateSpace ss{Eigen::MatrixXd::Zero(4, 4), Eigen::VectorXd::Zero(4), Eigen::RowVectorXd::Zero(4), 1};
  for (Eigen::Index k = 0; k < 2; ++k) {
    const auto& q = f.section[static_cast<std::size_t>(k)];
    const Eigen::Index o = 2 * k;
    // This section's input, as a row on the state so far and the filter input: u = ss.c s + ss.d x.
    const Eigen::RowVectorXd in_c = ss.c;
    const double in_d = ss.d;
    ss.a.row(o) = (q.b1 - q.a1 * q.b0) * in_c;
    ss.a(o, o) += -q.a1;
    ss.a(o, o + 1) += 1;
    ss.a.row(o + 1) = (q.b2 - q.a2 * q.b0) * in_c;
    ss.a(o + 1, o) += -q.a2;
    ss.b(o) = (q.b1 - q.a1 * q.b0) * in_d;
    ss.b(o + 1) = (q.b2 - q.a2 * q.b0) * in_d;
    ss.c = q.b0 * in_c;
    ss.c(o) += 1;
    ss.d = q.b0 * in_d;
  }
  return ss;
}

namespace {

/// The sensor-path model with y (kFull states, kFullMeas readings); see sensor_path_model.
SensorPathModel full_model(const sim::WipParams& vehicle, const LqgSetup& s) {
  const int n_sub = substeps(s);
  const double dt = s.plant_dt_s;
  const FilterStateSpace fs = state_space(sensor_filter(s.sensors));

  // Plant at upright with the duty and the rider force as inputs; the force column from the
  // model itself (at rest the force enters R1 and R2 linearly, so the difference is exact).
  const sim::Linear lin = s.current_full_a > 0 ? sim::linearise_wip_current(vehicle, s.current_full_a)
                                               : sim::linearise_wip_analytic(vehicle);
  Eigen::MatrixXd ac(4, 4), bc(4, 2);
  for (Eigen::Index i = 0; i < 4; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    bc(i, 0) = lin.b[ui];
    for (Eigen::Index j = 0; j < 4; ++j) ac(i, j) = lin.a[ui][static_cast<std::size_t>(j)];
  }
  const sim::PlantState fp = sim::wip_derivative({}, {0, 1}, vehicle),
                        fm = sim::wip_derivative({}, {0, -1}, vehicle);
  bc.col(1) << (fp.theta_rad - fm.theta_rad) / 2, (fp.omega_rps - fm.omega_rps) / 2, (fp.y_m - fm.y_m) / 2,
      (fp.v_mps - fm.v_mps) / 2;
  const Discrete pz = discretise_zoh(ac, bc, dt); // force held over a plant step, as sim::run does

  // One sensor sample: plant, sway (exact first order), bias (random walk), filters fed with the
  // plant state of this sample (their state is the delays before this sample's input).
  const double phi = std::exp(-dt / s.sway.sway_tau_s);
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(kFull, kFull);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(kFull);
  f.topLeftCorner(4, 4) = pz.ad;
  f.block(0, kForce, 4, 1) = pz.bd.col(1);
  g.head(4) = pz.bd.col(0);
  f(kForce, kForce) = phi;
  f(kBias, kBias) = 1;
  f.block(kTilt, kTilt, 4, 4) = fs.a;
  f.block(kTilt, kTheta, 4, 1) = fs.b;
  f.block(kGyro, kGyro, 4, 4) = fs.a;
  f.block(kGyro, kOmega, 4, 1) = fs.b;
  f.block(kGyro, kBias, 4, 1) = fs.b;

  // Noise per sensor sample: the sway's innovation, the bias walk, and the sensors' white noise,
  // which enters the filters' input (so the model carries its colour; its direct path d, 1e-5,
  // goes into r instead, and the small correlation that leaves is neglected).
  const double tilt_sigma = s.sensors.inclinometer_noise_deg * kRadPerDeg;
  const double gyro_sigma = s.sensors.gyro_noise_dps * kRadPerDeg;
  const double walk = std::max(s.sensors.gyro_drift_dps_per_s, s.bias_walk_dps_per_sqrt_s) * kRadPerDeg;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(kFull, kFull);
  w(kForce, kForce) = s.sway.sway_sigma_n * s.sway.sway_sigma_n * -std::expm1(-2 * dt / s.sway.sway_tau_s);
  w(kBias, kBias) = walk * walk * dt;
  w.block(kTilt, kTilt, 4, 4) = tilt_sigma * tilt_sigma * fs.b * fs.b.transpose();
  w.block(kGyro, kGyro, 4, 4) = gyro_sigma * gyro_sigma * fs.b * fs.b.transpose();

  // Lift: n_sub samples with the duty held; the noise of every sample propagated to the end.
  SensorPathModel m;
  m.substeps = n_sub;
  m.a = Eigen::MatrixXd::Identity(kFull, kFull);
  m.b = Eigen::MatrixXd::Zero(kFull, 1);
  m.q = Eigen::MatrixXd::Zero(kFull, kFull);
  for (int i = 0; i < n_sub; ++i) {
    m.b = f * m.b + g;
    m.q = f * m.q * f.transpose() + w;
    m.a = f * m.a;
  }
  m.q = 0.5 * (m.q + m.q.transpose());

  m.c = Eigen::MatrixXd::Zero(kFullMeas, kFull);
  m.c.block(0, kTilt, 1, 4) = fs.c;
  m.c(0, kTheta) = fs.d;
  m.c.block(1, kGyro, 1, 4) = fs.c;
  m.c(1, kOmega) = fs.d;
  m.c(1, kBias) = fs.d;
  m.c(2, kY) = 1;
  m.c(3, kV) = 1;

  // Reading noise: the ADC's rounding and conversion noise after averaging AT conversions
  // (Algorithm 1), and the filters' direct path of the sensor noise.
  const auto adc_var = [&](double range, double sigma) {
    const double lsb = 2 * range / std::pow(2.0, s.sensors.adc_bits) * kRadPerDeg;
    return lsb * lsb * (1.0 / 12 + s.sensors.adc_noise_lsb * s.sensors.adc_noise_lsb / s.sensors.averaging) +
           fs.d * fs.d * sigma * sigma;
  };
  m.r = Eigen::MatrixXd::Zero(kFullMeas, kFullMeas);
  m.r(0, 0) = adc_var(s.sensors.inclinometer_range_deg, tilt_sigma);
  m.r(1, 1) = adc_var(s.sensors.gyro_range_dps, gyro_sigma);
  m.r(2, 2) = 1; // y: never read by the observer (see core::kLqgStates)
  m.r(3, 3) = s.encoder_v_sigma_mps * s.encoder_v_sigma_mps;
  return m;
}

} // namespace

SensorPathModel sensor_path_model(const sim::WipParams& vehicle, const LqgSetup& s) {
  const SensorPathModel f = full_model(vehicle, s);
  const std::vector<Eigen::Index> x = observer_states();
  return {f.a(x, x), f.b(x, Eigen::all), f.c(kObserverMeas, x), f.q(x, x), f.r(kObserverMeas, kObserverMeas),
          f.substeps};
}

Kalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c, const Eigen::MatrixXd& q,
                           const Eigen::MatrixXd& r) {
  // The filter's Riccati equation is the LQR's with (A, B) -> (A', C'):
  //   P = A P A' - A P C' (C P C' + R)^-1 C P A' + Q.
  // The states span N (sway) to rad/s (bias): scale them to comparable size first, or the
  // doubling's I + G H mixes 1e2 with 1e-8. D = diag(sqrt(diag Q)) of the state, P = D Ps D.
  const Eigen::Index n = a.rows();
  Eigen::VectorXd d = q.diagonal().cwiseSqrt();
  const double floor = d.maxCoeff() * 1e-6;
  for (Eigen::Index i = 0; i < n; ++i) d(i) = std::max(d(i), floor);
  const Eigen::MatrixXd dinv = d.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd as = dinv * a * d.asDiagonal(), cs = c * d.asDiagonal(), qs = dinv * q * dinv;
  const Eigen::MatrixXd ps = solve_dare(as.transpose(), cs.transpose(), qs, r);
  Kalman k;
  k.p = d.asDiagonal() * ps * d.asDiagonal();
  k.p = 0.5 * (k.p + k.p.transpose());
  k.l = k.p * c.transpose() * (c * k.p * c.transpose() + r).inverse();
  k.residual = dare_residual(as.transpose(), cs.transpose(), qs, r, ps);
  return k;
}

Eigen::VectorXcd sorted_eigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  if (es.info() != Eigen::Success) throw std::runtime_error("eigenvalues: the solver did not converge");
  Eigen::VectorXcd z = es.eigenvalues();
  std::sort(z.begin(), z.end(), [](const std::complex<double>& x, const std::complex<double>& y) {
    return std::abs(x) != std::abs(y) ? std::abs(x) > std::abs(y) : x.imag() > y.imag();
  });
  return z;
}

double spectral_radius(const Eigen::MatrixXd& a) { return std::abs(sorted_eigenvalues(a)(0)); }

std::vector<sim::WipParams> rider_grid(const sim::WipParams& nominal) {
  std::vector<sim::WipParams> g;
  const double h = nominal.rider_com_height_m;
  for (double mass : {50.0, 75.0, 100.0, 125.0, 150.0})
    for (double scale : {0.8, 1.0, 1.2}) {
      sim::WipParams p = nominal;
      p.rider_mass_kg = mass;
      p.rider_com_height_m = h * scale;
      g.push_back(p);
    }
  return g;
}

namespace {

/// The truth of the closed loop: the sensor-path model without force and bias (indices 0..3 and
/// the filters). Both only enter from outside; setting them to 0 leaves an invariant subspace.
struct Truth {
  Eigen::MatrixXd a, b, c;
};
Truth truth_model(const sim::WipParams& vehicle, const LqgSetup& s) {
  const SensorPathModel m = full_model(vehicle, s);
  std::vector<Eigen::Index> idx{kTheta, kOmega, kY, kV};
  for (Eigen::Index i = kTilt; i < kFull; ++i) idx.push_back(i);
  return {m.a(idx, idx), m.b(idx, Eigen::all), m.c(Eigen::all, idx)};
}

} // namespace

Eigen::MatrixXd closed_loop(const LqgDesign& d, const sim::WipParams& truth, Eigen::VectorXd* duty_offset) {
  // Controller as core::step runs it, from the very matrices it is handed.
  const core::LqgParams<double> p = lqg_params(d);
  Eigen::MatrixXd a(kN, kN), c(kM, kN), l(kN, kM);
  Eigen::VectorXd b(kN);
  Eigen::RowVectorXd k(kN);
  for (Eigen::Index i = 0; i < kN; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    b(i) = p.b[ui];
    k(i) = p.k[ui];
    for (Eigen::Index j = 0; j < kN; ++j) a(i, j) = p.a[ui][static_cast<std::size_t>(j)];
    for (Eigen::Index j = 0; j < kM; ++j) {
      c(j, i) = p.c[static_cast<std::size_t>(j)][ui];
      l(i, j) = p.l[ui][static_cast<std::size_t>(j)];
    }
  }
  const Truth t = truth_model(truth, d.setup);
  const Eigen::Index nz = t.a.rows(), nx = kN, ir = nz + nx, ii = ir + 1, nc = ii + 1;
  const double alpha = ref_alpha(d.setup);
  // Outer loop: ref = (1 - alpha) rho + alpha g z with rho the last ref; g on the truth's y, v.
  Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(nz);
  g.head(4) = raw_ref_row(d.setup);
  // x_c = x_hat + l (c_z z - c x_hat); u = -k x_c - k_y_err y - k_ref ref - k_int int.
  const Eigen::MatrixXd cz = t.c(kObserverMeas, Eigen::all);
  const Eigen::MatrixXd i_lc = Eigen::MatrixXd::Identity(nx, nx) - l * c;
  const Eigen::RowVectorXd u_z = -k * l * cz - p.k_y_err * t.c.row(kY) - p.k_ref * alpha * g;
  const Eigen::RowVectorXd u_x = -k * i_lc;
  const double u_rho = -p.k_ref * (1 - alpha);
  Eigen::MatrixXd acl = Eigen::MatrixXd::Zero(nc, nc);
  const double u_int = -p.k_int;
  // z+ = A z + B u
  acl.topLeftCorner(nz, nz) = t.a + t.b * u_z;
  acl.block(0, nz, nz, nx) = t.b * u_x;
  acl.block(0, ir, nz, 1) = t.b * u_rho;
  acl.block(0, ii, nz, 1) = t.b * u_int;
  // x_hat+ = a x_c + b u
  acl.block(nz, 0, nx, nz) = a * l * cz + b * u_z;
  acl.block(nz, nz, nx, nx) = a * i_lc + b * u_x;
  acl.block(nz, ir, nx, 1) = b * u_rho;
  acl.block(nz, ii, nx, 1) = b * u_int;
  // rho+ = ref
  acl.block(ir, 0, 1, nz) = alpha * g;
  acl(ir, ir) = 1 - alpha;
  // int+ = int + ts (tilt reading - ref)
  acl.block(ii, 0, 1, nz) = p.ts_s * (t.c.row(0) - alpha * g);
  acl(ii, ir) = -p.ts_s * (1 - alpha);
  acl(ii, ii) = 1;
  if (duty_offset) {
    *duty_offset = Eigen::VectorXd::Zero(nc);
    duty_offset->head(nz) = t.b;
  }
  return acl;
}

Eigen::MatrixXd static_gain_closed_loop(const Eigen::RowVector4d& k, const sim::WipParams& truth,
                                        const LqgSetup& s, bool filtered) {
  const Truth t = truth_model(truth, s);
  if (filtered) return t.a - t.b * k * t.c;
  return t.a.topLeftCorner(4, 4) - t.b.topRows(4) * k; // the plant block is the plain ZOH
}

LqgDesign design_lqg(const LqgSetup& s) {
  LqgDesign d;
  d.setup = s;
  d.model = sensor_path_model(s.vehicle, s);
  const SensorPathModel full = full_model(s.vehicle, s);

  // LQR model: plant, sway and the tilt filter (a closed block of the lifted model: none of them
  // depends on the bias or the gyro), plus
  //   theta_ref of the outer loop, ref+ = (1 - alpha) ref + alpha g (x+), and
  //   the integral of the angle error as the controller forms it, z+ = z + ts (c_tilt x - ref),
  // on the tilt reading c_tilt x: integral action that holds when the model does not.
  const std::vector<Eigen::Index> idx{kTheta, kOmega, kY, kV, kForce, kTilt, kTilt + 1, kTilt + 2, kTilt + 3};
  const Eigen::Index np = static_cast<Eigen::Index>(idx.size());
  const Eigen::MatrixXd ap = full.a(idx, idx), bp = full.b(idx, Eigen::all);
  const Eigen::RowVectorXd c_tilt = full.c(std::vector<Eigen::Index>{0}, idx);
  const double alpha = ref_alpha(s);
  Eigen::RowVectorXd g = Eigen::RowVectorXd::Zero(np);
  g.head(4) = raw_ref_row(s);
  d.ad = Eigen::MatrixXd::Zero(kLqr, kLqr);
  d.ad.topLeftCorner(np, np) = ap;
  d.ad.block(kRef, 0, 1, np) = alpha * g * ap;
  d.ad(kRef, kRef) = 1 - alpha;
  d.ad.block(kInt, 0, 1, np) = s.ts_s * c_tilt;
  d.ad(kInt, kRef) = -s.ts_s;
  d.ad(kInt, kInt) = 1;
  d.bd = Eigen::MatrixXd::Zero(kLqr, 1);
  d.bd.topRows(np) = bp;
  d.bd(kRef, 0) = alpha * (g * bp)(0);

  // Cost: Bryson's rule on e = theta - theta_ref (what eq. 23 measures), its integral, the rate
  // and the duty. No weight on y or v: the shared outer loop sets the lean that brings the vehicle
  // to its target, as it does for every other controller.
  Eigen::RowVectorXd ce = Eigen::RowVectorXd::Zero(kLqr);
  ce(kTheta) = 1;
  ce(kRef) = -1;
  const double e_max = s.e_max_deg * kRadPerDeg, w_max = s.omega_max_dps * kRadPerDeg;
  const double z_max = e_max * s.integral_time_s;
  d.q = ce.transpose() * ce / (e_max * e_max);
  d.q(kOmega, kOmega) += 1 / (w_max * w_max);
  if (s.v_max_mps > 0) d.q(kV, kV) += 1 / (s.v_max_mps * s.v_max_mps);
  d.q(kInt, kInt) += 1 / (z_max * z_max);
  d.r = 1 / (s.duty_max * s.duty_max);
  const Eigen::MatrixXd rm = Eigen::MatrixXd::Constant(1, 1, d.r);
  const Eigen::MatrixXd p = solve_dare(d.ad, d.bd, d.q, rm);
  d.k = dlqr_gain(d.ad, d.bd, rm, p);
  d.riccati_residual = dare_residual(d.ad, d.bd, d.q, rm, p);
  d.lqr_poles = sorted_eigenvalues(d.ad - d.bd * d.k);

  d.kalman = steady_state_kalman(d.model.a, d.model.c, d.model.q, d.model.r);
  d.estimator_poles =
      sorted_eigenvalues(d.model.a * (Eigen::MatrixXd::Identity(kN, kN) - d.kalman.l * d.model.c));

  d.spectral_radius = spectral_radius(closed_loop(d, s.vehicle));
  for (const auto& v : rider_grid(s.vehicle))
    d.spectral_radius_rider_sweep =
        std::max(d.spectral_radius_rider_sweep, spectral_radius(closed_loop(d, v)));
  if (s.current_full_a > 0) { // the plant-only design of lqr_design.hpp is a duty-mode design
    d.plant_only_gain_spectral_radius = std::numeric_limits<double>::quiet_NaN();
    return d;
  }
  const LqrWeights w = default_lqr_weights();
  const LqrDesign plant_only = design_lqr(s.vehicle, s.ts_s, w.q, w.r);
  d.plant_only_gain_spectral_radius =
      spectral_radius(static_gain_closed_loop(plant_only.k, s.vehicle, s, true));
  return d;
}

core::LqgParams<double> lqg_params(const LqgDesign& d, double duty_limit) {
  core::LqgParams<double> p;
  for (Eigen::Index i = 0; i < kN; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    p.b[ui] = d.model.b(i);
    for (Eigen::Index j = 0; j < kN; ++j) p.a[ui][static_cast<std::size_t>(j)] = d.model.a(i, j);
    for (Eigen::Index j = 0; j < kM; ++j) {
      p.c[static_cast<std::size_t>(j)][ui] = d.model.c(j, i);
      p.l[ui][static_cast<std::size_t>(j)] = d.kalman.l(i, j);
    }
  }
  p.k[core::lqg::theta] = d.k(kTheta);
  p.k[core::lqg::omega] = d.k(kOmega);
  p.k[core::lqg::v] = d.k(kV);
  p.k[core::lqg::force] = d.k(kForce);
  for (std::size_t i = 0; i < 4; ++i) // bias and gyro filter: 0, nothing in the cost depends on them
    p.k[core::lqg::tilt_filter + i] = d.k(kLqrTilt + static_cast<Eigen::Index>(i));
  p.k_y_err = d.k(kY);
  p.k_ref = d.k(kRef);
  p.k_int = d.k(kInt);
  p.ts_s = d.setup.ts_s;
  p.duty_limit = duty_limit;
  // First estimate: the reading taken at face value, no sway, no bias, both filters settled on
  // their input (s = a s + b x: s = (I - a)^-1 b x), as sim::Sensors::reset leaves them.
  const FilterStateSpace fs = state_space(sensor_filter(d.setup.sensors));
  const Eigen::VectorXd settled = (Eigen::MatrixXd::Identity(4, 4) - fs.a).lu().solve(fs.b);
  Eigen::MatrixXd init = Eigen::MatrixXd::Zero(kN, kM);
  init(core::lqg::theta, 0) = init(core::lqg::omega, 1) = init(core::lqg::v, 2) = 1;
  init.block(core::lqg::tilt_filter, 0, 4, 1) = settled;
  init.block(core::lqg::gyro_filter, 1, 4, 1) = settled;
  for (Eigen::Index i = 0; i < kN; ++i)
    for (Eigen::Index j = 0; j < kM; ++j)
      p.initial[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = init(i, j);
  return p;
}

std::string lqg_design_json(const LqgDesign& d) {
  nlohmann::json j;
  j["ts_s"] = d.setup.ts_s;
  j["states"] = std::vector<std::string>(std::begin(kLqrStateNames), std::end(kLqrStateNames));
  j["ad"] = rows(d.ad);
  j["bd"] = vec(d.bd);
  j["q"] = rows(d.q);
  j["r"] = d.r;
  j["k"] = vec(d.k);
  j["closed_loop_poles"] = complex_list(d.lqr_poles);
  j["riccati_residual"] = d.riccati_residual;
  nlohmann::json o;
  o["states"] = std::vector<std::string>(std::begin(kObserverStateNames), std::end(kObserverStateNames));
  o["measurements"] = std::vector<std::string>(std::begin(kMeasurementNames), std::end(kMeasurementNames));
  o["substeps"] = d.model.substeps;
  o["a"] = rows(d.model.a);
  o["b"] = vec(d.model.b);
  o["c"] = rows(d.model.c);
  o["q"] = rows(d.model.q);
  o["r"] = rows(d.model.r);
  o["l"] = rows(d.kalman.l);
  o["estimator_poles"] = complex_list(d.estimator_poles);
  o["residual"] = d.kalman.residual;
  j["observer"] = o;
  j["closed_loop"] = {{"states", 12 + kN + 2},
                      {"spectral_radius", d.spectral_radius},
                      {"spectral_radius_rider_sweep", d.spectral_radius_rider_sweep},
                      {"plant_only_gain_spectral_radius", d.plant_only_gain_spectral_radius}};
  return j.dump(2);
}

std::string lqg_design_text(const LqgDesign& d) {
  const LqgSetup& s = d.setup;
  std::string t =
      "LQR baseline: LQR gain on a steady-state Kalman estimate (LQG), ZOH at Ts = " + fmt("%.6g", s.ts_s) +
      " s; input duty [-], duty = -K x\n\n";
  t += "LQR model: vehicle at upright, rider sway force, tilt filter, outer loop's theta_ref "
       "(docs/CONVENTIONS.md: k_y " +
       fmt("%g", s.k_y_deg_per_m) + " deg/m, k_v " + fmt("%g", s.k_v_deg_per_mps) + " deg/(m/s), low-pass " +
       fmt("%g", s.ref_filter_s) + " s)\n";
  t += "Q: Bryson on e = theta - theta_ref (" + fmt("%g", s.e_max_deg) + " deg), its integral (" +
       fmt("%g", s.e_max_deg) + " deg for " + fmt("%g", s.integral_time_s) + " s) and omega (" +
       fmt("%g", s.omega_max_dps) + " deg/s); R (duty) = " + fmt("%.6g", d.r) + " (duty " +
       fmt("%g", s.duty_max) + ")\n\n";
  t += "state             K             Q row                                                  Ad row"
       "                                                          Bd\n";
  for (Eigen::Index i = 0; i < kLqr; ++i) {
    char line[128];
    std::snprintf(line, sizeof line, "%-17s %-13.6g", kLqrStateNames[i], d.k(i));
    t += line;
    for (Eigen::Index c = 0; c < kLqr; ++c) t += fmt(" %8.4g", d.q(i, c));
    t += "  ";
    for (Eigen::Index c = 0; c < kLqr; ++c) t += fmt(" %10.4g", d.ad(i, c));
    t += fmt("   %11.4g\n", d.bd(i));
  }
  t += "\nK units: ";
  for (Eigen::Index i = 0; i < kLqr; ++i) t += std::string(kLqrGainUnits[i]) + (i + 1 < kLqr ? ", " : "\n");
  t += "Riccati residual = " + fmt("%.3g", d.riccati_residual) + "\n\nLQR poles of Ad - Bd K:\n";
  t += "  re            im            |z|           s-plane re [1/s]\n";
  const auto poles = [&](const Eigen::VectorXcd& z) {
    for (const auto& p : z) {
      char line[160];
      std::snprintf(line, sizeof line, "  %-13.6g %-13.6g %-13.6g %-13.6g\n", p.real(), p.imag(), std::abs(p),
                    std::log(std::abs(p)) / s.ts_s);
      t += line;
    }
  };
  poles(d.lqr_poles);

  t += "\nKalman filter on the sensor path (" + std::to_string(kN) + " states, " +
       std::to_string(d.model.substeps) + " sensor samples per period; filter: 4th-order Butterworth " +
       fmt("%g", s.sensors.filter_cutoff_hz) + " Hz at " + fmt("%g", s.sensors.sample_hz) + " Hz)\n";
  t += "noise: inclinometer " + fmt("%g", s.sensors.inclinometer_noise_deg) + " deg, gyro " +
       fmt("%g", s.sensors.gyro_noise_dps) + " deg/s per sample; sway " + fmt("%g", s.sway.sway_sigma_n) +
       " N, " + fmt("%g", s.sway.sway_tau_s) + " s; bias walk " +
       fmt("%g", std::max(s.sensors.gyro_drift_dps_per_s, s.bias_walk_dps_per_sqrt_s)) +
       " deg/s/sqrt(s); ADC " + fmt("%g", s.sensors.adc_bits) + " bit\n";
  t += "Riccati residual = " + fmt("%.3g", d.kalman.residual) + "\n\nKalman gain L (x += L (y - C x)):\n";
  t += "state               ";
  for (Eigen::Index j = 0; j < kM; ++j) {
    char col[32];
    std::snprintf(col, sizeof col, "%-22s", kMeasurementNames[j]);
    t += col;
  }
  t += "\n";
  for (Eigen::Index i = 0; i < kN; ++i) {
    char line[64];
    std::snprintf(line, sizeof line, "%-20s", kObserverStateNames[i]);
    t += line;
    for (Eigen::Index j = 0; j < kM; ++j) t += fmt(" %-21.6g", d.kalman.l(i, j));
    t += "\n";
  }
  t += "\nestimator poles of A (I - L C):\n  re            im            |z|           s-plane re [1/s]\n";
  poles(d.estimator_poles);
  t += "\nclosed loop of plant + sensor filters + this controller, linearised (" +
       std::to_string(12 + kN + 2) + " states):\n";
  t += "  spectral radius, nominal vehicle           " + fmt("%.6f", d.spectral_radius) + "\n";
  t += "  worst over the rider sweep (15 riders)     " + fmt("%.6f", d.spectral_radius_rider_sweep) + "\n";
  t += "  plant-only LQR gain on the filtered readings " + fmt("%.6f", d.plant_only_gain_spectral_radius) +
       (d.plant_only_gain_spectral_radius >= 1 ? "  (unstable: why the estimator)\n" : "\n");
  return t;
}

} // namespace amlfc::design
