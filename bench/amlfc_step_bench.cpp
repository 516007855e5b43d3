/// ns per complete AMLFC step (inference, gradient, rates, update, projection), in double and
/// float, in the default mode and the paper_literal mode. See amlfc_workload.hpp for the workload.

#include "amlfc_workload.hpp"

#include <benchmark/benchmark.h>

namespace amlfc::bench {
namespace {

enum class Mode { full_grid, paper_literal, active_cell, telemetry };

/// `telemetry` is the full-grid step with the telemetry filled in, as the simulator and the
/// reports run it; the other modes pass no telemetry.
template <typename T, Mode M> void BM_amlfc_step(benchmark::State& state) {
  auto params = amlfc_bench_params<T>(M == Mode::paper_literal);
  if (M == Mode::active_cell) params.path = core::Path::active_cell; // adapt Algorithm 3's U
  auto st = core::initial_state(params);
  core::AmlfcTelemetry<T, 5, 5> tel{};
  // Parameters and state live in memory, as on the target (see inference_bench.cpp).
  auto* params_ptr = &params;
  auto* st_ptr = &st;
  benchmark::DoNotOptimize(params_ptr);
  benchmark::DoNotOptimize(st_ptr);
  const auto& in = inputs<T>();
  std::size_t k = 0;
  for (auto _ : state) {
    if constexpr (M == Mode::telemetry) {
      auto out = core::step(*params_ptr, *st_ptr, in.e_deg[k], in.de_dps[k], &tel);
      benchmark::DoNotOptimize(out);
      benchmark::DoNotOptimize(tel);
    } else {
      auto out = core::step(*params_ptr, *st_ptr, in.e_deg[k], in.de_dps[k]); // no telemetry
      benchmark::DoNotOptimize(out);
    }
    k = next_index(k);
    if (k % kResetSteps == 0) *st_ptr = core::initial_state(*params_ptr); // 1 step in 256
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

BENCHMARK(BM_amlfc_step<double, Mode::full_grid>)->Name("BM_amlfc_step<double>");
BENCHMARK(BM_amlfc_step<float, Mode::full_grid>)->Name("BM_amlfc_step<float>");
BENCHMARK(BM_amlfc_step<double, Mode::paper_literal>)->Name("BM_amlfc_step_paper_literal<double>");
BENCHMARK(BM_amlfc_step<float, Mode::paper_literal>)->Name("BM_amlfc_step_paper_literal<float>");
BENCHMARK(BM_amlfc_step<double, Mode::active_cell>)->Name("BM_amlfc_step_active_cell<double>");
BENCHMARK(BM_amlfc_step<float, Mode::active_cell>)->Name("BM_amlfc_step_active_cell<float>");
BENCHMARK(BM_amlfc_step<double, Mode::telemetry>)->Name("BM_amlfc_step_telemetry<double>");

} // namespace
} // namespace amlfc::bench
