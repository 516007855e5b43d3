// SPDX-License-Identifier: GPL-3.0-or-later
// The lisp extension: (amlfc-set 'key value) and (amlfc-get 'key), with the scenario files' keys,
// units and ranges (src/sim/scenario.cpp's tables; docs/SCENARIOS.md). A value out of range or of
// the wrong type is refused with the key and the range, and nothing changes; so is a set the
// supervisor's consistency rules or the chain's own checks refuse.
#include <cmath>
#include <cstddef>

#include "package.hpp"

namespace amlfc::vesc {
namespace {

using C = link::ConfigMsg;
using S = core::SupervisorParams<float>;
#define CFG(k, lo, hi, unit)                                                                                 \
  { #k, unit, lo, hi, 0, offsetof(C, k) }
#define SUP(k, lo, hi, unit)                                                                                 \
  { #k, unit, lo, hi, 1, offsetof(S, k) }
#define OWN(k, lo, hi, unit)                                                                                 \
  { #k, unit, lo, hi, 2, offsetof(PackageParams, k) }
#define LAW(k)                                                                                               \
  { #k, "-", 0.0f, 1.0f, 3, offsetof(C, k) }
// Flash, plain data: every member is a number or an inline array.
constexpr Setting kTable[kSettings] = {
    CFG(k_out, 0.01f, 100.0f, "-"),
    CFG(tau_p_s, 0.0f, 10.0f, "s"),
    CFG(eta_m, 1e-6f, 1.999999f, "-"),
    CFG(eta_v, 1e-6f, 1.999999f, "-"),
    CFG(beta_init, 1e-9f, 1e6f, "-"),
    CFG(beta_max, 1e-9f, 1e6f, "-"),
    CFG(adj_deg, 0.0f, 10.0f, "deg"),
    LAW(law),
    CFG(sigma_per_s, 0.0f, 100.0f, "1/s"),
    CFG(emod_per_deg_s, 0.0f, 100.0f, "1/(deg s)"),
    CFG(dead_zone_deg, 0.0f, 10.0f, "deg"),
    CFG(normalise, 0.0f, 1e6f, "-"),
    CFG(slope_max, 0.0f, 100.0f, "-"),
    CFG(rate_period_s, 0.0f, 1.0f, "s"),
    CFG(kp, 0.0f, 100.0f, "1/deg"),
    CFG(ki, 0.0f, 100.0f, "1/(deg s)"),
    CFG(kd, 0.0f, 100.0f, "1/(deg/s)"),
    CFG(u_max, 1e-3f, 100.0f, "-"),
    CFG(i_limit, 0.0f, 1e4f, "deg s"),
    SUP(engage_pitch_deg, 1e-3f, 30.0f, "deg"),
    SUP(soft_start_s, 0.0f, 10.0f, "s"),
    SUP(max_duty, 1e-3f, 1.0f, "-"),
    SUP(pitch_limit_deg, 1e-3f, 90.0f, "deg"),
    SUP(pitch_hold_s, 0.0f, 5.0f, "s"),
    SUP(rider_off_hold_s, 0.0f, 5.0f, "s"),
    SUP(pushback_duty, 1e-3f, 1.0f, "-"),
    SUP(pushback_deg, 0.0f, 15.0f, "deg"),
    SUP(warn_duty, 1e-3f, 1.0f, "-"),
    SUP(speed_kmh, 1e-3f, 200.0f, "km/h"),
    SUP(warn_speed_kmh, 1e-3f, 200.0f, "km/h"),
    SUP(cells, 1.0f, 40.0f, "cells"),
    SUP(lv_cell_v, 2.0f, 5.0f, "V"),
    SUP(warn_lv_cell_v, 2.0f, 5.0f, "V"),
    SUP(hv_cell_v, 2.0f, 5.0f, "V"),
    SUP(warn_hv_cell_v, 2.0f, 5.0f, "V"),
    SUP(temp_motor_c, -50.0f, 250.0f, "degC"),
    SUP(warn_temp_motor_c, -50.0f, 250.0f, "degC"),
    SUP(walk_kmh, 0.0f, 50.0f, "km/h"),
    SUP(half_pad_kmh, 0.0f, 50.0f, "km/h"),
    SUP(warn_hold_s, 0.0f, 5.0f, "s"),
    OWN(footpad_v, 0.0f, 3.3f, "V"),
    OWN(haptic_a, 0.0f, 10.0f, "A"),
    OWN(haptic_hz, 1.0f, 50.0f, "Hz"),
};
#undef CFG
#undef SUP
#undef OWN
#undef LAW

float* field(State& s, const Setting& k) {
  unsigned char* base = k.where == 0   ? reinterpret_cast<unsigned char*>(&s.config)
                        : k.where == 1 ? reinterpret_cast<unsigned char*>(&s.supervisor)
                                       : reinterpret_cast<unsigned char*>(&s.own);
  return reinterpret_cast<float*>(base + k.offset);
}

/// A small text builder: no printf of our own (it would pull in newlib's, and its tables).
struct Text {
  char* p;
  std::size_t n = 0, cap;
  Text& add(const char* s) {
    while (*s && n + 1 < cap) p[n++] = *s++;
    p[n] = 0;
    return *this;
  }
  Text& unit(const char* u) { return u[0] == '-' && !u[1] ? *this : add(" ").add(u); } // none for "-"
  Text& whole(std::uint32_t w) { // decimal digits, most significant first
    char d[11];
    int i = 0;
    do {
      d[i++] = static_cast<char>('0' + w % 10);
      w /= 10;
    } while (w && i < 10);
    while (i) {
      const char c[2] = {d[--i], 0};
      add(c);
    }
    return *this;
  }
  Text& num(float v) { // up to 6 significant digits, enough to name a range
    if (!std::isfinite(v)) return add(std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf"));
    if (v < 0) {
      add("-");
      v = -v;
    }
    if (v != 0 && (v < 1e-3f || v >= 1e6f)) { // powers of ten: the ranges' 1e-9, 1e6
      int e = 0;
      // The exponent of the value, then its mantissa to four decimals: float scaling by ten drifts.
      while (v >= 10.0f) {
        v /= 10.0f;
        ++e;
      }
      while (v < 1.0f) {
        v *= 10.0f;
        --e;
      }
      v = static_cast<float>(static_cast<std::uint32_t>(v * 1e4f + 0.5f)) / 1e4f;
      if (v >= 10.0f) {
        v /= 10.0f;
        ++e;
      }
      num(v);
      add("e");
      if (e < 0) {
        add("-");
        e = -e;
      }
      return whole(static_cast<std::uint32_t>(e));
    }
    const auto w = static_cast<std::uint32_t>(v);
    float frac = v - static_cast<float>(w);
    whole(w);
    int digits = 0;
    if (frac > 5e-5f) {
      add(".");
      while (frac > 5e-5f && digits < 4) {
        frac *= 10.0f;
        const int k = static_cast<int>(frac);
        char c[2] = {static_cast<char>('0' + k), 0};
        add(c);
        frac -= static_cast<float>(k);
        ++digits;
      }
    }
    return *this;
  }
};

lbm_value_t refuse(State& s, Text& t) {
  AMLFC_VESC(lbm_set_error_reason)(s.message);
  (void)t;
  return AMLFC_VESC(lbm_enc_sym)(AMLFC_VESC_WORD(lbm_enc_sym_eerror));
}

int find(State& s, lbm_value_t v) {
  if (!AMLFC_VESC(lbm_is_symbol)(v)) return -1;
  const lbm_uint_t id = AMLFC_VESC(lbm_dec_sym)(v);
  for (int i = 0; i < kSettings; ++i)
    if (s.symbol[i] == id) return i;
  return -1;
}

lbm_value_t unknown(State& s, const char* what) {
  Text t{s.message, 0, sizeof s.message};
  t.add(what).add(
      ": the first argument is a setting's quoted name, e.g. 'pushback_duty (vesc/README.md lists them)");
  return refuse(s, t);
}

/// The adaptive law (a byte of the ConfigMsg, core::AdaptLaw): 'paper or 'robust, or 0 or 1;
/// amlfc-get answers the number.
lbm_value_t set_law(State& s, lbm_value_t v) {
  Text t{s.message, 0, sizeof s.message};
  int law = -1;
  if (AMLFC_VESC(lbm_is_symbol)(v)) {
    const lbm_uint_t id = AMLFC_VESC(lbm_dec_sym)(v);
    for (int j = 0; j < 2; ++j)
      if (s.law_symbol[j] == id) law = j;
  } else if (AMLFC_VESC(lbm_is_number)(v)) {
    const float x = AMLFC_VESC(lbm_dec_as_float)(v);
    if (x == 0.0f || x == 1.0f) law = static_cast<int>(x);
  }
  if (law < 0) {
    t.add("amlfc-set: law takes 'paper or 'robust (0 or 1); nothing changed");
    return refuse(s, t);
  }
  const std::uint8_t before = s.config.law;
  s.config.law = static_cast<std::uint8_t>(law);
  if (apply(s) != link::AckResult::ok) {
    s.config.law = before;
    apply(s);
    t.add("amlfc-set: law is refused by the controller's checks (docs/SCENARIOS.md); nothing changed");
    return refuse(s, t);
  }
  return AMLFC_VESC(lbm_enc_sym)(AMLFC_VESC_WORD(lbm_enc_sym_true));
}

lbm_value_t ext_set(lbm_value_t* args, lbm_uint_t argn) {
  State& s = state();
  if (argn != 2) return unknown(s, "amlfc-set takes two arguments");
  const int i = find(s, args[0]);
  if (i < 0) return unknown(s, "amlfc-set");
  const Setting& k = kTable[i];
  if (k.where == 3) return set_law(s, args[1]);
  Text t{s.message, 0, sizeof s.message};
  if (!AMLFC_VESC(lbm_is_number)(args[1])) {
    t.add("amlfc-set: ")
        .add(k.key)
        .add(" takes a number in [")
        .num(k.lo)
        .add(", ")
        .num(k.hi)
        .add("]")
        .unit(k.unit)
        .add("; nothing changed");
    return refuse(s, t);
  }
  const float v = AMLFC_VESC(lbm_dec_as_float)(args[1]);
  if (!(v >= k.lo && v <= k.hi)) {
    t.add("amlfc-set: ")
        .add(k.key)
        .add(" = ")
        .num(v)
        .add(" is outside [")
        .num(k.lo)
        .add(", ")
        .num(k.hi)
        .add("]")
        .unit(k.unit)
        .add("; nothing changed");
    return refuse(s, t);
  }
  float* f = field(s, k);
  const float before = *f;
  *f = v;
  if (k.where == 1) {
    if (const char* rule = core::invalid_reason(s.supervisor)) {
      *f = before;
      t.add("amlfc-set: ").add(k.key).add(" = ").num(v).add(" breaks ").add(rule).add("; nothing changed");
      return refuse(s, t);
    }
  }
  if (k.where != 2 && apply(s) != link::AckResult::ok) {
    *f = before;
    apply(s);
    t.add("amlfc-set: ")
        .add(k.key)
        .add(" = ")
        .num(v)
        .add(" is refused by the controller's checks (docs/SCENARIOS.md); nothing changed");
    return refuse(s, t);
  }
  return AMLFC_VESC(lbm_enc_sym)(AMLFC_VESC_WORD(lbm_enc_sym_true));
}

lbm_value_t ext_get(lbm_value_t* args, lbm_uint_t argn) {
  State& s = state();
  if (argn != 1) return unknown(s, "amlfc-get takes one argument");
  const int i = find(s, args[0]);
  if (i < 0) return unknown(s, "amlfc-get");
  if (kTable[i].where == 3) return AMLFC_VESC(lbm_enc_float)(static_cast<float>(s.config.law)); // 0, 1
  return AMLFC_VESC(lbm_enc_float)(*field(s, kTable[i]));
}

} // namespace

const Setting& setting(int i) { return kTable[i]; }

void register_settings(State& s) {
  for (int i = 0; i < kSettings; ++i) AMLFC_VESC(lbm_add_symbol_const)(kTable[i].key, &s.symbol[i]);
  AMLFC_VESC(lbm_add_symbol_const)("paper", &s.law_symbol[0]); // core::AdaptLaw's order
  AMLFC_VESC(lbm_add_symbol_const)("robust", &s.law_symbol[1]);
  AMLFC_VESC(lbm_add_extension)(const_cast<char*>("amlfc-set"), ext_set);
  AMLFC_VESC(lbm_add_extension)(const_cast<char*>("amlfc-get"), ext_get);
}

} // namespace amlfc::vesc
