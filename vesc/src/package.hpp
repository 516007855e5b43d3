// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// The package's state and the functions its translation units share. All state lives in one
/// block from the firmware's malloc slot (no writable globals: a package runs in place from flash
/// and nothing relocates its data), reached through the firmware's get_arg(PROG_ADDR).

#include <cstdint>

#include "amlfc/link/protocol.hpp"
#include "amlfc/link/target.hpp"
#include "amlfc_vesc/vesc_if.hpp"

namespace amlfc::vesc {

/// One lisp setting: the scenario file's key, its unit and range (src/sim/scenario.cpp's tables),
/// and where it lives. Names are inline arrays, not pointers: a pointer in a table would be an
/// absolute address that nothing relocates.
struct Setting {
  char key[22];
  char unit[10];
  float lo, hi;
  std::uint8_t where; // 0: link::ConfigMsg, 1: core::SupervisorParams<float>, 2: the package's own,
                      // 3: the ConfigMsg's law (a byte)
  std::uint16_t offset;
};

inline constexpr int kSettings = 43;

struct PackageParams {
  float footpad_v = 2.5f;  // [V] a footpad half reads above this when pressed; [0, 3.3]
  float haptic_a = 2.0f;   // [A] square wave on the current while a warning sounds; [0, 10], 0: off
  float haptic_hz = 10.0f; // [Hz] its frequency (the tone's, where the firmware has foc_play_tone); [1, 50]
};

struct State {
  link::TargetController<float> chain;
  link::ConfigMsg config{}; // the chain's configuration (lisp settings or app data)
  core::SupervisorParams<float> supervisor{};
  PackageParams own{};
  link::Decoder decoder; // app data from VESC Tool (or the stand-in): link frames
  core::AdcRange<float> tilt{-45.0f, 45.0f, 12}, gyro{-300.0f, 300.0f, 12};
  std::array<std::uint8_t, link::kMaxFrame> tx{};
  std::uint16_t tx_seq = 0;
  handle_t sem = nullptr, thread = nullptr;
  float dt_s = 0.005f;     // the IMU callback's period
  float offset_deg = 0.0f; // the supervisor's pushback offset, for the next step's theta_ref
  bool have_ref = false;   // a reference came as app data (the twin's rider): use it as it is
  float ref_deg = 0, ref_rate_dps = 0, y_err_m = 0;
  bool telemetry = false; // a configuration came as app data: answer every step with telemetry
  bool tone = false;
  std::uint32_t steps = 0;
  lbm_uint_t symbol[kSettings]{};
  lbm_uint_t law_symbol[2]{}; // 'paper and 'robust, the values of the law setting
  char message[120]{};        // the last refusal, kept for lbm_set_error_reason (it keeps the pointer)
};

State& state();
const Setting& setting(int i);
void register_settings(State& s);
/// Reconfigures the chain with s.config and s.supervisor; ok or the link's refusal.
link::AckResult apply(State& s);
template <typename Msg> void send_app(State& s, const Msg& m) {
  const std::size_t n = link::encode(m, s.tx_seq++, std::span<std::uint8_t>(s.tx), Msg::type);
  AMLFC_VESC(send_app_data)(s.tx.data(), static_cast<unsigned>(n));
}

} // namespace amlfc::vesc
