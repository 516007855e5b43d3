// A Python callable behind the runner's ControlPort (python_controller.hpp).
#include "python_controller.hpp"

#include <cmath>

#include "amlfc/core/pwm.hpp"
#include "amlfc/core/supervisor.hpp"
#include "sim/controllers.hpp"

namespace amlfc::python {
namespace {

/// What the callable gets: the measured quantities of one control instant.
struct Observation {
  double t_s, e_deg, de_dps, theta_deg, rate_dps, ref_deg, v_mps;
};

/// The chain's tail after its controller (core/chain.hpp): the output mapped to a duty, the
/// safety supervisor, Algorithm 2's PWM; the controller is the callable.
class PythonPort final : public sim::ControlPort {
public:
  PythonPort(py::object fn, const sim::Scenario& s) : fn_(std::move(fn)) {
    const auto c = sim::chain_setup(s, sim::ControllerKind::pid).config;
    k_out_ = c.k_out;
    ts_s_ = c.control_period_s;
    sup_p_ = c.supervisor;
    sup_s_ = c.engaged ? core::running_state(sup_p_) : core::SupervisorState<double>{};
  }

  sim::ControlReply step(const sim::ControlInput& in, sim::Sample&) override {
    const Observation obs{in.t_s,
                          in.ref_deg - in.reading.theta_deg,
                          in.ref_rate_dps - in.reading.rate_dps,
                          in.reading.theta_deg,
                          in.reading.rate_dps,
                          in.ref_deg,
                          in.v_mps};
    const py::object r = fn_(obs); // an exception stops the run here, as raised
    if (!PyFloat_Check(r.ptr()) && !PyLong_Check(r.ptr()) && !py::hasattr(r, "__float__"))
      throw py::type_error("the controller returned " + py::repr(r).cast<std::string>() +
                           " at t = " + std::to_string(in.t_s) + " s, not a number U");
    const double u = r.cast<double>();
    const bool valid = std::isfinite(u);
    core::SupervisorInput<double> si;
    si.enable = true;
    si.dt_s = ts_s_;
    si.theta_deg = in.reading.theta_deg;
    si.rate_dps = in.reading.rate_dps;
    si.tilt_counts = in.raw.tilt_counts;
    si.gyro_counts = in.raw.gyro_counts;
    si.rider_present = in.rider_present;
    si.duty_valid = valid;
    si.duty = valid ? -k_out_ * u : 0.0; // invalid output: motor off
    const auto safety = core::step(sup_p_, sup_s_, si);
    return {core::pwm_command(safety.duty),
            valid,
            valid ? u : 0.0,
            safety.duty,
            safety.state,
            safety.fault,
            safety.blocked,
            safety.theta_ref_offset_deg};
  }
  void parameter_fault() override {} // the callable's own sets, if any, are not the twin's

private:
  py::object fn_;
  double k_out_ = 1, ts_s_ = 0.005;
  core::SupervisorParams<double> sup_p_{};
  core::SupervisorState<double> sup_s_{};
};

} // namespace

std::unique_ptr<sim::ControlPort> make_python_port(py::object fn, const sim::Scenario& s) {
  return std::make_unique<PythonPort>(std::move(fn), s);
}

void bind_observation(py::module_& m) {
  static constexpr const char* kFields[] = {"t_s",      "e_deg",   "de_dps", "theta_deg",
                                            "rate_dps", "ref_deg", "v_mps"};
  py::class_<Observation>(m, "Observation",
                          "What a Python controller gets at a control instant: t_s [s], e_deg [deg] = "
                          "theta_ref - theta, de_dps [deg/s] = theta'_ref - theta' (gyro), theta_deg "
                          "[deg] and rate_dps [deg/s] (the readings), ref_deg [deg] (theta_ref), v_mps "
                          "[m/s] (the wheel encoder). Attributes, or obs['e_deg'].")
      .def_readonly("t_s", &Observation::t_s)
      .def_readonly("e_deg", &Observation::e_deg)
      .def_readonly("de_dps", &Observation::de_dps)
      .def_readonly("theta_deg", &Observation::theta_deg)
      .def_readonly("rate_dps", &Observation::rate_dps)
      .def_readonly("ref_deg", &Observation::ref_deg)
      .def_readonly("v_mps", &Observation::v_mps)
      .def("keys",
           [](const Observation&) {
             py::list k;
             for (const char* f : kFields) k.append(f);
             return k;
           })
      .def("__getitem__",
           [](const Observation& o, const std::string& key) { return py::cast(o).attr(key.c_str()); })
      .def("__repr__", [](const Observation& o) {
        return "Observation(t_s=" + std::to_string(o.t_s) + ", e_deg=" + std::to_string(o.e_deg) +
               ", de_dps=" + std::to_string(o.de_dps) + ", theta_deg=" + std::to_string(o.theta_deg) +
               ", rate_dps=" + std::to_string(o.rate_dps) + ", ref_deg=" + std::to_string(o.ref_deg) +
               ", v_mps=" + std::to_string(o.v_mps) + ")";
      });
}

} // namespace amlfc::python
