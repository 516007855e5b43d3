#include "sim/faults.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <nlohmann/json.hpp>

#include "sim/builtin_scenarios.hpp"

namespace amlfc::sim {

Outcome outcome_of(const Metrics& m) {
  if (m.final_state == core::SafetyState::running) return m.fell ? Outcome::fell : Outcome::recovered;
  return m.fault == core::Fault::pitch_limit ? Outcome::fell : Outcome::safe_stop;
}

std::vector<std::string> list_faults() {
  std::vector<std::string> names;
  for (const auto& b : builtin_faults()) names.push_back(std::string("faults/") + b.name);
  return names;
}

std::vector<FaultRow> run_faults(const std::vector<std::string>& scenarios,
                                 const ControllerChoice& controller, const FaultRunner& runner) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<FaultRow> rows;
  for (const auto& name : scenarios) {
    const Scenario s = load_scenario(name);
    FaultRow r;
    r.name = s.name;
    r.expect = s.expect;
    r.metrics = runner ? runner(s, controller).metrics : run(s, controller, false).metrics;
    for (const auto& e : s.events)
      r.injected_t_s = &e == &s.events.front() ? e.t_s : std::min(r.injected_t_s, e.t_s);
    const auto& m = r.metrics;
    r.detected = m.fault != core::Fault::none;
    r.detect_ms = r.detected ? 1e3 * (m.fault_t_s - r.injected_t_s) : nan;
    r.motor_zeroed_ms =
        std::isfinite(m.motor_off_t_s) ? 1e3 * std::max(0.0, m.motor_off_t_s - r.injected_t_s) : nan;
    r.outcome = outcome_of(m);
    // expect.fault may list alternatives, "A|B": which check trips first can depend on the controller.
    bool reason_ok = false;
    for (std::size_t at = 0; at <= s.expect.fault.size();) {
      const auto bar = std::min(s.expect.fault.find('|', at), s.expect.fault.size());
      reason_ok = reason_ok || s.expect.fault.substr(at, bar - at) == core::to_string(m.fault);
      at = bar + 1;
    }
    const bool time_ok = !r.detected || r.detect_ms <= 1e3 * s.expect.detect_within_s + 1e-6;
    r.as_expected = s.expect.given && r.outcome == s.expect.outcome && reason_ok && time_ok;
    rows.push_back(std::move(r));
  }
  return rows;
}

namespace {
std::string ms(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}
} // namespace

std::string faults_text(const std::vector<FaultRow>& rows, const ControllerChoice& controller,
                        const std::string& where) {
  std::string out = std::string("Fault injection behind the safety supervisor, controller ") +
                    to_string(controller) + (where == "target" ? " on the target (firmware in QEMU)" : "") +
                    "; times from the injection\n\n";
  char buf[512];
  std::snprintf(buf, sizeof buf, "%-24s %-32s %-13s %-13s %-11s %-10s %s\n", "fault", "detected",
                "detection [ms]", "motor 0 [ms]", "outcome", "expected", "");
  out += buf;
  int ok = 0;
  for (const auto& r : rows) {
    ok += r.as_expected;
    const std::string detected = r.detected ? std::string("yes: ") + core::to_string(r.metrics.fault)
                                 : r.expect.fault == "none" && r.outcome == Outcome::recovered
                                     ? "none needed (not a fault)"
                                     : "no";
    std::snprintf(buf, sizeof buf, "%-24s %-32s %14s %13s %-11s %-10s %s\n", r.name.c_str(), detected.c_str(),
                  ms(r.detect_ms).c_str(), ms(r.motor_zeroed_ms).c_str(), to_string(r.outcome),
                  r.expect.given ? to_string(r.expect.outcome) : "-", r.as_expected ? "ok" : "UNEXPECTED");
    out += buf;
  }
  out += "\n";
  for (const auto& r : rows)
    if (!r.expect.note.empty()) out += r.name + ": " + r.expect.note + "\n";
  out += "\n" + std::to_string(ok) + " of " + std::to_string(rows.size()) + " as expected\n";
  return out;
}

std::string faults_json(const std::vector<FaultRow>& rows, const ControllerChoice& controller,
                        const std::string& where) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows)
    arr.push_back(
        {{"fault", r.name},
         {"note", r.expect.note},
         {"detected", r.detected},
         {"reason", core::to_string(r.metrics.fault)},
         {"detection_ms", num(r.detect_ms)},
         {"motor_zeroed_ms", num(r.motor_zeroed_ms)},
         {"outcome", to_string(r.outcome)},
         {"expected_outcome", r.expect.given ? nlohmann::json(to_string(r.expect.outcome)) : nullptr},
         {"expected_reason", r.expect.fault},
         {"as_expected", r.as_expected},
         {"fell", r.metrics.fell},
         {"final_state", core::to_string(r.metrics.final_state)}});
  return nlohmann::json{{"controller", to_string(controller)}, {"where", where}, {"faults", arr}}.dump();
}

} // namespace amlfc::sim
