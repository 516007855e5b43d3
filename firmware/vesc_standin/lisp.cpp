// SPDX-License-Identifier: Apache-2.0
// lispBM behind the package's lisp slots, as far as its extension needs it: symbols
// (id << 4 | 4) and floats from a small ring (index << 4 | 8). The lisp build of the stand-in
// (AMLFC_STANDIN_LISP_TEST) calls the extension as a lisp console would and prints each answer.
#include <cstring>

#include "standin.hpp"

namespace amlfc::standin {

namespace {
struct Ext {
  const char* name;
  vesc::extension_fn fn;
};
Ext g_ext[4];
int g_exts = 0;
const char* g_symbols[64];
int g_nsymbols = 0;
const char* g_error_reason = nullptr;
float g_floats[16];
unsigned g_float_next = 0;
} // namespace

bool lbm_add_extension(char* name, vesc::extension_fn fn) {
  if (g_exts == 4) return false;
  g_ext[g_exts++] = {name, fn};
  return true;
}
int lbm_set_error_reason(char* s) {
  g_error_reason = s;
  return 1;
}
int lbm_add_symbol_const(const char* name, vesc::lbm_uint_t* id) {
  for (int i = 0; i < g_nsymbols; ++i)
    if (std::strcmp(g_symbols[i], name) == 0) return *id = kSymFirst + static_cast<unsigned>(i), 1;
  if (g_nsymbols == 64) return 0;
  g_symbols[g_nsymbols] = name;
  *id = kSymFirst + static_cast<unsigned>(g_nsymbols++);
  return 1;
}
vesc::lbm_value_t lbm_enc_sym(vesc::lbm_uint_t s) { return (s << 4) | 4u; }
vesc::lbm_value_t lbm_enc_float(float f) {
  const unsigned i = g_float_next++ % 16;
  g_floats[i] = f;
  return (i << 4) | 8u;
}
vesc::lbm_value_t lbm_enc_i(vesc::lbm_int_t i) { return lbm_enc_float(static_cast<float>(i)); }
float lbm_dec_as_float(vesc::lbm_value_t v) { return (v & 15u) == 8u ? g_floats[(v >> 4) % 16] : 0.0f; }
vesc::lbm_uint_t lbm_dec_sym(vesc::lbm_value_t v) { return v >> 4; }
bool lbm_is_number(vesc::lbm_value_t v) { return (v & 15u) == 8u; }
bool lbm_is_symbol(vesc::lbm_value_t v) { return (v & 15u) == 4u; }

#ifdef AMLFC_STANDIN_LISP_TEST
// Each answer printed: tests/vesc/checks.cmake compares them with tests/vesc/lisp_expected.txt.
namespace {
vesc::lbm_value_t sym(const char* name) {
  vesc::lbm_uint_t id = 0;
  lbm_add_symbol_const(name, &id);
  return lbm_enc_sym(id);
}
void show(vesc::lbm_value_t v) {
  if (lbm_is_number(v)) {
    put_number(static_cast<std::int32_t>(lbm_dec_as_float(v) * 1000.0f + 0.5f));
    say(" / 1000");
  } else if (v == lbm_enc_sym(kSymTrue)) {
    say("t");
  } else if (v == lbm_enc_sym(kSymEerror)) {
    say("eval_error: ");
    say(g_error_reason ? g_error_reason : "(no reason)");
  } else {
    say("?");
  }
}
void lisp(const char* text, const char* ext, vesc::lbm_value_t a, vesc::lbm_value_t b, unsigned n) {
  vesc::lbm_value_t args[2] = {a, b};
  for (int i = 0; i < g_exts; ++i)
    if (std::strcmp(g_ext[i].name, ext) == 0) {
      say(text);
      say(" -> ");
      show(g_ext[i].fn(args, n));
      say("\n");
      return;
    }
  say("no extension ");
  say(ext);
  say("\n");
}
} // namespace
int lisp_test() {
  lisp("(amlfc-set 'pushback_duty 0.7)", "amlfc-set", sym("pushback_duty"), lbm_enc_float(0.7f), 2);
  lisp("(amlfc-set 'pushback_duty 0.9)", "amlfc-set", sym("pushback_duty"), lbm_enc_float(0.9f), 2);
  lisp("(amlfc-get 'pushback_duty)", "amlfc-get", sym("pushback_duty"), 0, 1);
  lisp("(amlfc-set 'pushback_duty 2)", "amlfc-set", sym("pushback_duty"), lbm_enc_float(2.0f), 2);
  lisp("(amlfc-get 'pushback_duty)", "amlfc-get", sym("pushback_duty"), 0, 1);
  lisp("(amlfc-set 'pushback_duty 'high)", "amlfc-set", sym("pushback_duty"), sym("high"), 2);
  lisp("(amlfc-set 'warn_duty 0.95)", "amlfc-set", sym("warn_duty"), lbm_enc_float(0.95f), 2);
  lisp("(amlfc-get 'warn_duty)", "amlfc-get", sym("warn_duty"), 0, 1);
  lisp("(amlfc-set 'beta_init 1e7)", "amlfc-set", sym("beta_init"), lbm_enc_float(1e7f), 2);
  lisp("(amlfc-set 'no_such_key 1)", "amlfc-set", sym("no_such_key"), lbm_enc_float(1.0f), 2);
  lisp("(amlfc-set 'kp 0.5)", "amlfc-set", sym("kp"), lbm_enc_float(0.5f), 2);
  lisp("(amlfc-get 'kp)", "amlfc-get", sym("kp"), 0, 1);
  lisp("(amlfc-set 'temp_motor_c 300)", "amlfc-set", sym("temp_motor_c"), lbm_enc_float(300.0f), 2);
  lisp("(amlfc-set 'footpad_v 3)", "amlfc-set", sym("footpad_v"), lbm_enc_float(3.0f), 2);
  lisp("(amlfc-get 'footpad_v)", "amlfc-get", sym("footpad_v"), 0, 1);
  lisp("(amlfc-set 'law 'robust)", "amlfc-set", sym("law"), sym("robust"), 2);
  lisp("(amlfc-get 'law)", "amlfc-get", sym("law"), 0, 1);
  lisp("(amlfc-set 'law 2)", "amlfc-set", sym("law"), lbm_enc_float(2.0f), 2);
  lisp("(amlfc-set 'sigma_per_s 101)", "amlfc-set", sym("sigma_per_s"), lbm_enc_float(101.0f), 2);
  lisp("(amlfc-set 'sigma_per_s 0.2)", "amlfc-set", sym("sigma_per_s"), lbm_enc_float(0.2f), 2);
  return 0;
}
#else
int lisp_test() { return 0; }
#endif

} // namespace amlfc::standin
