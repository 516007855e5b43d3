// SPDX-License-Identifier: Apache-2.0
#pragma once
/// A control chain's configuration on the wire: core::ChainConfig<float> <-> ConfigMsg, and the
/// link's own part of it (the ADC ranges that turn counts into units, the link watchdog). The host
/// builds the message with to_config(); the target reads it with from_config(). What the message
/// does not carry (AMLFC's set bounds, AFSMC's constants, ...) the target takes at its defaults,
/// so a configuration survives the trip only if it has those defaults: not_carried() tells.
/// Freestanding, shared by host and target.

#include <cmath>
#include <cstdint>

#include "amlfc/core/adc.hpp"
#include "amlfc/core/chain.hpp"
#include "amlfc/link/protocol.hpp"

namespace amlfc::link {

/// What the target needs beyond the chain: its converters and its watchdog.
struct LinkSetup {
  core::AdcRange<float> tilt{-45.0f, 45.0f, 12};   // [deg] inclinometer ADC range [lo, hi)
  core::AdcRange<float> gyro{-300.0f, 300.0f, 12}; // [deg/s]
  std::uint16_t link_timeout_ms = 100;             // no valid sample for this long: motor off
};

/// The message for a chain (its LQG, if any, travels apart in lqg_block frames).
inline ConfigMsg to_config(const core::ChainConfig<float>& c, const LinkSetup& l) {
  ConfigMsg m{};
  m.controller = static_cast<std::uint8_t>(c.controller);
  m.flags = static_cast<std::uint8_t>((c.amlfc.paper_literal ? kPaperLiteral : 0) |
                                      (c.amlfc.path == core::Path::active_cell ? kActiveCell : 0) |
                                      (c.engaged ? kEngaged : 0) | (c.current_mode ? kCurrentMode : 0));
  m.link_timeout_ms = l.link_timeout_ms;
  m.control_period_s = c.control_period_s;
  m.tilt_lo_deg = l.tilt.lo;
  m.tilt_hi_deg = l.tilt.hi;
  m.gyro_lo_dps = l.gyro.lo;
  m.gyro_hi_dps = l.gyro.hi;
  m.tilt_bits = l.tilt.bits;
  m.gyro_bits = l.gyro.bits;
  m.k_out = c.k_out;
  m.supply_v = c.supply_v;
  m.tau_p_s = c.amlfc.tau_p_s;
  m.eta_m = c.amlfc.eta_m;
  m.eta_v = c.amlfc.eta_v;
  m.beta_init = c.amlfc.beta_init;
  m.beta_max = c.amlfc.beta_max;
  m.adj_deg = c.amlfc.adj_deg;
  m.kp = c.pid.kp;
  m.ki = c.pid.ki;
  m.kd = c.pid.kd;
  m.u_max = c.pid.u_max;
  m.i_limit = c.pid.i_limit;
  m.law = static_cast<std::uint8_t>(c.amlfc.law);
  const core::RobustLawParams<float>& r = c.amlfc.robust;
  m.sigma_per_s = r.sigma_per_s;
  m.emod_per_deg_s = r.emod_per_deg_s;
  m.dead_zone_deg = r.dead_zone_deg;
  m.normalise = r.normalise;
  m.slope_max = r.slope_max;
  m.rate_period_s = r.rate_period_s;
  m.supervisor = c.supervisor;
  return m;
}

/// The chain a message describes (lqg: the one written in place), at the defaults for what it
/// does not carry; AFSMC's output limit is the supply.
inline core::ChainConfig<float> chain_config(const ConfigMsg& m) {
  core::ChainConfig<float> c{};
  c.controller = static_cast<core::ControllerId>(m.controller);
  c.amlfc.tau_p_s = m.tau_p_s;
  c.amlfc.eta_m = m.eta_m;
  c.amlfc.eta_v = m.eta_v;
  c.amlfc.beta_init = m.beta_init;
  c.amlfc.beta_max = m.beta_max;
  c.amlfc.adj_deg = m.adj_deg;
  c.amlfc.path = (m.flags & kActiveCell) ? core::Path::active_cell : core::Path::full_grid;
  c.amlfc.paper_literal = (m.flags & kPaperLiteral) != 0;
  c.amlfc.law = static_cast<core::AdaptLaw>(m.law); // one the build lacks: valid_params refuses it
  c.amlfc.robust.sigma_per_s = m.sigma_per_s;       // ts_s stays: the chain sets it to control_period_s
  c.amlfc.robust.emod_per_deg_s = m.emod_per_deg_s;
  c.amlfc.robust.dead_zone_deg = m.dead_zone_deg;
  c.amlfc.robust.normalise = m.normalise;
  c.amlfc.robust.slope_max = m.slope_max;
  c.amlfc.robust.rate_period_s = m.rate_period_s;
  c.pid = {m.kp, m.ki, m.kd, m.u_max, m.i_limit};
  c.afsmc.u_max_v = m.supply_v; // the H-bridge's supply
  c.k_out = m.k_out;
  c.supply_v = m.supply_v;
  c.control_period_s = m.control_period_s;
  c.supervisor = m.supervisor;
  c.engaged = (m.flags & kEngaged) != 0;
  c.current_mode = (m.flags & kCurrentMode) != 0;
  return c;
}

/// The link's part of a message.
inline LinkSetup link_setup(const ConfigMsg& m) {
  return {{m.tilt_lo_deg, m.tilt_hi_deg, m.tilt_bits},
          {m.gyro_lo_dps, m.gyro_hi_dps, m.gyro_bits},
          m.link_timeout_ms};
}

inline bool valid(const LinkSetup& l) {
  return core::valid(l.tilt) && core::valid(l.gyro) && l.link_timeout_ms > 0;
}

/// What of a chain's configuration the message cannot carry and the configured controller uses
/// (the target would run its defaults instead), or nullptr if the target runs the chain as it is.
/// Parts the controller does not use do not count: a pid run ignores AMLFC's bounds on both sides.
inline const char* not_carried(const core::ChainConfig<float>& want) {
  const core::ChainConfig<float> got = chain_config(to_config(want, LinkSetup{}));
  const core::ControllerId id = want.controller;
  if (id == core::ControllerId::external) return "an external controller (its U is computed on the host)";
  const bool fuzzy = id == core::ControllerId::amlfc || id == core::ControllerId::fuzzy;
  if (fuzzy && !(got.amlfc.initial == want.amlfc.initial)) return "the fuzzy sets and rule table";
  if (id == core::ControllerId::amlfc &&
      !(got.amlfc.e_bounds == want.amlfc.e_bounds && got.amlfc.de_bounds == want.amlfc.de_bounds))
    return "AMLFC's set bounds ([controller] e_*, de_*)";
  if (id == core::ControllerId::amlfc && want.amlfc.rate != got.amlfc.rate)
    return "AMLFC's rate rule ([controller] rate; the firmware runs capped only)";
  // The mps2 image builds without the slope bound (AMLFC_WITHOUT_SLOPE_BOUND, docs/FIRMWARE.md): its
  // second inference a step does not fit the 5,000-instruction step. The message carries the
  // option; the image would refuse the configuration.
  if (id == core::ControllerId::amlfc && want.amlfc.law == core::AdaptLaw::robust &&
      want.amlfc.robust.slope_max != 0.0f)
    return "AMLFC's slope bound ([controller] slope_max; the firmware builds the robust law without it)";
  if (id == core::ControllerId::afsmc && !(got.afsmc == want.afsmc)) return "AFSMC's constants";
  auto used = [&](core::ChainConfig<float> c) { // what the configured controller does not use, cleared
    const core::ChainConfig<float> defaults{};
    if (!fuzzy) c.amlfc = defaults.amlfc;
    if (c.amlfc.rate == core::RateRule::capped) c.amlfc.plant = defaults.amlfc.plant; // unused
    if (id == core::ControllerId::fuzzy) {
      const auto shape = c.amlfc;
      c.amlfc = defaults.amlfc;
      c.amlfc.initial = shape.initial;
      c.amlfc.path = shape.path;
    }
    if (id != core::ControllerId::pid) c.pid = defaults.pid;
    if (id != core::ControllerId::afsmc) c.afsmc = defaults.afsmc;
    return c;
  };
  return used(got) == used(want) ? nullptr : "a value that is not finite";
}

} // namespace amlfc::link
