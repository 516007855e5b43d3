// SPDX-License-Identifier: Apache-2.0
#pragma once
// The VESC firmware's stand-in on QEMU's netduinoplus2 (STM32F405), shared between its parts
// (docs/FIRMWARE.md, "The loader stand-in"):
//   board.cpp  the chip: semihosting, USART1, the timers, the vectors, reset, the context switch
//   os.cpp     the firmware's services: heap, one thread, semaphores, printf
//   lisp.cpp   lispBM, as far as the package's extension needs it (and the lisp test)
//   slots.cpp  the twin behind the motor, IMU and IO slots, app data, the function table
//   main.cpp   link::Station over USART1 with the package behind it
#include <cstddef>
#include <cstdint>

#include "amlfc/link/protocol.hpp"
#include "amlfc_vesc/vesc_if.hpp"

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
void thread_finished();
}

namespace amlfc::standin {

// --- board.cpp: QEMU's STM32F405 -----------------------------------------------------------------------
template <typename T = std::uint32_t> volatile T& reg(std::uint32_t a) {
  return *reinterpret_cast<volatile T*>(a);
}
constexpr std::uint32_t kUsart1 = 0x40011000;              // QEMU's first -serial: SR 0, DR 4, BRR 8, CR1 0xC
constexpr std::uint32_t kTim2 = 0x40000000;                // 32-bit, counts QEMU's 1 GHz timer clock
constexpr std::uint32_t kTim3 = 0x40000400;                // only written, to wake QEMU (Usart1_Handler)
inline std::uint32_t ticks() { return reg(kTim2 + 0x24); } // CNT: ns of QEMU's virtual clock
extern volatile std::uint32_t g_ms;
extern volatile std::uint32_t g_rx_head, g_rx_tail;

void say(const char* s); // to QEMU's stderr
[[noreturn]] void leave(int code);
void put_number(std::int32_t v);
void board_init(); // USART1 and its interrupt, TIM2 free-running, SysTick at 1 ms
bool uart_read(std::uint8_t& b);
void uart_write(const std::uint8_t* p, std::size_t n);

// --- os.cpp: the firmware's services -------------------------------------------------------------------
struct Thread {
  std::uint32_t* sp = nullptr;
  std::uint32_t* stack = nullptr;
  std::size_t words = 0;
  bool terminate = false, done = false;
};
extern Thread g_thread;
void heap_init();
void* os_malloc(std::size_t n);
void os_free(void*);
vesc::handle_t os_spawn(vesc::thread_fn fun, std::size_t bytes, const char*, void* arg);
bool os_should_terminate();
void os_request_terminate(vesc::handle_t);
vesc::handle_t os_sem_create();
void os_sem_wait(vesc::handle_t h);
void os_sem_signal(vesc::handle_t h);
int os_printf(const char* fmt, ...);
void run_thread(); // until it waits again
std::uint32_t thread_stack_used();

// --- lisp.cpp: lispBM -----------------------------------------------------------------------------------
bool lbm_add_extension(char* name, vesc::extension_fn fn);
int lbm_set_error_reason(char* s);
int lbm_add_symbol_const(const char* name, vesc::lbm_uint_t* id);
vesc::lbm_value_t lbm_enc_sym(vesc::lbm_uint_t s);
vesc::lbm_value_t lbm_enc_float(float f);
vesc::lbm_value_t lbm_enc_i(vesc::lbm_int_t i);
float lbm_dec_as_float(vesc::lbm_value_t v);
vesc::lbm_uint_t lbm_dec_sym(vesc::lbm_value_t v);
bool lbm_is_number(vesc::lbm_value_t v);
bool lbm_is_symbol(vesc::lbm_value_t v);
constexpr vesc::lbm_uint_t kSymTrue = 1, kSymTerror = 2, kSymEerror = 3, kSymFirst = 16;
int lisp_test(); // the extension called as a lisp console would, each answer printed

// --- slots.cpp: the twin behind the slots, app data, the table ----------------------------------------
void fill_table();
extern vesc::LibInfo g_info; // the one package's lib_info
extern vesc::imu_read_fn g_imu;
extern vesc::app_data_fn g_app;
float gyro_dps();
// The twin's readings for the next step, and the converters and period they are in.
void twin_set_sample(const link::SampleMsg& s);
void twin_configure(const link::ConfigMsg& c);
float twin_ts_s();
// What the package answered as app data since the last take_replies(): the last ack (0xFF: none)
// and telemetry frame.
void take_replies();
extern std::uint8_t g_last_ack;
extern link::TelemetryMsg g_last_telemetry;
extern bool g_have_telemetry;

} // namespace amlfc::standin
