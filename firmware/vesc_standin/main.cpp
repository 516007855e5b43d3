// SPDX-License-Identifier: Apache-2.0
// The VESC firmware's stand-in on QEMU's netduinoplus2 (STM32F405): the firmware itself does not
// boot in QEMU (it waits on the clock controller), so this image does what it does for a package
// (docs/FIRMWARE.md, "The VESC package"): fills the function table, starts the package placed in
// flash by calling base + 4 | 1 with a lib_info*, and backs the slots with the host twin over the
// PIL link on USART1 (pitch, gyro, footpads, speed, duty, voltage, temperature in; the current out).
// The package is configured with the link's own frames as app data, and answers with telemetry.
#include "amlfc/link/target.hpp"
#include "standin.hpp"

namespace link = amlfc::link;
namespace vesc = amlfc::vesc;
using namespace amlfc::standin;

namespace {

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
      twin_configure(c);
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
    twin_set_sample(in);
    deliver(in); // the rider's reference (theta_ref with the pushback offset, its rate, y - y_target)
    float acc[3] = {0, 0, 1}, gyro[3] = {0, gyro_dps() / 57.29577951308232f, 0}, mag[3] = {0, 0, 0};
    g_have_telemetry = false;
    // A late step: control instants were skipped, which the package sees as a long period.
    const std::uint32_t t0 = ticks();
    if (g_imu) g_imu(acc, gyro, mag, late ? 3.0f * twin_ts_s() : twin_ts_s());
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

int main() {
  heap_init();
  board_init();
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
