// SPDX-License-Identifier: Apache-2.0
// The host twin behind the package's motor, IMU and IO slots, in the firmware's units (pitch in
// rad, gyro in deg/s, footpads in V), the app-data slots, and the function table that names them.
#include "amlfc/core/adc.hpp"
#include "standin.hpp"

namespace amlfc::standin {

namespace {
struct Twin {
  link::SampleMsg s{};
  amlfc::core::AdcRange<float> tilt{-45.0f, 45.0f, 12}, gyro{-300.0f, 300.0f, 12};
  float ts_s = 0.005f;
  float current_a = 0;
  bool released = true;
  std::uint32_t timeout_resets = 0, set_currents = 0;
};
Twin g_twin;
float imu_get_pitch() {
  if (g_twin.s.flags & link::kTiltInvalid) return __builtin_nanf("");
  return amlfc::core::to_units(g_twin.tilt, g_twin.s.tilt_counts) / 57.29577951308232f; // rad
}
void imu_get_gyro(float* g) {
  g[0] = 0;
  g[1] = gyro_dps(); // deg/s, pitch axis
  g[2] = 0;
}
float io_read_analog(vesc::pin_t pin) { // the footpad's two halves, in volts
  const bool on = (g_twin.s.flags & link::kRiderPresent) != 0, half = (g_twin.s.flags & link::kHalfPad) != 0;
  if (pin == vesc::kPinAdc1) return on ? 3.0f : 0.0f;
  if (pin == vesc::kPinAdc2) return on && !half ? 3.0f : 0.0f;
  return 0.0f;
}
float mc_get_speed() { return g_twin.s.v_mps; }
float mc_get_duty_cycle_now() { return g_twin.s.drive_duty; }
float mc_get_input_voltage_filtered() { return g_twin.s.battery_v; }
float mc_temp_motor_filtered() { return g_twin.s.motor_temp_c; }
void mc_set_current(float a) {
  g_twin.current_a = a;
  g_twin.released = false;
  ++g_twin.set_currents;
}
void mc_release_motor() {
  g_twin.current_a = 0;
  g_twin.released = true;
}
void timeout_reset() { ++g_twin.timeout_resets; }
float get_cfg_float(vesc::cfg_param_t p) {
  return p == vesc::kCfgCurrentMax ? 60.0f : p == vesc::kCfgCurrentMin ? -60.0f : 0.0f;
}
std::uint32_t timer_time_now() { return ticks(); }
void imu_set_read_callback(vesc::imu_read_fn f) { g_imu = f; }
bool set_app_data_handler(vesc::app_data_fn f) {
  g_app = f;
  return true;
}
void** get_arg(std::uint32_t) { return &g_info.arg; }

// What the package answers as app data: acks and telemetry, in the link's frames. Only kept here,
// and decoded after the package's step (take_replies), so that a step's count is the package's
// work and not the stand-in's.
link::Decoder g_reply_decoder;
std::uint8_t g_replies[1024];
std::size_t g_nreplies = 0;
void send_app_data(unsigned char* data, unsigned int len) {
  for (unsigned i = 0; i < len && g_nreplies < sizeof g_replies; ++i) g_replies[g_nreplies++] = data[i];
}
} // namespace

vesc::LibInfo g_info{};
vesc::imu_read_fn g_imu = nullptr;
vesc::app_data_fn g_app = nullptr;
std::uint8_t g_last_ack = 0xFF;
link::TelemetryMsg g_last_telemetry{};
bool g_have_telemetry = false;

float gyro_dps() {
  if (g_twin.s.flags & link::kGyroInvalid) return __builtin_nanf("");
  return amlfc::core::to_units(g_twin.gyro, g_twin.s.gyro_counts);
}
void twin_set_sample(const link::SampleMsg& s) { g_twin.s = s; }
void twin_configure(const link::ConfigMsg& c) {
  g_twin.tilt = {c.tilt_lo_deg, c.tilt_hi_deg, c.tilt_bits};
  g_twin.gyro = {c.gyro_lo_dps, c.gyro_hi_dps, c.gyro_bits};
  g_twin.ts_s = c.control_period_s;
}
float twin_ts_s() { return g_twin.ts_s; }

void take_replies() {
  for (std::size_t i = 0; i < g_nreplies; ++i)
    g_reply_decoder.push(g_replies[i], [](const link::Frame& f) {
      if (f.type == link::FrameType::ack) {
        link::AckMsg a{};
        if (link::decode(f.payload, a)) g_last_ack = a.result;
      } else if (f.type == link::FrameType::telemetry) {
        g_have_telemetry = link::decode(f.payload, g_last_telemetry);
      }
    });
  g_nreplies = 0;
}

void fill_table() {
  auto& t = __vesc_table;
  for (auto& w : t.word) w = 0; // a slot this firmware lacks is null
#define SET(name, fn)                                                                                        \
  t.word[static_cast<std::size_t>(vesc::Slot::name)] = reinterpret_cast<std::uintptr_t>(fn)
#define VAL(name, v) t.word[static_cast<std::size_t>(vesc::Slot::name)] = v
  SET(lbm_add_extension, lbm_add_extension);
  SET(lbm_set_error_reason, lbm_set_error_reason);
  SET(lbm_add_symbol_const, lbm_add_symbol_const);
  SET(lbm_enc_i, lbm_enc_i);
  SET(lbm_enc_float, lbm_enc_float);
  SET(lbm_enc_sym, lbm_enc_sym);
  SET(lbm_dec_as_float, lbm_dec_as_float);
  SET(lbm_dec_sym, lbm_dec_sym);
  SET(lbm_is_number, lbm_is_number);
  SET(lbm_is_symbol, lbm_is_symbol);
  VAL(lbm_enc_sym_true, kSymTrue);
  VAL(lbm_enc_sym_terror, kSymTerror);
  VAL(lbm_enc_sym_eerror, kSymEerror);
  SET(printf, os_printf);
  SET(malloc, os_malloc);
  SET(free, os_free);
  SET(spawn, os_spawn);
  SET(request_terminate, os_request_terminate);
  SET(should_terminate, os_should_terminate);
  SET(get_arg, get_arg);
  SET(io_read_analog, io_read_analog);
  SET(mc_set_current, mc_set_current);
  SET(mc_release_motor, mc_release_motor);
  SET(mc_get_duty_cycle_now, mc_get_duty_cycle_now);
  SET(mc_get_input_voltage_filtered, mc_get_input_voltage_filtered);
  SET(mc_temp_motor_filtered, mc_temp_motor_filtered);
  SET(mc_get_speed, mc_get_speed);
  SET(send_app_data, send_app_data);
  SET(set_app_data_handler, set_app_data_handler);
  SET(imu_get_pitch, imu_get_pitch);
  SET(imu_get_gyro, imu_get_gyro);
  SET(timeout_reset, timeout_reset);
  SET(get_cfg_float, get_cfg_float);
  SET(timer_time_now, timer_time_now);
  SET(imu_set_read_callback, imu_set_read_callback);
  SET(sem_create, os_sem_create);
  SET(sem_wait, os_sem_wait);
  SET(sem_signal, os_sem_signal);
  // foc_play_tone and foc_stop_audio stay null: QEMU has no motor to sing, and the package falls
  // back to the square wave on the current.
#ifdef AMLFC_STANDIN_LEAVE_OUT
  t.word[static_cast<std::size_t>(vesc::Slot::AMLFC_STANDIN_LEAVE_OUT)] = 0; // the missing-slot test
#endif
#undef SET
#undef VAL
}

} // namespace amlfc::standin
