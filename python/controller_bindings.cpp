// amlfc._amlfc.Amlfc, Fuzzy, Pid, Afsmc: the core's controllers as stepping objects, with the
// parameters a scenario gives them in the twin (sim::chain_setup), for a loop of the user's own.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "amlfc/core/afsmc.hpp"
#include "amlfc/core/amlfc.hpp"
#include "amlfc/core/pid.hpp"
#include "bindings.hpp"
#include "sim/controllers.hpp"

namespace amlfc::python {
namespace {

using Sets = core::ChainSets<double>;

core::ChainConfig<double> config_of(const std::string& scenario, const std::vector<std::string>& sets,
                                    sim::ControllerKind kind) {
  return sim::chain_setup(scenario_with(scenario, sets, py::none()), kind).config;
}

template <std::size_t N> py::array_t<double> array_of(const std::array<double, N>& a) {
  return py::array_t<double>(static_cast<py::ssize_t>(N), a.data());
}

py::dict sets_of(const Sets& s) {
  py::dict d;
  d["e_mean"] = array_of(s.e.mean);
  d["e_width"] = array_of(s.e.width);
  d["de_mean"] = array_of(s.de.mean);
  d["de_width"] = array_of(s.de.width);
  return d;
}

void check(bool ok, const char* what) {
  if (!ok) throw py::value_error(std::string("the ") + what + " parameters are invalid (core::valid_params)");
}

struct Amlfc {
  core::AmlfcParams<double> p;
  core::AmlfcState<double> s;
  core::AmlfcTelemetry<double, 5, 5> tel{};
  core::ControlOutput<double> out{};
  Amlfc(const std::string& scenario, const std::vector<std::string>& sets)
      : p(config_of(scenario, sets, sim::ControllerKind::amlfc).amlfc), s(core::initial_state(p)) {
    check(core::valid_params(p), "AMLFC");
  }
  double step(double e, double de) { return (out = core::step(p, s, e, de, &tel)).u; }
  py::dict telemetry() const {
    py::dict d;
    d["u"] = out.u;
    d["status"] = core::to_string(out.status);
    d["p_e_deg"] = tel.p_e;
    d["beta_m"] = tel.beta_m;
    d["beta_v"] = tel.beta_v;
    d["bound_m"] = tel.bound_m;
    d["bound_v"] = tel.bound_v;
    d["rates_recomputed"] = tel.rates_recomputed;
    d["applied"] = tel.applied;
    d["projected"] = tel.projected;
    d["repaired"] = tel.repaired;
    return d;
  }
};

struct Fuzzy {
  core::FuzzyParams<double> p;
  core::FuzzyState s{};
  core::ControlOutput<double> out{};
  Fuzzy(const std::string& scenario, const std::vector<std::string>& sets) {
    const auto c = config_of(scenario, sets, sim::ControllerKind::fuzzy).amlfc;
    p = {c.initial, c.path};
    check(core::validate(p.sys) == core::Status::ok, "fuzzy");
  }
  double step(double e, double de) { return (out = core::step(p, s, e, de)).u; }
  py::dict telemetry() const {
    py::dict d;
    d["u"] = out.u;
    d["status"] = core::to_string(out.status);
    return d;
  }
};

struct Pid {
  core::PidParams<double> p;
  core::PidState<double> s{};
  double dt_s;
  core::PidTelemetry<double> tel{};
  core::ControlOutput<double> out{};
  Pid(const std::string& scenario, const std::vector<std::string>& sets, bool tuned) {
    const auto c =
        config_of(scenario, sets, tuned ? sim::ControllerKind::pid_tuned : sim::ControllerKind::pid);
    p = c.pid;
    dt_s = c.control_period_s;
    check(core::valid_params(p), "PID");
  }
  double step(double e, double de) { return (out = core::step(p, s, e, de, dt_s, &tel)).u; }
  py::dict telemetry() const {
    py::dict d;
    d["u"] = out.u;
    d["status"] = core::to_string(out.status);
    d["p"] = tel.p;
    d["i"] = tel.i;
    d["d"] = tel.d;
    d["saturated"] = tel.saturated;
    d["integrating"] = tel.integrating;
    d["integral_deg_s"] = s.integral;
    return d;
  }
};

struct Afsmc {
  core::AfsmcParams<double> p;
  core::AfsmcState<double> s;
  double dt_s;
  core::AfsmcTelemetry<double> tel{};
  core::ControlOutput<double> out{};
  explicit Afsmc(const core::ChainConfig<double>& c)
      : p(c.afsmc), s(core::initial_state(p)), dt_s(c.control_period_s) {
    check(core::valid_params(p), "AFSMC");
  }
  Afsmc(const std::string& scenario, const std::vector<std::string>& sets)
      : Afsmc(config_of(scenario, sets, sim::ControllerKind::afsmc)) {}
  double step(double e, double de, double theta_deg, double rate_dps) {
    return (out = core::step(p, s, core::AfsmcInput<double>{e, de, theta_deg, rate_dps, 0.0}, dt_s, &tel)).u;
  }
  py::dict telemetry() const {
    py::dict d;
    d["u_v"] = out.u;
    d["status"] = core::to_string(out.status);
    d["s_radps"] = tel.s_radps;
    d["f_hat"] = tel.f_hat;
    d["g_hat"] = tel.g_hat;
    d["k_hat"] = tel.k_hat;
    d["phi_radps"] = tel.phi_radps;
    d["saturated"] = tel.saturated;
    d["adapted"] = tel.adapted;
    d["projected"] = tel.projected;
    d["repaired"] = tel.repaired;
    return d;
  }
};

} // namespace

void bind_controllers(py::module_& m) {
  using Strings = std::vector<std::string>;
  py::class_<Amlfc>(m, "Amlfc")
      .def(py::init<const std::string&, const Strings&>())
      .def("step", &Amlfc::step, py::arg("e_deg"), py::arg("de_dps"))
      .def("reset", [](Amlfc& a) { a.s = core::initial_state(a.p), a.tel = {}, a.out = {}; })
      .def_property_readonly("sets", [](const Amlfc& a) { return sets_of(a.s.sys); })
      .def_property_readonly("telemetry", &Amlfc::telemetry)
      .def_property_readonly("beta_m", [](const Amlfc& a) { return a.s.beta_m; })
      .def_property_readonly("beta_v", [](const Amlfc& a) { return a.s.beta_v; });
  py::class_<Fuzzy>(m, "Fuzzy")
      .def(py::init<const std::string&, const Strings&>())
      .def("step", &Fuzzy::step, py::arg("e_deg"), py::arg("de_dps"))
      .def("reset", [](Fuzzy& f) { f.out = {}; })
      .def_property_readonly("sets", [](const Fuzzy& f) { return sets_of(f.p.sys); })
      .def_property_readonly("telemetry", &Fuzzy::telemetry);
  py::class_<Pid>(m, "Pid")
      .def(py::init<const std::string&, const Strings&, bool>())
      .def("step", &Pid::step, py::arg("e_deg"), py::arg("de_dps"))
      .def("reset", [](Pid& p) { p.s = {}, p.tel = {}, p.out = {}; })
      .def_readonly("dt_s", &Pid::dt_s)
      .def_property_readonly("gains", [](const Pid& p) { return py::make_tuple(p.p.kp, p.p.ki, p.p.kd); })
      .def_property_readonly("sets", [](const Pid&) { return py::dict(); })
      .def_property_readonly("telemetry", &Pid::telemetry);
  py::class_<Afsmc>(m, "Afsmc")
      .def(py::init<const std::string&, const Strings&>())
      .def("step", &Afsmc::step, py::arg("e_deg"), py::arg("de_dps"), py::arg("theta_deg"),
           py::arg("rate_dps"))
      .def("reset", [](Afsmc& a) { a.s = core::initial_state(a.p), a.tel = {}, a.out = {}; })
      .def_readonly("dt_s", &Afsmc::dt_s)
      .def_property_readonly("sets",
                             [](const Afsmc& a) {
                               py::dict d;
                               d["theta_mean"] = array_of(a.p.theta_sets.mean);
                               d["theta_width"] = array_of(a.p.theta_sets.width);
                               d["rate_mean"] = array_of(a.p.rate_sets.mean);
                               d["rate_width"] = array_of(a.p.rate_sets.width);
                               return d;
                             })
      .def_property_readonly("telemetry", &Afsmc::telemetry);
}

} // namespace amlfc::python
