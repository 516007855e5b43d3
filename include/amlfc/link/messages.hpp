// SPDX-License-Identifier: Apache-2.0
#pragma once
/// The messages host and target exchange over the link (docs/FIRMWARE.md), one struct a frame
/// type, each with the one order of its fields (visit) that link/wire.hpp encodes, sizes and
/// decodes. Every type has one payload length (payload_length), so a frame's header alone says
/// whether its length is right. Freestanding.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "amlfc/core/chain.hpp"
#include "amlfc/link/wire.hpp"

namespace amlfc::link {

/// The protocol's version, in every frame's header (link/frame.hpp). What each one changed:
/// 2: the safety supervisor runs on the target (its thresholds in ConfigMsg, the footpad in
/// SampleMsg, its state, fault and pushback offset in TelemetryMsg).
/// 3: the current drive (kCurrentMode, SampleMsg::drive_duty).
/// 4: the pushback family, warnings, reasons and degraded modes: the thresholds travel in their own
/// frame (SupervisorMsg), the samples carry speed, battery, temperature and the half footpad, the
/// telemetry the warning, the pushback's reason and the mode.
/// 5: the warning's hold time (SupervisorParams::warn_hold_s) ends SupervisorMsg.
/// 6: AMLFC's adaptive law and the robust law's options (core/robust_law.hpp) end ConfigMsg.
inline constexpr std::uint8_t kVersion = 6;

enum class FrameType : std::uint8_t {
  // host -> target
  config = 0x01,     // controller and parameters; answered by ack
  sample = 0x02,     // one control instant: ADC counts and the outer loop's values; answered by telemetry
  fault = 0x03,      // inject the parameter fault of the parameter-uncertainty scenario; answered by ack
  query = 0x04,      // ask for the counters; answered by stats
  stop = 0x05,       // end the run: the target answers ack, then exits (semihosting) with code 0
  lqg_block = 0x06,  // part of the LQG's parameters, sent before the config of an lqg run; answered by ack
  supervisor = 0x07, // the safety supervisor's thresholds, sent before the config; answered by ack
  // target -> host
  hello = 0x80,     // sent once at boot
  ack = 0x81,       // config, fault or stop done (or refused)
  telemetry = 0x82, // the answer to a sample
  stats = 0x83,     // the answer to a query
  safe = 0x84,      // unsolicited: no valid sample for link_timeout_ms, the motor is off
};

/// Which controller runs on the target: the chain's (core/controller_id.hpp).
using ControllerId = core::ControllerId;

/// The state of the link the target reports; the safety supervisor's own state (docs/SUPERVISOR.md)
/// is TelemetryMsg::safety.
enum class TargetState : std::uint8_t {
  unconfigured = 0, // no valid config yet: samples are answered with the motor off
  running = 1,      // configured, samples arriving
  link_lost = 2,    // no valid sample for link_timeout_ms: motor off until the next sample
};

enum class AckResult : std::uint8_t {
  ok = 0,
  bad_config = 1,
  unknown_controller = 2,
  not_configured = 3,
  incomplete_lqg = 4, // an lqg config before every lqg_block of one load arrived
  bad_lqg_block = 5,  // a block that is not one of the layout's (total, offset, count) or not finite
};

/// Sample flag bits: the sensor's status line says the reading is not valid (the simulator's NaN
/// fault); the target then treats the reading as non-finite. kRiderPresent is the footpad switch.
inline constexpr std::uint8_t kTiltInvalid = 0x01;
inline constexpr std::uint8_t kGyroInvalid = 0x02;
inline constexpr std::uint8_t kRiderPresent = 0x04;
inline constexpr std::uint8_t kHalfPad = 0x08; // only one half of the footpad is pressed
/// Config flag bits. kEngaged starts the supervisor in RUNNING with its soft start done (a
/// scenario that begins mid-ride); without it the supervisor starts DISABLED and the rider must
/// engage it (READY, then the engage gate).
inline constexpr std::uint8_t kPaperLiteral = 0x01;
inline constexpr std::uint8_t kActiveCell = 0x02;
inline constexpr std::uint8_t kEngaged = 0x04;
/// The chain commands a share of the drive's full current, and its duty pushback watches the duty
/// the drive reports (core::ChainConfig::current_mode, docs/RIDING.md).
inline constexpr std::uint8_t kCurrentMode = 0x08;

struct HelloMsg {
  static constexpr FrameType type = FrameType::hello;
  std::uint8_t protocol = kVersion;
  std::uint32_t cycle_hz = 0;       // rate of the counter behind TelemetryMsg::step_cycles
  std::uint32_t cycle_overhead = 0; // counts of an empty measured region (subtract it)
  std::uint32_t stack_bytes = 0;    // size of the stack region
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.protocol);
    v(s.cycle_hz);
    v(s.cycle_overhead);
    v(s.stack_bytes);
  }
};

namespace detail {
/// The core's AMLFC defaults, read at compile time by ConfigMsg's initialisers.
inline constexpr core::AmlfcParams<float> kAmlfcDefaults = core::default_amlfc_params<float>();
} // namespace detail

struct ConfigMsg {
  static constexpr FrameType type = FrameType::config;
  std::uint8_t controller = static_cast<std::uint8_t>(ControllerId::amlfc);
  std::uint8_t flags = kEngaged;             // kPaperLiteral, kActiveCell, kEngaged, kCurrentMode
  std::uint16_t link_timeout_ms = 100;       // no valid sample for this long: motor off
  float control_period_s = 0.005f;           // Ts: the PID's integral, AFSMC's adaptation
  float tilt_lo_deg = -45, tilt_hi_deg = 45; // inclinometer ADC range [lo, hi)
  float gyro_lo_dps = -300, gyro_hi_dps = 300;
  std::uint8_t tilt_bits = 12, gyro_bits = 12;
  float k_out = 1;     // duty = -k_out U (AMLFC, fuzzy, PID)
  float supply_v = 24; // duty = -u_c / supply_v (AFSMC), and AFSMC's u_max
  // AMLFC (the scenario's [controller] keys)
  float tau_p_s = 0.1f, eta_m = 1, eta_v = 0.5f, beta_init = 0.02f, beta_max = 0.2f, adj_deg = 0.1f;
  // PID (the scenario's [pid] keys, or the tuned gains)
  float kp = 0.2f, ki = 0.1f, kd = 0.2f, u_max = 1, i_limit = 10;
  // AMLFC's adaptive law (core::AdaptLaw) and the robust law's options (core::RobustLawParams,
  // the scenario's [controller] keys; its ts_s is control_period_s, set by the chain). Their
  // defaults are the core's, so a target configured without a host (the VESC package's lisp
  // settings) runs the core's default law.
  std::uint8_t law = static_cast<std::uint8_t>(detail::kAmlfcDefaults.law);
  float sigma_per_s = detail::kAmlfcDefaults.robust.sigma_per_s;
  float emod_per_deg_s = detail::kAmlfcDefaults.robust.emod_per_deg_s;
  float dead_zone_deg = detail::kAmlfcDefaults.robust.dead_zone_deg;
  float normalise = detail::kAmlfcDefaults.robust.normalise;
  float slope_max = detail::kAmlfcDefaults.robust.slope_max;
  float rate_period_s = detail::kAmlfcDefaults.robust.rate_period_s;
  // lqg: the LQG's parameters come before this frame, in lqg_block frames (link/lqg_blocks.hpp)
  // The safety supervisor's thresholds (the scenario's [supervisor] keys). Not in this frame's
  // payload (they would not fit its one-byte length): they travel in a SupervisorMsg before it,
  // and the target fills them in from the last one it accepted (defaults if none).
  core::SupervisorParams<float> supervisor{};
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.controller);
    v(s.flags);
    v(s.link_timeout_ms);
    v(s.control_period_s);
    v(s.tilt_lo_deg);
    v(s.tilt_hi_deg);
    v(s.gyro_lo_dps);
    v(s.gyro_hi_dps);
    v(s.tilt_bits);
    v(s.gyro_bits);
    v(s.k_out);
    v(s.supply_v);
    v(s.tau_p_s);
    v(s.eta_m);
    v(s.eta_v);
    v(s.beta_init);
    v(s.beta_max);
    v(s.adj_deg);
    v(s.kp);
    v(s.ki);
    v(s.kd);
    v(s.u_max);
    v(s.i_limit);
    v(s.law);
    v(s.sigma_per_s);
    v(s.emod_per_deg_s);
    v(s.dead_zone_deg);
    v(s.normalise);
    v(s.slope_max);
    v(s.rate_period_s);
  }
};

/// The safety supervisor's thresholds (core::SupervisorParams, in for_each_param's order). The
/// target refuses a set valid_params() rejects (ack bad_config) and keeps the previous one.
struct SupervisorMsg {
  static constexpr FrameType type = FrameType::supervisor;
  core::SupervisorParams<float> p{};
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    core::for_each_param(s.p, s.p, [&v](auto& x, auto&) { v(x); });
  }
};

/// One control instant. The counts are what the board's ADC gives after Algorithm 1's averaging;
/// the rest is what the host's outer position loop and the wheel encoder know.
struct SampleMsg {
  static constexpr FrameType type = FrameType::sample;
  std::uint16_t tilt_counts = 0;
  std::uint16_t gyro_counts = 0;
  std::uint8_t flags = 0;   // kTiltInvalid, kGyroInvalid, kRiderPresent, kHalfPad
  float ref_deg = 0;        // theta_ref, with the supervisor's pushback offset already added
  float ref_rate_dps = 0;   // theta'_ref
  float ref_accel_dps2 = 0; // theta''_ref
  float y_err_m = 0;        // y - y_target
  float v_mps = 0;          // y'
  float drive_duty = 0;     // current mode: the duty the drive needed for its current (signed)
  float battery_v = NAN;    // the pack's voltage; NaN: none (no voltage limits)
  float motor_temp_c = NAN; // the winding's temperature; NaN: none
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.tilt_counts);
    v(s.gyro_counts);
    v(s.flags);
    v(s.ref_deg);
    v(s.ref_rate_dps);
    v(s.ref_accel_dps2);
    v(s.y_err_m);
    v(s.v_mps);
    v(s.drive_duty);
    v(s.battery_v);
    v(s.motor_temp_c);
  }
};

/// The answer to a sample (type telemetry), or the unsolicited safe-state report (type safe).
struct TelemetryMsg {
  static constexpr FrameType type = FrameType::telemetry;
  std::uint16_t sample_seq = 0;          // the sample this answers (the last one, for a safe report)
  std::uint8_t pwm_reg = 0;              // Algorithm 2's 8-bit register, 0..255
  std::uint8_t forward = 1;              // direction line: 1 drives the wheel forward
  std::uint8_t status = 0;               // core::Status of the controller's output (0: ok)
  std::uint8_t state = 0;                // TargetState
  std::uint8_t safety = 0;               // core::SafetyState of the supervisor after this step
  std::uint8_t fault = 0;                // core::Fault: why it is in FAULT (none otherwise)
  std::uint8_t blocked = 0;              // core::Fault: in READY, what withheld the engage
  std::uint8_t warning = 0;              // core::Reason: the rider's warning (0: quiet)
  std::uint8_t pushback_reason = 0;      // core::Reason: the modifier the offset heads for
  std::uint8_t mode = 0;                 // core::Mode: how RUNNING balances
  std::uint8_t mode_fault = 0;           // core::Fault: what started a degraded mode
  float ref_offset_deg = 0;              // the supervisor's pushback: the host adds it to theta_ref
  float u = 0;                           // the controller's output (U, volts for AFSMC, duty for LQR)
  float duty_cmd = 0;                    // the duty before Algorithm 2
  float p_e = 0, beta_m = 0, beta_v = 0; // AMLFC's propagation error (deg) and rates
  // the fuzzy sets now (the chain's shape, core/chain.hpp)
  std::array<float, core::ChainSets<float>::n_e> e_mean{}, e_width{};
  std::array<float, core::ChainSets<float>::n_de> de_mean{}, de_width{};
  std::uint32_t step_cycles = 0;       // counter ticks the control step took (HelloMsg::cycle_hz)
  std::uint32_t controller_cycles = 0; // of which the controller's own core::step (0: not measured)
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.sample_seq);
    v(s.pwm_reg);
    v(s.forward);
    v(s.status);
    v(s.state);
    v(s.safety);
    v(s.fault);
    v(s.blocked);
    v(s.warning);
    v(s.pushback_reason);
    v(s.mode);
    v(s.mode_fault);
    v(s.ref_offset_deg);
    v(s.u);
    v(s.duty_cmd);
    v(s.p_e);
    v(s.beta_m);
    v(s.beta_v);
    v(s.e_mean);
    v(s.e_width);
    v(s.de_mean);
    v(s.de_width);
    v(s.step_cycles);
    v(s.controller_cycles);
  }
};

struct AckMsg {
  static constexpr FrameType type = FrameType::ack;
  std::uint16_t request_seq = 0;
  std::uint8_t request_type = 0;
  std::uint8_t result = 0; // AckResult
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.request_seq);
    v(s.request_type);
    v(s.result);
  }
};

/// What the target's side of the link has seen, and what the target costs.
struct StatsMsg {
  static constexpr FrameType type = FrameType::stats;
  std::uint32_t frames_ok = 0;     // frames with a good CRC
  std::uint32_t bad_crc = 0;       // CRC mismatch
  std::uint32_t bad_header = 0;    // wrong version, unknown type or wrong length for the type
  std::uint32_t skipped_bytes = 0; // bytes outside any frame while hunting for a sync pair
  std::uint32_t lost = 0;          // samples missing in seq gaps
  std::uint32_t replays = 0;       // a sample with the last seq again (answered again, not stepped)
  std::uint32_t stale = 0;         // a sample older than the last one (dropped)
  std::uint32_t timeouts = 0;      // times the link watchdog switched the motor off
  std::uint32_t steps = 0;         // control steps run
  std::uint32_t unconfigured = 0;  // samples refused before a valid config
  std::uint32_t max_step_cycles = 0;
  std::uint32_t stack_used_bytes = 0; // high-water mark of the painted stack
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.frames_ok);
    v(s.bad_crc);
    v(s.bad_header);
    v(s.skipped_bytes);
    v(s.lost);
    v(s.replays);
    v(s.stale);
    v(s.timeouts);
    v(s.steps);
    v(s.unconfigured);
    v(s.max_step_cycles);
    v(s.stack_used_bytes);
  }
};

/// Values of one lqg_block frame: 26 floats keep its payload (109 bytes) within the longest frame's.
inline constexpr std::size_t kLqgBlockValues = 26;

/// One block of the LQG's parameters: values [offset, offset + count) of the one order of
/// core::lqg_value (link/lqg_blocks.hpp builds and stores them). Blocks start at
/// multiples of kLqgBlockValues and are full but for the last; values past count are 0.
struct LqgBlockMsg {
  static constexpr FrameType type = FrameType::lqg_block;
  std::uint16_t total = 0;  // values of the whole layout as the sender knows it (core::kLqgValues)
  std::uint16_t offset = 0; // index of values[0]
  std::uint8_t count = 0;   // values used, 1..kLqgBlockValues
  std::array<float, kLqgBlockValues> values{};
  template <typename S, typename V> static constexpr void visit(S& s, V& v) {
    v(s.total);
    v(s.offset);
    v(s.count);
    v(s.values);
  }
};

/// Requests without a payload.
template <FrameType Type> struct EmptyMsg {
  static constexpr FrameType type = Type;
  template <typename S, typename V> static constexpr void visit(S&, V&) {}
};
using FaultMsg = EmptyMsg<FrameType::fault>;
using QueryMsg = EmptyMsg<FrameType::query>;
using StopMsg = EmptyMsg<FrameType::stop>;

/// Bytes of a message's payload.
template <typename Msg> constexpr std::size_t payload_size() {
  Msg m{};
  Sizer s;
  Msg::visit(m, s);
  return s.n;
}

/// The one payload length of each frame type; -1 for a type this version does not know.
constexpr int payload_length(std::uint8_t type) {
  switch (static_cast<FrameType>(type)) {
  case FrameType::config: return static_cast<int>(payload_size<ConfigMsg>());
  case FrameType::sample: return static_cast<int>(payload_size<SampleMsg>());
  case FrameType::lqg_block: return static_cast<int>(payload_size<LqgBlockMsg>());
  case FrameType::supervisor: return static_cast<int>(payload_size<SupervisorMsg>());
  case FrameType::fault:
  case FrameType::query:
  case FrameType::stop: return 0;
  case FrameType::hello: return static_cast<int>(payload_size<HelloMsg>());
  case FrameType::ack: return static_cast<int>(payload_size<AckMsg>());
  case FrameType::telemetry:
  case FrameType::safe: return static_cast<int>(payload_size<TelemetryMsg>());
  case FrameType::stats: return static_cast<int>(payload_size<StatsMsg>());
  }
  return -1;
}

namespace detail {
constexpr std::size_t larger(std::size_t a, std::size_t b) { return a > b ? a : b; }
} // namespace detail
inline constexpr std::size_t kMaxPayload = detail::larger(
    payload_size<TelemetryMsg>(), detail::larger(payload_size<ConfigMsg>(), payload_size<SupervisorMsg>()));
static_assert(kMaxPayload <= 255, "the length field is one byte");
static_assert(payload_size<StatsMsg>() <= kMaxPayload && payload_size<SampleMsg>() <= kMaxPayload);
static_assert(payload_size<LqgBlockMsg>() <= kMaxPayload, "an LQG block is no longer than the longest frame");

} // namespace amlfc::link
