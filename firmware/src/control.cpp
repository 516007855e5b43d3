// The controllers of core/ in float behind the link (link::TargetController): the only
// translation unit that includes them, so its sections are the image's control code.
#include "control.hpp"

#include <memory>

#include "amlfc/link/target.hpp"
#include "board.hpp"

namespace fw {
namespace {
// Constructed at the first configuration (or LQG block), which sets every member it uses. Until
// then the slot is zero, in .bss: a constinit object would sit in .data, with a copy of its
// initial values in flash for nothing.
union Slot {
  Slot() {}
  amlfc::link::TargetController<float> controller;
};
Slot g_slot; // static storage: zero, in .bss; the empty constructor writes nothing
bool g_constructed = false;

amlfc::link::TargetController<float>& controller() {
  if (!g_constructed) {
    std::construct_at(&g_slot.controller);
    g_constructed = true;
  }
  return g_slot.controller;
}
} // namespace

amlfc::link::AckResult control_configure(const amlfc::link::ConfigMsg& config) {
  return controller().configure(config);
}
amlfc::link::AckResult control_lqg_block(const amlfc::link::LqgBlockMsg& block) {
  return controller().lqg_block(block);
}
bool control_configured() { return g_constructed && g_slot.controller.configured(); }
void control_step(const amlfc::link::SampleMsg& in, amlfc::link::TelemetryMsg& out, bool late) {
  controller().step(in, out, late, [] { return cycles(); });
}
void control_parameter_fault() { controller().parameter_fault(); }

} // namespace fw
