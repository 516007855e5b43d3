#pragma once
/// A Python callable as the controller of a run: fn(obs) -> U, where obs holds what the built-in
/// controllers are given at a control instant (docs/PYTHON.md). U is in AMLFC's normalised units
/// (duty = -k_out U, docs/CONVENTIONS.md); the supervisor, the PWM, the sensors and the drive are
/// the scenario's, unchanged.
///
/// What the callable does wrong: an exception stops the run and reaches the caller of run() as it
/// was raised; a value that is not a real number stops it with a TypeError; NaN or an infinity is
/// an invalid output, which the supervisor handles as it does a built-in controller's (motor off,
/// fault "controller output invalid", counted in invalid_outputs).

#include <pybind11/pybind11.h>

#include <memory>

#include "sim/runner.hpp"

namespace amlfc::python {

namespace py = pybind11;

std::unique_ptr<sim::ControlPort> make_python_port(py::object fn, const sim::Scenario& s);

void bind_observation(py::module_& m);

} // namespace amlfc::python
