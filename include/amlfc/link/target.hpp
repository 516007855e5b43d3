#pragma once
/// The controller's side of the serial link: what the firmware does with each frame. The same
/// code runs on the Cortex-M4F (firmware/) and, compiled for the host in float, as the host-only
/// reference of processor-in-the-loop runs (src/pil/). Freestanding: no heap, no exceptions, no
/// I/O, no virtual dispatch; the board is a template parameter.
///
///   TargetController<T>  the controllers of core/ behind one configure / lqg_block / step / fault
///                        interface: ADC counts to units, e and de, the step, the output-to-duty
///                        mapping, the safety supervisor (SPEC section 8) and Algorithm 2's PWM
///                        register.
///   Station<C, B>        the frame handler: decoding, sequence checks, replies, the link
///                        watchdog that turns the motor off when samples stop arriving.

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <type_traits>

#include "amlfc/core/adc.hpp"
#include "amlfc/core/afsmc.hpp"
#include "amlfc/core/amlfc.hpp"
#include "amlfc/core/lqr.hpp"
#include "amlfc/core/pid.hpp"
#include "amlfc/core/pwm.hpp"
#include "amlfc/core/supervisor.hpp"
#include "amlfc/link/lqg_blocks.hpp"
#include "amlfc/link/protocol.hpp"

namespace amlfc::link {

/// The controllers of core/ in precision T, configured from a ConfigMsg. Only the configured
/// controller's parameters and state exist, in one slot that configure() constructs (1.3 KB in
/// float, the LQG's; side by side they would not fit the 2 KB budget). The LQG's parameters come
/// before its config, in lqg_block frames, and are assembled in that slot.
/// A cycle counter that does not count: the host float twin has none worth reading.
struct NoClock {
  constexpr std::uint32_t operator()() const { return 0; }
};

template <typename T> class TargetController {
public:
  /// Takes a configuration; on anything but ok nothing changes (the previous one, if any, stays).
  /// lqr needs every block of one LQG load first (incomplete_lqg), and each load configures once.
  AckResult configure(const ConfigMsg& c) {
    if (c.controller < static_cast<std::uint8_t>(ControllerId::amlfc) ||
        c.controller > static_cast<std::uint8_t>(ControllerId::lqr))
      return AckResult::unknown_controller;
    const core::AdcRange<T> tilt{T(c.tilt_lo_deg), T(c.tilt_hi_deg), c.tilt_bits};
    const core::AdcRange<T> gyro{T(c.gyro_lo_dps), T(c.gyro_hi_dps), c.gyro_bits};
    const auto sup = core::convert_params<T>(c.supervisor);
    if (!(core::valid(tilt) && core::valid(gyro) && std::isfinite(c.control_period_s) &&
          c.control_period_s > 0.0f && std::isfinite(c.k_out) && std::isfinite(c.supply_v) &&
          c.supply_v > 0.0f && c.link_timeout_ms > 0 && core::valid_params(sup)))
      return AckResult::bad_config;
    const auto id = static_cast<ControllerId>(c.controller);
    switch (id) {
    case ControllerId::amlfc:
    case ControllerId::fuzzy: { // the fixed controller runs AMLFC's initial sets
      auto p = core::default_amlfc_params<T>();
      p.tau_p_s = T(c.tau_p_s);
      p.eta_m = T(c.eta_m);
      p.eta_v = T(c.eta_v);
      p.beta_init = T(c.beta_init);
      p.beta_max = T(c.beta_max);
      p.adj_deg = T(c.adj_deg);
      p.path = (c.flags & kActiveCell) ? core::Path::active_cell : core::Path::full_grid;
      p.paper_literal = (c.flags & kPaperLiteral) != 0;
      if (!core::valid_params(p)) return AckResult::bad_config;
      if (id == ControllerId::amlfc)
        std::construct_at(&slot_.amlfc, Amlfc{p, core::initial_state(p)});
      else
        std::construct_at(&slot_.fuzzy, Fuzzy{{p.initial, p.path}, {}});
      break;
    }
    case ControllerId::pid: {
      const core::PidParams<T> p{T(c.kp), T(c.ki), T(c.kd), T(c.u_max), T(c.i_limit)};
      if (!core::valid_params(p)) return AckResult::bad_config;
      std::construct_at(&slot_.pid, Pid{p, {}});
      break;
    }
    case ControllerId::afsmc: {
      auto p = core::default_afsmc_params<T>();
      p.u_max_v = T(c.supply_v); // the H-bridge's supply
      if (!core::valid_params(p)) return AckResult::bad_config;
      std::construct_at(&slot_.afsmc, Afsmc{p, core::initial_state(p)});
      break;
    }
    case ControllerId::lqr: // the slot holds a load in progress: complete, and usable?
      if (configured_ || id_ != ControllerId::lqr || lqg_blocks_ != kLqgAllBlocks)
        return AckResult::incomplete_lqg;
      // Every value was checked finite as its block came (lqg_block_index); core::valid_params
      // would scan the 317 again, in flash the target is short of.
      if (!core::valid_limits(slot_.lqg.p)) return AckResult::bad_config;
      slot_.lqg.s = {};
      break;
    }
    id_ = id;
    lqg_blocks_ = 0; // a load configures once; the next block starts another
    ts_s_ = T(c.control_period_s);
    k_out_ = T(c.k_out);
    supply_v_ = T(c.supply_v);
    tilt_ = tilt;
    gyro_ = gyro;
    sup_p_ = sup;
    sup_s_ = (c.flags & kEngaged) ? core::running_state(sup_p_) : core::SupervisorState<T>{};
    configured_ = true;
    return AckResult::ok;
  }

  /// One block of the LQG's parameters (link/lqg_blocks.hpp). The first block of a load takes the
  /// slot: whatever controller ran is no longer configured (the motor goes off, Station::handle),
  /// until a config. A block that is not the layout's changes nothing.
  AckResult lqg_block(const LqgBlockMsg& b) {
    const int index = lqg_block_index(b);
    if (index < 0) return AckResult::bad_lqg_block;
    if (configured_ || id_ != ControllerId::lqr) {
      configured_ = false;
      id_ = ControllerId::lqr;
      std::construct_at(&slot_.lqg);
      lqg_blocks_ = 0;
    }
    store_lqg_block(slot_.lqg.p, b);
    lqg_blocks_ = static_cast<std::uint16_t>(lqg_blocks_ | (1u << index));
    return AckResult::ok;
  }

  bool configured() const { return configured_; }

  /// One control step: counts to deg and deg/s (the board's ADC ranges), e = theta_ref - theta and
  /// de = theta'_ref - theta' (SPEC section 2), the controller, its duty, the safety supervisor and
  /// the PWM. Fills every field of `out` but the sequence numbers, the link state and the cycle
  /// count. `late`: the step comes after control instants that did not happen (the link was lost
  /// or samples are missing), which the supervisor takes as a missed deadline.
  /// `clock` reads the board's cycle counter; the controller's own step is timed with it
  /// (TelemetryMsg::controller_cycles), apart from the conversion, the supervisor and the PWM.
  template <typename Clock = NoClock>
  void step(const SampleMsg& in, TelemetryMsg& out, bool late = false, Clock clock = {}) {
    if (!configured_) { // motor off; Station never asks, but a step must not run on zeros
      out.status = static_cast<std::uint8_t>(core::Status::bad_parameters);
      out.pwm_reg = 0;
      return;
    }
    constexpr T nan = std::numeric_limits<T>::quiet_NaN();
    constexpr T deg_per_rad = T(180) / T(3.14159265358979323846);
    const T theta_deg = (in.flags & kTiltInvalid) ? nan : core::to_units(tilt_, in.tilt_counts);
    const T rate_dps = (in.flags & kGyroInvalid) ? nan : core::to_units(gyro_, in.gyro_counts);
    const T e = T(in.ref_deg) - theta_deg, de = T(in.ref_rate_dps) - rate_dps;
    const core::FuzzySystem<T, 5, 5>* sys = nullptr; // the sets reported, for the fuzzy controllers
    core::ControlOutput<T> u;
    out.p_e = out.beta_m = out.beta_v = 0;
    const std::uint32_t c0 = clock();
    switch (id_) {
    case ControllerId::amlfc: {
      core::AmlfcTelemetry<T, 5, 5> tel;
      u = core::step(slot_.amlfc.p, slot_.amlfc.s, e, de, &tel);
      sys = &slot_.amlfc.s.sys;
      out.p_e = float(tel.p_e);
      out.beta_m = float(slot_.amlfc.s.beta_m);
      out.beta_v = float(slot_.amlfc.s.beta_v);
      break;
    }
    case ControllerId::fuzzy:
      u = core::step(slot_.fuzzy.p, slot_.fuzzy.s, e, de);
      sys = &slot_.fuzzy.p.sys;
      break;
    case ControllerId::pid: u = core::step(slot_.pid.p, slot_.pid.s, e, de, ts_s_); break;
    case ControllerId::afsmc:
      // theta''_ref = 0, as on the host (src/sim/runner.cpp says why): the outer loop's reference
      // differenced twice feeds AFSMC's own previous output back.
      u = core::step(slot_.afsmc.p, slot_.afsmc.s, core::AfsmcInput<T>{e, de, theta_deg, rate_dps, T(0)},
                     ts_s_);
      break;
    case ControllerId::lqr:
      // As the host's runner: the readings in SI, and theta_ref as e + theta (to rounding), the
      // shared outer loop's lean that eq. 23 measures against.
      u = core::step(slot_.lqg.p, slot_.lqg.s,
                     core::LqgInput<T>{theta_deg / deg_per_rad, rate_dps / deg_per_rad, T(in.y_err_m),
                                       T(in.v_mps), (e + theta_deg) / deg_per_rad});
      break;
    }
    out.controller_cycles = clock() - c0;
    // The output-to-duty mapping of each controller: -k_out U for the model-free ones (SPEC
    // section 2), -u_c / supply for AFSMC's volts, LQR's duty as it is. Invalid output: motor off.
    T duty = T(0);
    if (u.valid()) {
      if (id_ == ControllerId::afsmc)
        duty = -u.u / supply_v_;
      else if (id_ == ControllerId::lqr)
        duty = u.u;
      else
        duty = -k_out_ * u.u;
    }
    // Every controller runs behind the supervisor, as in the simulator (src/sim/runner.cpp). The
    // period is the configured one: the step runs once per control instant (in a
    // processor-in-the-loop run the host's plant is the clock), and an instant that did not
    // happen arrives as `late`. The link watchdog (Station::poll) stays: it is what stops the
    // motor while no sample arrives at all.
    core::SupervisorInput<T> si;
    si.enable = true;
    si.dt_s = ts_s_;
    si.deadline_missed = late;
    si.theta_deg = theta_deg;
    si.rate_dps = rate_dps;
    si.tilt_counts = in.tilt_counts;
    si.gyro_counts = in.gyro_counts;
    si.rider_present = (in.flags & kRiderPresent) != 0;
    si.duty = duty;
    si.duty_valid = u.valid();
    const core::SupervisorOutput<T> so = core::step(sup_p_, sup_s_, si);
    duty = so.duty; // 0 in every state but RUNNING, and finite
    out.safety = static_cast<std::uint8_t>(so.state);
    out.fault = static_cast<std::uint8_t>(so.fault);
    out.blocked = static_cast<std::uint8_t>(so.blocked);
    out.ref_offset_deg = float(so.theta_ref_offset_deg);
    const core::PwmCommand pwm = core::pwm_command(duty);
    out.pwm_reg = pwm.reg;
    out.forward = pwm.forward ? 1 : 0;
    out.status = static_cast<std::uint8_t>(u.status);
    out.u = float(u.u);
    out.duty_cmd = float(duty);
    for (std::size_t k = 0; k < 5; ++k) { // 0 for the controllers without fuzzy sets
      out.e_mean[k] = sys ? float(sys->e.mean[k]) : 0.0f;
      out.e_width[k] = sys ? float(sys->e.width[k]) : 0.0f;
      out.de_mean[k] = sys ? float(sys->de.mean[k]) : 0.0f;
      out.de_width[k] = sys ? float(sys->de.width[k]) : 0.0f;
    }
  }

  /// The parameter-uncertainty case (Fig. 16), as the host's runner does it: the NB set of E and
  /// of DE get mean 0 and width 0; AMLFC repairs them at its next step, the fixed controller's
  /// broken sets stop firing. No effect on the controllers without these sets.
  void parameter_fault() {
    if (!configured_ || (id_ != ControllerId::amlfc && id_ != ControllerId::fuzzy)) return;
    auto& sys = id_ == ControllerId::amlfc ? slot_.amlfc.s.sys : slot_.fuzzy.p.sys;
    sys.e.mean[0] = sys.e.width[0] = T(0);
    sys.de.mean[0] = sys.de.width[0] = T(0);
    if (id_ == ControllerId::fuzzy) core::disable_degenerate_sets(slot_.fuzzy.p.sys);
  }

private:
  template <typename P, typename S> struct Held {
    P p;
    S s;
  };
  using Amlfc = Held<core::AmlfcParams<T>, core::AmlfcState<T>>;
  using Fuzzy = Held<core::FuzzyParams<T>, core::FuzzyState>;
  using Pid = Held<core::PidParams<T>, core::PidState<T>>;
  using Afsmc = Held<core::AfsmcParams<T>, core::AfsmcState<T>>;
  using Lqg = Held<core::LqgParams<T>, core::LqgState<T>>;
  /// One controller at a time: the member id_ names, constructed by configure() (or, for the
  /// LQG, by its first block). Plain data, so replacing a member needs no destructor.
  union Slot {
    Slot() {} // nothing is held until configure()
    Amlfc amlfc;
    Fuzzy fuzzy;
    Pid pid;
    Afsmc afsmc;
    Lqg lqg;
  };
  static_assert(std::is_trivially_destructible_v<Amlfc> && std::is_trivially_destructible_v<Fuzzy> &&
                std::is_trivially_destructible_v<Pid> && std::is_trivially_destructible_v<Afsmc> &&
                std::is_trivially_destructible_v<Lqg>);

  // configure() sets every member: until then they only have to be harmless.
  ControllerId id_{};            // what the slot holds (configured or not)
  bool configured_ = false;      // the slot's controller runs
  std::uint16_t lqg_blocks_ = 0; // bit i: block i of the LQG load in the slot arrived
  T ts_s_{}, k_out_{}, supply_v_{};
  core::AdcRange<T> tilt_{};
  core::AdcRange<T> gyro_{};
  Slot slot_;
  core::SupervisorParams<T> sup_p_{};
  core::SupervisorState<T> sup_s_{};
};

/// The frame handler. `Control` has configure / lqg_block / step / parameter_fault / configured as
/// TargetController; `Board` provides
///   void send(std::span<const std::uint8_t> frame);          // to the host
///   template <class F> std::uint32_t measure(F&& f);          // runs f, returns counter ticks
///   void drive(core::PwmCommand);                             // the H-bridge
///   std::uint32_t stack_used_bytes();                         // painted-stack high-water mark
/// Time comes in as milliseconds (any free-running count; differences wrap correctly).
template <typename Control, typename Board> class Station {
public:
  Station(Control& control, Board& board) : control_(control), board_(board) {}

  /// Announces the target: protocol version and what its counters mean.
  void hello(const HelloMsg& h) { send(h); }

  /// One received byte; whole frames are handled as they complete.
  void receive(std::uint8_t byte, std::uint32_t now_ms) {
    decoder_.push(byte, [&](const Frame& f) { handle(f, now_ms); });
  }

  /// The link watchdog, from the main loop: no valid sample for link_timeout_ms while running
  /// switches the motor off and reports it once with a `safe` frame. The next valid sample
  /// resumes control (the host decides whether to send one).
  void poll(std::uint32_t now_ms) {
    if (state_ != TargetState::running || now_ms - last_sample_ms_ <= timeout_ms_) return;
    state_ = TargetState::link_lost;
    motor_ = {};
    board_.drive(motor_);
    ++stats_.timeouts;
    TelemetryMsg t{};
    t.sample_seq = last_sample_seq_;
    t.state = static_cast<std::uint8_t>(state_);
    send(t, FrameType::safe);
  }

  bool stop_requested() const { return stop_; }
  TargetState state() const { return state_; }
  core::PwmCommand motor() const { return motor_; }
  StatsMsg stats() const {
    StatsMsg s = stats_;
    const DecoderCounters& d = decoder_.counters();
    s.frames_ok = d.frames_ok;
    s.bad_crc = d.bad_crc;
    s.bad_header = d.bad_header;
    s.skipped_bytes = d.skipped_bytes;
    s.lost = rx_seq_.lost;
    s.replays = rx_seq_.replays;
    s.stale = rx_seq_.stale;
    s.stack_used_bytes = board_.stack_used_bytes();
    return s;
  }

private:
  Control& control_;
  Board& board_;
  Decoder decoder_;
  SequenceTracker rx_seq_;            // the host's requests after the configuration: samples, faults, queries
  bool skipped_ = false;              // a gap showed on a request that was not a sample
  std::uint16_t last_sample_seq_ = 0; // the last sample stepped, for the safe report
  std::uint16_t tx_seq_ = 0;
  TargetState state_ = TargetState::unconfigured;
  std::uint32_t last_sample_ms_ = 0;
  std::uint32_t timeout_ms_ = 100;
  core::PwmCommand motor_{};
  StatsMsg stats_{};
  std::array<std::uint8_t, kMaxFrame> tx_{};   // the frame being sent
  std::array<std::uint8_t, kMaxFrame> last_{}; // the last telemetry frame, resent on a replay
  std::size_t last_len_ = 0;
  bool stop_ = false;

  template <typename Msg> std::size_t send(const Msg& m, FrameType type = Msg::type) {
    const std::size_t n = encode(m, tx_seq_++, std::span<std::uint8_t>(tx_), type);
    board_.send(std::span<const std::uint8_t>(tx_.data(), n));
    return n;
  }

  void ack(const Frame& f, AckResult r) {
    send(AckMsg{f.seq, static_cast<std::uint8_t>(f.type), static_cast<std::uint8_t>(r)});
  }

  void handle(const Frame& f, std::uint32_t now_ms) {
    switch (f.type) {
    case FrameType::config: {
      ConfigMsg c{};
      if (!decode(f.payload, c)) return;
      const AckResult r = control_.configure(c);
      if (r == AckResult::ok) {
        timeout_ms_ = c.link_timeout_ms;
        rx_seq_.reset(); // a new run numbers its requests afresh
        skipped_ = false;
        last_len_ = 0;
        state_ = TargetState::running;
        last_sample_ms_ = now_ms;
        stats_.steps = stats_.max_step_cycles = 0;
      }
      ack(f, r);
      return;
    }
    case FrameType::lqg_block: {
      LqgBlockMsg b{};
      if (!decode(f.payload, b)) return;
      const bool was_configured = control_.configured();
      const AckResult r = control_.lqg_block(b);
      if (was_configured && !control_.configured()) { // the load took the running controller's slot
        state_ = TargetState::unconfigured;
        motor_ = {};
        board_.drive(motor_);
      }
      ack(f, r);
      return;
    }
    case FrameType::sample: on_sample(f, now_ms); return;
    case FrameType::fault:
      note_seq(f.seq);
      control_.parameter_fault();
      ack(f, control_.configured() ? AckResult::ok : AckResult::not_configured);
      return;
    case FrameType::query:
      note_seq(f.seq);
      send(stats());
      return;
    case FrameType::stop:
      motor_ = {};
      board_.drive(motor_);
      stop_ = true;
      ack(f, AckResult::ok);
      return;
    default: return; // a frame only the target sends: ignore it
    }
  }

  /// One numbering covers all of the host's requests, so a request between two samples is not a
  /// lost sample; a gap before it still is.
  void note_seq(std::uint16_t seq) {
    if (control_.configured() && rx_seq_.check(seq) == SeqVerdict::gap) skipped_ = true;
  }

  void on_sample(const Frame& f, std::uint32_t now_ms) {
    SampleMsg in{};
    if (!decode(f.payload, in)) return;
    if (!control_.configured()) {
      ++stats_.unconfigured;
      TelemetryMsg t{};
      t.sample_seq = f.seq;
      t.status = static_cast<std::uint8_t>(core::Status::bad_parameters);
      send(t);
      return;
    }
    const SeqVerdict verdict = rx_seq_.check(f.seq);
    switch (verdict) {
    case SeqVerdict::replay: // the host did not get our answer: the same answer again, no new step
      if (last_len_ > 0) board_.send(std::span<const std::uint8_t>(last_.data(), last_len_));
      return;
    case SeqVerdict::stale: return; // older than what was already acted on
    default: break;                 // first, next, or a gap (counted): act on the newest
    }
    // Control instants were skipped: samples lost in a gap, or none for link_timeout_ms. The
    // supervisor takes it as a missed deadline and latches its fault: the loop lost its inputs,
    // and only a re-arm (a new configuration) restarts the motor.
    const bool late = verdict == SeqVerdict::gap || skipped_ || state_ == TargetState::link_lost;
    skipped_ = false;
    last_sample_ms_ = now_ms;
    last_sample_seq_ = f.seq;
    state_ = TargetState::running;
    TelemetryMsg t{};
    t.sample_seq = f.seq;
    t.step_cycles = board_.measure([&] { control_.step(in, t, late); });
    t.state = static_cast<std::uint8_t>(state_);
    motor_ = {t.pwm_reg, t.forward != 0};
    board_.drive(motor_);
    ++stats_.steps;
    if (t.step_cycles > stats_.max_step_cycles) stats_.max_step_cycles = t.step_cycles;
    last_len_ = send(t);
    for (std::size_t i = 0; i < last_len_; ++i) last_[i] = tx_[i];
  }
};

} // namespace amlfc::link
