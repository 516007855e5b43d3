#pragma once
/// The control code of the image, kept in its own translation units (control.cpp, the step;
/// control_setup.cpp, the rest) so that the linker script can measure its flash and RAM apart
/// from the board and link code.

#include "amlfc/link/protocol.hpp"

namespace fw {

amlfc::link::AckResult control_configure(const amlfc::link::ConfigMsg& config);
bool control_configured();
/// One control step (link::TargetController<float>::step).
void control_step(const amlfc::link::SampleMsg& in, amlfc::link::TelemetryMsg& out);
void control_parameter_fault();

/// What link::Station calls: the functions above.
struct Control {
  amlfc::link::AckResult configure(const amlfc::link::ConfigMsg& c) { return control_configure(c); }
  bool configured() const { return control_configured(); }
  void step(const amlfc::link::SampleMsg& in, amlfc::link::TelemetryMsg& out) { control_step(in, out); }
  void parameter_fault() { control_parameter_fault(); }
};

} // namespace fw
