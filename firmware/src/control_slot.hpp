#pragma once
/// The one link::TargetController<float> of the image, shared by the two translation units of the
/// control code: control.cpp (the step, the hot path, at the image's -O2) and control_setup.cpp
/// (configuration and the parameter fault, run once a run, at -Os). See CMakeLists.txt.

#include "amlfc/link/target.hpp"

namespace fw::detail {

using Controller = amlfc::link::TargetController<float>;

// Constructed at the first configuration, which sets every member anyway. Until then the slot is
// zero, in .bss: a constinit object would sit in .data, with a 1.5 KB copy of its initial values
// in flash for nothing.
union Slot {
  Slot() {}
  Controller controller;
};
extern Slot g_slot; // static storage: zero, in .bss; the empty constructor writes nothing
extern bool g_constructed;

void construct_controller(); // in control_setup.cpp

inline Controller& controller() {
  if (!g_constructed) construct_controller();
  return g_slot.controller;
}

} // namespace fw::detail

// AFSMC's step (1.7 KB) and the safety supervisor's (2 KB at -O2, 1.7 KB at -Os), which have no
// instruction target of their own, are compiled with the run-once code, for size: control.cpp
// calls them but does not instantiate them.
extern template amlfc::core::ControlOutput<float>
amlfc::core::step<float, 5, 5>(const amlfc::core::AfsmcParams<float, 5, 5>&,
                               amlfc::core::AfsmcState<float, 5, 5>&, const amlfc::core::AfsmcInput<float>&,
                               float, amlfc::core::AfsmcTelemetry<float, 5, 5>*);
extern template amlfc::core::SupervisorOutput<float>
amlfc::core::step<float>(const amlfc::core::SupervisorParams<float>&, amlfc::core::SupervisorState<float>&,
                         const amlfc::core::SupervisorInput<float>&,
                         amlfc::core::SupervisorTelemetry<float>*);
