// SPDX-License-Identifier: Apache-2.0
// The VESC firmware's stand-in on QEMU's netduinoplus2 (STM32F405): the firmware itself does not
// boot in QEMU (it waits on the clock controller), so this image does what it does for a package
// (docs/FIRMWARE.md, "The VESC package"): fills the function table, starts the package placed in
// flash by calling base + 4 | 1 with a lib_info*, and backs the slots with the host twin over the
// PIL link on USART1 (pitch, gyro, footpads, speed, duty, voltage, temperature in; the current out).
// The package is configured with the link's own frames as app data, and answers with telemetry.
#include <cstdarg>
#include <cstdint>
#include <cstring>
#include <new>

#include "amlfc/core/adc.hpp"
#include "amlfc/link/protocol.hpp"
#include "amlfc/link/target.hpp"
#include "amlfc_vesc/vesc_if.hpp"

namespace link = amlfc::link;
namespace vesc = amlfc::vesc;

extern "C" {
extern std::uint32_t __data_load, __data_start, __data_end, __bss_start, __bss_end;
extern std::uint32_t __stack_start, __stack_end, __heap_start, __heap_end;
extern amlfc::vesc::Table __vesc_table; // netduinoplus2.ld: SRAM's last 2 KB
extern const std::uint8_t __package_start[], __package_end[];
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int main();
void ctx_switch(std::uint32_t** save_sp, std::uint32_t* new_sp);
void thread_entry();
}

namespace {

// --- the board: QEMU's STM32F405 -------------------------------------------------------------------
template <typename T = std::uint32_t> volatile T& reg(std::uint32_t a) {
  return *reinterpret_cast<volatile T*>(a);
}
constexpr std::uint32_t kUsart1 = 0x40011000; // QEMU's first -serial: SR 0, DR 4, BRR 8, CR1 0xC
constexpr std::uint32_t kTim2 = 0x40000000;   // 32-bit, counts QEMU's 1 GHz timer clock
constexpr std::uint32_t kTim3 = 0x40000400;   // only written, to wake QEMU (Usart1_Handler)
constexpr std::uint32_t kPaint = 0xA5A5A5A5u;
volatile std::uint32_t g_ms = 0;

void semihost(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}
void say(const char* s) { semihost(0x04, s); } // SYS_WRITE0, to QEMU's stderr
[[noreturn]] void leave(int code) {
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(code)}; // ADP_Stopped_ApplicationExit
  semihost(0x20, block);                                                       // SYS_EXIT_EXTENDED
  for (;;) {
  }
}

// Received bytes: the RX interrupt fills a ring, the main loop drains it and sleeps in WFI
// between frames. A busy poll would run QEMU's virtual clock (-icount) while the host computes,
// and the link watchdog would see 100 ms pass between two samples.
volatile std::uint8_t g_rx[512];
volatile std::uint32_t g_rx_head = 0, g_rx_tail = 0;
void uart_init() {
  reg(kUsart1 + 0x0C) = (1u << 13) | (1u << 5) | (1u << 3) | (1u << 2); // UE, RXNEIE, TE, RE
  reg(0xE000E104) = 1u << (37 - 32);                                    // NVIC: USART1 is IRQ 37
}
bool uart_read(std::uint8_t& b) {
  if (g_rx_tail == g_rx_head) return false;
  b = g_rx[g_rx_tail % 512];
  g_rx_tail = g_rx_tail + 1;
  return true;
}
void uart_write(const std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    while (!(reg(kUsart1) & (1u << 7))) {
    } // TXE
    reg(kUsart1 + 4) = p[i];
  }
}
std::uint32_t ticks() { return reg(kTim2 + 0x24); } // CNT: ns of QEMU's virtual clock

// --- the firmware's services: heap, one thread, semaphores -------------------------------------------
std::uint8_t* g_heap = nullptr;
void* os_malloc(std::size_t n) {
  n = (n + 7u) & ~std::size_t{7};
  if (g_heap + n > reinterpret_cast<std::uint8_t*>(&__heap_end)) return nullptr;
  void* p = g_heap;
  g_heap += n;
  std::memset(p, 0, n);
  return p;
}
void os_free(void*) {} // the stand-in's runs end with the image

struct Thread {
  std::uint32_t* sp = nullptr;
  std::uint32_t* stack = nullptr;
  std::size_t words = 0;
  bool terminate = false, done = false;
};
Thread g_thread;
std::uint32_t* g_main_sp = nullptr;
bool g_in_thread = false;

void run_thread() { // until it waits again
  if (!g_thread.sp || g_thread.done) return;
  g_in_thread = true;
  ctx_switch(&g_main_sp, g_thread.sp);
  g_in_thread = false;
}
void yield_to_main() { ctx_switch(&g_thread.sp, g_main_sp); }

vesc::handle_t os_spawn(vesc::thread_fn fun, std::size_t bytes, const char*, void* arg) {
  if (g_thread.stack) return nullptr; // one is all the package asks for
  g_thread.words = bytes / 4;
  g_thread.stack = static_cast<std::uint32_t*>(os_malloc(bytes));
  if (!g_thread.stack) return nullptr;
  for (std::size_t i = 0; i < g_thread.words; ++i) g_thread.stack[i] = kPaint;
  // ctx_switch's frame: s16-s31, r3-r11, then the address it returns to; r4 = fun, r5 = arg.
  std::uint32_t* sp = g_thread.stack + g_thread.words - 26;
  for (int i = 0; i < 26; ++i) sp[i] = 0;
  sp[16 + 1] = reinterpret_cast<std::uint32_t>(fun);
  sp[16 + 2] = reinterpret_cast<std::uint32_t>(arg);
  sp[25] = reinterpret_cast<std::uint32_t>(&thread_entry);
  g_thread.sp = sp;
  return &g_thread;
}
std::uint32_t thread_stack_used() {
  if (!g_thread.stack) return 0;
  std::size_t i = 0;
  while (i < g_thread.words && g_thread.stack[i] == kPaint) ++i;
  return static_cast<std::uint32_t>((g_thread.words - i) * 4);
}
bool os_should_terminate() { return g_thread.terminate; }
void os_request_terminate(vesc::handle_t) {
  g_thread.terminate = true;
  while (!g_thread.done) run_thread();
}
struct Sem {
  std::uint32_t count = 0;
};
vesc::handle_t os_sem_create() {
  void* p = os_malloc(sizeof(Sem));
  return p ? new (p) Sem{} : nullptr;
}
void os_sem_wait(vesc::handle_t h) {
  auto* s = static_cast<Sem*>(h);
  while (s->count == 0) yield_to_main();
  --s->count;
}
void os_sem_signal(vesc::handle_t h) { ++static_cast<Sem*>(h)->count; }

void put_number(std::int32_t v) {
  char d[12];
  int i = 0;
  const bool neg = v < 0;
  std::uint32_t u = neg ? 0u - static_cast<std::uint32_t>(v) : static_cast<std::uint32_t>(v);
  do {
    d[i++] = static_cast<char>('0' + u % 10);
    u /= 10;
  } while (u);
  char out[14];
  int k = 0;
  if (neg) out[k++] = '-';
  while (i) out[k++] = d[--i];
  out[k] = 0;
  say(out);
}
int os_printf(const char* fmt, ...) { // %s and %d: what the package prints
  va_list ap;
  va_start(ap, fmt);
  char one[2] = {0, 0};
  for (const char* p = fmt; *p; ++p) {
    if (*p == '%' && p[1] == 's') {
      say(va_arg(ap, const char*));
      ++p;
    } else if (*p == '%' && p[1] == 'd') {
      put_number(va_arg(ap, int));
      ++p;
    } else {
      one[0] = *p;
      say(one);
    }
  }
  va_end(ap);
  say("\n");
  return 0;
}

// --- lispBM, as far as the package's extension needs it ------------------------------------------------
// Values: symbols (id << 4 | 4), floats from a small ring (index << 4 | 8).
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
constexpr vesc::lbm_uint_t kSymTrue = 1, kSymTerror = 2, kSymEerror = 3, kSymFirst = 16;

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

// --- the twin behind the slots -------------------------------------------------------------------------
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
float gyro_dps() {
  if (g_twin.s.flags & link::kGyroInvalid) return __builtin_nanf("");
  return amlfc::core::to_units(g_twin.gyro, g_twin.s.gyro_counts);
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
vesc::imu_read_fn g_imu = nullptr;
void imu_set_read_callback(vesc::imu_read_fn f) { g_imu = f; }
vesc::app_data_fn g_app = nullptr;
bool set_app_data_handler(vesc::app_data_fn f) {
  g_app = f;
  return true;
}
vesc::LibInfo g_info{}; // the one package's lib_info
void** get_arg(std::uint32_t) { return &g_info.arg; }

// What the package answers as app data: acks and telemetry, in the link's frames.
link::Decoder g_reply_decoder;
std::uint8_t g_last_ack = 0xFF;
link::TelemetryMsg g_last_telemetry{};
bool g_have_telemetry = false;
// Only kept here, and decoded after the package's step (take_replies), so that a step's count is
// the package's work and not the stand-in's.
std::uint8_t g_replies[1024];
std::size_t g_nreplies = 0;
void send_app_data(unsigned char* data, unsigned int len) {
  for (unsigned i = 0; i < len && g_nreplies < sizeof g_replies; ++i) g_replies[g_nreplies++] = data[i];
}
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

// --- the link: link::Station with the package behind it ------------------------------------------------
std::uint16_t g_app_seq = 0;
std::uint8_t g_app_buf[link::kMaxFrame];
template <typename Msg> std::uint8_t deliver(const Msg& m) {
  g_last_ack = 0xFF;
  const std::size_t n = link::encode(m, g_app_seq++, std::span<std::uint8_t>(g_app_buf), Msg::type);
  g_app(g_app_buf, static_cast<unsigned>(n));
  take_replies();
  return g_last_ack;
}
link::AckResult as_result(std::uint8_t r) {
  return r == 0xFF ? link::AckResult::bad_config : static_cast<link::AckResult>(r);
}

// The whole step as the package runs it: the IMU callback, the control thread's step and its
// telemetry frame, up to its next wait; not the stand-in's own decoding of the link's frames.
std::uint32_t g_step_ticks = 0;

struct PackageControl {
  bool configured_ = false;
  link::AckResult configure(const link::ConfigMsg& c) {
    link::SupervisorMsg m{};
    m.p = c.supervisor;
    const link::AckResult rs = as_result(deliver(m));
    if (rs != link::AckResult::ok) return rs;
    const link::AckResult r = as_result(deliver(c));
    if (r == link::AckResult::ok) {
      configured_ = true;
      g_twin.tilt = {c.tilt_lo_deg, c.tilt_hi_deg, c.tilt_bits};
      g_twin.gyro = {c.gyro_lo_dps, c.gyro_hi_dps, c.gyro_bits};
      g_twin.ts_s = c.control_period_s;
    }
    return r;
  }
  link::AckResult lqg_block(const link::LqgBlockMsg& b) {
    const link::AckResult r = as_result(deliver(b));
    if (r == link::AckResult::ok) configured_ = false; // the load took the chain's slot
    return r;
  }
  bool configured() const { return configured_; }
  void step(const link::SampleMsg& in, link::TelemetryMsg& out, bool late) {
    g_twin.s = in;
    deliver(in); // the rider's reference (theta_ref with the pushback offset, its rate, y - y_target)
    float acc[3] = {0, 0, 1}, gyro[3] = {0, gyro_dps() / 57.29577951308232f, 0}, mag[3] = {0, 0, 0};
    g_have_telemetry = false;
    // A late step: control instants were skipped, which the package sees as a long period.
    const std::uint32_t t0 = ticks();
    if (g_imu) g_imu(acc, gyro, mag, late ? 3.0f * g_twin.ts_s : g_twin.ts_s);
    run_thread();
    g_step_ticks = ticks() - t0;
    take_replies();
    const std::uint16_t seq = out.sample_seq;
    if (g_have_telemetry)
      out = g_last_telemetry;
    else
      out.status = static_cast<std::uint8_t>(amlfc::core::Status::bad_parameters);
    out.sample_seq = seq;
  }
  void parameter_fault() { deliver(link::FaultMsg{}); }
};

struct Board {
  void send(std::span<const std::uint8_t> f) { uart_write(f.data(), f.size()); }
  template <typename F> std::uint32_t measure(F&& f) { // interrupts masked: none is counted
    asm volatile("cpsid i" ::: "memory");
    g_step_ticks = 0;
    const std::uint32_t t0 = ticks();
    f();
    const std::uint32_t t1 = ticks();
    asm volatile("cpsie i" ::: "memory");
    // A step: the package's own count of its whole step (sensors to current, PackageControl::step);
    // else the region's (the hello's overhead).
    return g_step_ticks ? g_last_telemetry.step_cycles : t1 - t0;
  }
  void drive(amlfc::core::PwmCommand) {} // the package's mc_set_current is the drive
  std::uint32_t stack_used_bytes() { return thread_stack_used(); }
};

PackageControl g_control;
Board g_board;

} // namespace

extern "C" {

void thread_finished() {
  g_thread.done = true;
  for (;;) yield_to_main();
}

void SysTick_Handler() { g_ms = g_ms + 1; }

void Usart1_Handler() {
  while (reg(kUsart1) & (1u << 5)) { // RXNE; reading DR clears it
    g_rx[g_rx_head % 512] = static_cast<std::uint8_t>(reg(kUsart1 + 4));
    g_rx_head = g_rx_head + 1;
  }
  // As the mps2 image does with its TIMER1: writing a timer's counter moves QEMU's next timer
  // deadline, which wakes its main loop to hand over the next byte at once. Harmless on hardware.
  reg(kTim3 + 0x24) = 0;
}

[[noreturn]] void Fault_Handler() {
  say("amlfc vesc stand-in: fault (HardFault, MemManage, BusFault or UsageFault)\n");
  leave(3);
}

[[noreturn]] void Reset_Handler() {
  reg(0xE000ED88) |= 0xFu << 20; // CPACR: the FPU, before any float instruction
  asm volatile("dsb\n isb" ::: "memory");
  const std::uint32_t* src = &__data_load;
  for (std::uint32_t* d = &__data_start; d < &__data_end;) *d++ = *src++;
  for (std::uint32_t* d = &__bss_start; d < &__bss_end;) *d++ = 0;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  leave(main());
}

} // extern "C"

// ctx_switch(save, next): the callee-saved core and FPU registers on the old stack, its sp to
// *save, then the other side's. r3 pads the frame to 8 bytes. thread_entry starts a new thread.
asm(R"(
  .text
  .syntax unified
  .thumb
  .global ctx_switch
  .type ctx_switch, %function
  .thumb_func
ctx_switch:
  push {r3-r11, lr}
  vpush {s16-s31}
  str sp, [r0]
  mov sp, r1
  vpop {s16-s31}
  pop {r3-r11, pc}
  .size ctx_switch, .-ctx_switch
  .global thread_entry
  .type thread_entry, %function
  .thumb_func
thread_entry:
  mov r0, r5
  blx r4
  bl thread_finished
  .size thread_entry, .-thread_entry
)");

namespace {
using Handler = void (*)();
struct Vectors {
  Handler system[16];
  Handler irq[38]; // up to USART1's, IRQ 37
};
} // namespace
__attribute__((section(".vectors"), used)) const Vectors g_vectors = {
    {
        reinterpret_cast<Handler>(&__stack_end),
        Reset_Handler,
        Fault_Handler,
        Fault_Handler,
        Fault_Handler,
        Fault_Handler,
        Fault_Handler,
        nullptr,
        nullptr,
        nullptr,
        nullptr,
        Fault_Handler,
        Fault_Handler,
        nullptr,
        Fault_Handler,
        SysTick_Handler,
    },
    {Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler, Fault_Handler,
     Fault_Handler, Fault_Handler, Usart1_Handler}};

#ifdef AMLFC_STANDIN_LISP_TEST
// The lisp extension as a lisp console would call it, each answer printed (tests/vesc/checks.cmake
// compares them with tests/vesc/lisp_expected.txt).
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
#endif

int main() {
  g_heap = reinterpret_cast<std::uint8_t*>(&__heap_start);
  uart_init();
  reg(kTim2 + 0x28) = 0;           // PSC
  reg(kTim2 + 0x2C) = 0xFFFFFFFFu; // ARR
  reg(kTim2) = 1;                  // CEN
  reg(kTim3 + 0x2C) = 0xFFFFu;     // ARR: nonzero, or QEMU's model sets no deadline
  reg(0xE000E014) = 168000 - 1;    // SysTick: 1 ms of the 168 MHz core clock
  reg(0xE000E018) = 0;
  reg(0xE000E010) = 7;
  fill_table();
  // Start the package as the firmware does: lib_info in RAM, init at base + 4 in Thumb state.
  vesc::LibInfo& info = g_info;
  info.base_addr = reinterpret_cast<std::uint32_t>(__package_start);
  using Init = bool (*)(vesc::LibInfo*);
  const Init init = reinterpret_cast<Init>(info.base_addr + 4u + 1u);
  if (!init(&info)) {
    say("amlfc vesc stand-in: the package refused to start\n");
    return 5;
  }
  if (!info.stop_fun || !info.arg) {
    say("amlfc vesc stand-in: the package's init set no stop_fun or arg\n");
    return 6;
  }
#ifdef AMLFC_STANDIN_LISP_TEST
  return lisp_test();
#endif
  link::Station<PackageControl, Board> station(g_control, g_board);
  link::HelloMsg hello{};
  hello.cycle_hz = 1000000000u; // TIM2 counts QEMU's nanoseconds
  hello.cycle_overhead = g_board.measure([] {});
  hello.stack_bytes = static_cast<std::uint32_t>(g_thread.words * 4);
  station.hello(hello);
  for (;;) {
    std::uint8_t b;
    while (uart_read(b)) station.receive(b, g_ms);
    if (station.stop_requested()) break;
    station.poll(g_ms);
    asm volatile("cpsid i" ::: "memory"); // sleep only if no byte came in meanwhile
    if (g_rx_tail == g_rx_head) asm volatile("wfi");
    asm volatile("cpsie i" ::: "memory");
  }
  info.stop_fun(info.arg);
  return g_thread.done ? 0 : 7;
}
