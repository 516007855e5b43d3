// The controllers by name, and a scenario's chain configuration (see controllers.hpp).
#include "sim/controllers.hpp"

#include <map>
#include <mutex>

#include "design/lqg_design.hpp"
#include "io/io.hpp"
#include "sim/tuning.hpp"

namespace amlfc::sim {
namespace {

using core::ControllerId;

constexpr ControllerInfo kControllers[] = {
    {ControllerKind::amlfc, "amlfc", "the adaptive fuzzy controller", ControllerId::amlfc},
    {ControllerKind::fuzzy, "fuzzy", "the fixed fuzzy controller (AMLFC's initial sets)", ControllerId::fuzzy},
    {ControllerKind::pid, "pid", "PID with the paper's gains", ControllerId::pid},
    {ControllerKind::afsmc, "afsmc", "adaptive fuzzy sliding mode", ControllerId::afsmc},
    {ControllerKind::lqg, "lqg", "an LQR gain on a Kalman estimate, designed on the nominal vehicle (alias lqr)",
     ControllerId::lqg},
    {ControllerKind::pid_tuned, "pid-tuned", "PID with the gains of tuning/pid_tuned.toml", ControllerId::pid},
};

/// What an LQG design depends on: the board's sensors (every field of their table), outer loop
/// and timing; the vehicle and sway are the nominal ones, the same for every scenario.
std::vector<double> design_key(const design::LqgSetup& d) {
  std::vector<double> key;
  for (const auto& f : sensor_fields()) key.push_back(d.sensors.*f.member);
  for (double v : {d.k_y_deg_per_m, d.k_v_deg_per_mps, d.ref_filter_s, d.ts_s, d.plant_dt_s}) key.push_back(v);
  return key;
}

} // namespace

std::span<const ControllerInfo> controllers() { return kControllers; }

std::vector<ControllerKind> all_controllers() {
  std::vector<ControllerKind> v;
  for (const auto& c : kControllers) v.push_back(c.kind);
  return v;
}

ControllerKind parse_controller(const std::string& name) {
  for (const auto& c : kControllers)
    if (name == c.name) return c.kind;
  if (name == "lqr") return ControllerKind::lqg; // its name before the estimator made it an LQG
  throw io::InputError("--controller", 0, "'" + name + "' is not a controller: use " + controller_names());
}

const char* to_string(ControllerKind k) {
  for (const auto& c : kControllers)
    if (c.kind == k) return c.name;
  return "?";
}

std::string controller_names(const char* sep) {
  std::string out;
  for (const auto& c : kControllers) out += (out.empty() ? "" : sep) + std::string(c.name);
  return out;
}

std::shared_ptr<const core::LqgParams<double>> lqg_design(const Scenario& s) {
  // Vehicle and rider sway are the nominal ones (100 kg rider) whatever the scenario's; what the
  // board knows of itself comes from the scenario: its sensors and filter, the outer loop it runs,
  // its timing.
  design::LqgSetup setup;
  setup.sensors = s.sensors;
  setup.k_y_deg_per_m = s.outer.k_y_deg_per_m;
  setup.k_v_deg_per_mps = s.outer.k_v_deg_per_mps;
  setup.ref_filter_s = s.outer.ref_filter_s;
  setup.ts_s = s.run.control_period_s;
  setup.plant_dt_s = s.run.plant_dt_s;
  static std::mutex mutex;
  static std::map<std::vector<double>, std::shared_ptr<const core::LqgParams<double>>> designs;
  const auto key = design_key(setup);
  {
    std::lock_guard lock(mutex);
    if (auto it = designs.find(key); it != designs.end()) return it->second;
  }
  // Designed outside the lock, so that a sweep's threads design rows of different setups side by
  // side; two threads may both design the same setup once, and the first stored is kept.
  auto p = std::make_shared<const core::LqgParams<double>>(design::lqg_params(design::design_lqg(setup)));
  std::lock_guard lock(mutex);
  if (designs.size() >= 256) designs.clear(); // a sweep over the sensors: keep memory bounded
  return designs.emplace(key, p).first->second;
}

core::LqgParams<double> lqg_params(const Scenario& s) { return *lqg_design(s); }

ChainSetup chain_setup(const Scenario& s, ControllerKind k) {
  ChainSetup out;
  core::ChainConfig<double>& c = out.config;
  for (const auto& info : kControllers)
    if (info.kind == k) c.controller = info.id;
  c.amlfc = s.amlfc;
  c.amlfc.plant.ts_s = s.run.control_period_s; // the plant-gain estimate's step
  if (k == ControllerKind::pid_tuned) {
    static const core::PidParams<double> tuned = tuned_pid_params(); // parsed once
    c.pid = tuned;
  } else {
    c.pid = s.pid; // [pid] of the scenario: the paper's gains by default
  }
  c.afsmc = core::default_afsmc_params<double>();
  c.afsmc.u_max_v = s.wip.supply_v; // the H-bridge's supply
  if (k == ControllerKind::lqg) {
    out.lqg = lqg_design(s);
  }
  c.k_out = s.drive.k_out;
  c.supply_v = s.wip.supply_v;
  c.control_period_s = s.run.control_period_s;
  c.supervisor = s.supervisor;
  c.engaged = s.initial.engaged;
  return out;
}

} // namespace amlfc::sim
