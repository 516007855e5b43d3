// A Python callable as an external controller of the twin (python_controller.hpp).
#include "python_controller.hpp"

namespace amlfc::python {

double PythonController::step(const sim::Observation& obs) {
  const py::object r = fn_(obs); // an exception stops the run here, as raised
  // bool is an int to Python, but True as a control output is a mistake, not 1.
  if (PyBool_Check(r.ptr()) || !(PyFloat_Check(r.ptr()) || PyLong_Check(r.ptr()) || PyIndex_Check(r.ptr()) ||
                                 (py::hasattr(r, "__float__") && !py::isinstance<py::str>(r))))
    throw py::type_error("the controller returned " + py::repr(r).cast<std::string>() +
                         " at t = " + std::to_string(obs.t_s) + " s, not a number U");
  return r.cast<double>();
}

void bind_observation(py::module_& m) {
  static constexpr const char* kFields[] = {"t_s",      "e_deg",        "de_dps",       "theta_deg",
                                            "rate_dps", "ref_deg",      "ref_rate_dps", "y_err_m",
                                            "v_mps",    "rider_present"};
  py::class_<sim::Observation>(
      m, "Observation",
      "What a Python controller gets at a control instant, as the built-in controllers get it: "
      "t_s [s]; e_deg [deg] = theta_ref - theta and de_dps [deg/s] = theta'_ref - theta' (the gyro), "
      "AMLFC's E and DE; theta_deg [deg] and rate_dps [deg/s], the readings (NaN when a sensor says "
      "it is invalid); ref_deg [deg] theta_ref (pushback included) and ref_rate_dps [deg/s]; y_err_m "
      "[m] = y - y_target; v_mps [m/s] the wheel encoder; rider_present, the footpad switch. "
      "Attributes, or obs['e_deg'].")
      .def_readonly("t_s", &sim::Observation::t_s)
      .def_readonly("e_deg", &sim::Observation::e_deg)
      .def_readonly("de_dps", &sim::Observation::de_dps)
      .def_readonly("theta_deg", &sim::Observation::theta_deg)
      .def_readonly("rate_dps", &sim::Observation::rate_dps)
      .def_readonly("ref_deg", &sim::Observation::ref_deg)
      .def_readonly("ref_rate_dps", &sim::Observation::ref_rate_dps)
      .def_readonly("y_err_m", &sim::Observation::y_err_m)
      .def_readonly("v_mps", &sim::Observation::v_mps)
      .def_readonly("rider_present", &sim::Observation::rider_present)
      .def("keys",
           [](const sim::Observation&) {
             py::list k;
             for (const char* f : kFields) k.append(f);
             return k;
           })
      .def("__getitem__",
           [](const sim::Observation& o, const std::string& key) -> py::object {
             for (const char* f : kFields)
               if (key == f) return py::cast(o).attr(f);
             throw py::key_error(key);
           })
      .def("__repr__", [](const sim::Observation& o) {
        std::string s = "Observation(";
        for (const char* f : kFields)
          s += std::string(f) + "=" + py::repr(py::cast(o).attr(f)).cast<std::string>() +
               (f == kFields[9] ? ")" : ", ");
        return s;
      });
}

} // namespace amlfc::python
