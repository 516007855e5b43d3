/// ns per evaluation of the default FIS by core::evaluate, on both paths, in double and float.

#include "amlfc/core/fuzzy_system.hpp"
#include "inputs.hpp"

#include <benchmark/benchmark.h>

namespace amlfc::bench {
namespace {

template <typename T, core::Path P> void BM_evaluate(benchmark::State& state) {
  auto sys = core::default_system<T>();
  // The system is data in memory, as on the target, not constants the compiler may fold into
  // the code (1 / width, the means): let its address escape so every memory clobber reloads it.
  auto* sys_ptr = &sys;
  benchmark::DoNotOptimize(sys_ptr);
  const auto& in = inputs<T>();
  std::size_t k = 0;
  for (auto _ : state) {
    auto inf = core::evaluate(*sys_ptr, in.e_deg[k], in.de_dps[k], P);
    benchmark::DoNotOptimize(inf); // the whole Inference (u and phi) is stored, as a caller gets it
    k = next_index(k);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_evaluate<double, core::Path::full_grid>)->Name("BM_evaluate_full_grid<double>");
BENCHMARK(BM_evaluate<float, core::Path::full_grid>)->Name("BM_evaluate_full_grid<float>");
BENCHMARK(BM_evaluate<double, core::Path::active_cell>)->Name("BM_evaluate_active_cell<double>");
BENCHMARK(BM_evaluate<float, core::Path::active_cell>)->Name("BM_evaluate_active_cell<float>");

} // namespace
} // namespace amlfc::bench
