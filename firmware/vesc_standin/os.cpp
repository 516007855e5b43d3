// SPDX-License-Identifier: Apache-2.0
// The firmware's services behind the package's OS slots: a bump heap (the runs end with the
// image), the one control thread the package spawns, run cooperatively from the main loop by
// ctx_switch, its semaphores, and printf as far as the package uses it.
#include <cstdarg>
#include <cstring>
#include <new>

#include "standin.hpp"

namespace amlfc::standin {

namespace {
constexpr std::uint32_t kPaint = 0xA5A5A5A5u;
std::uint8_t* g_heap = nullptr;
std::uint32_t* g_main_sp = nullptr;
bool g_in_thread = false;
void yield_to_main() { ctx_switch(&g_thread.sp, g_main_sp); }
struct Sem {
  std::uint32_t count = 0;
};
} // namespace

Thread g_thread;

void heap_init() { g_heap = reinterpret_cast<std::uint8_t*>(&__heap_start); }
void* os_malloc(std::size_t n) {
  n = (n + 7u) & ~std::size_t{7};
  if (g_heap + n > reinterpret_cast<std::uint8_t*>(&__heap_end)) return nullptr;
  void* p = g_heap;
  g_heap += n;
  std::memset(p, 0, n);
  return p;
}
void os_free(void*) {} // the stand-in's runs end with the image

void run_thread() { // until it waits again
  if (!g_thread.sp || g_thread.done) return;
  g_in_thread = true;
  ctx_switch(&g_main_sp, g_thread.sp);
  g_in_thread = false;
}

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

} // namespace amlfc::standin

extern "C" void thread_finished() {
  using amlfc::standin::g_thread;
  g_thread.done = true;
  for (;;) amlfc::standin::yield_to_main();
}
