// SPDX-License-Identifier: Apache-2.0
// The stand-in's chip, QEMU's STM32F405 (netduinoplus2): semihosting for text and the exit code,
// USART1 by interrupt, TIM2 as the clock, SysTick's milliseconds, the vectors, reset, and the
// context switch between the main loop and the package's thread.
#include "standin.hpp"

namespace amlfc::standin {

volatile std::uint32_t g_ms = 0;

namespace {
void semihost(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}
} // namespace

void say(const char* s) { semihost(0x04, s); } // SYS_WRITE0, to QEMU's stderr
[[noreturn]] void leave(int code) {
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(code)}; // ADP_Stopped_ApplicationExit
  semihost(0x20, block);                                                       // SYS_EXIT_EXTENDED
  for (;;) {
  }
}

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

// Received bytes: the RX interrupt fills a ring, the main loop drains it and sleeps in WFI
// between frames. A busy poll would run QEMU's virtual clock (-icount) while the host computes,
// and the link watchdog would see 100 ms pass between two samples.
volatile std::uint8_t g_rx[512];
volatile std::uint32_t g_rx_head = 0, g_rx_tail = 0;

void board_init() {
  reg(kUsart1 + 0x0C) = (1u << 13) | (1u << 5) | (1u << 3) | (1u << 2); // UE, RXNEIE, TE, RE
  reg(0xE000E104) = 1u << (37 - 32);                                    // NVIC: USART1 is IRQ 37
  reg(kTim2 + 0x28) = 0;                                                // PSC
  reg(kTim2 + 0x2C) = 0xFFFFFFFFu;                                      // ARR
  reg(kTim2) = 1;                                                       // CEN
  reg(kTim3 + 0x2C) = 0xFFFFu;  // ARR: nonzero, or QEMU's model sets no deadline
  reg(0xE000E014) = 168000 - 1; // SysTick: 1 ms of the 168 MHz core clock
  reg(0xE000E018) = 0;
  reg(0xE000E010) = 7;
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

} // namespace amlfc::standin

using namespace amlfc::standin;

extern "C" {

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
