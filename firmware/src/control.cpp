// The controllers of core/ in float behind the link (link::TargetController): the only
// translation unit that includes them, so its sections are the image's control code.
#include "control.hpp"

#include "amlfc/link/target.hpp"

namespace fw {
namespace {
constinit amlfc::link::TargetController<float> g_controller;
} // namespace

amlfc::link::AckResult control_configure(const amlfc::link::ConfigMsg& config) {
  return g_controller.configure(config);
}
bool control_configured() { return g_controller.configured(); }
void control_step(const amlfc::link::SampleMsg& in, amlfc::link::TelemetryMsg& out) {
  g_controller.step(in, out);
}
void control_parameter_fault() { g_controller.parameter_fault(); }

} // namespace fw
