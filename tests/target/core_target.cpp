// Instantiates the float controllers with the Cortex-M4F flags (see tests/CMakeLists.txt): the
// core must compile freestanding, without exceptions, RTTI or double promotion.
#include "amlfc/core/amlfc.hpp"

using namespace amlfc::core;

namespace {
const AmlfcParams<float> kAmlfc = default_amlfc_params<float>();
const FuzzyParams<float> kFuzzy = default_fuzzy_params<float>();
AmlfcState<float> g_state = initial_state(kAmlfc);
FuzzyState g_fuzzy;
} // namespace

extern "C" float amlfc_step(float e_deg, float de_dps) { return step(kAmlfc, g_state, e_deg, de_dps).u; }
extern "C" float fuzzy_step(float e_deg, float de_dps) { return step(kFuzzy, g_fuzzy, e_deg, de_dps).u; }
extern "C" float literal_step(float e_deg, float de_dps) {
  static AmlfcParams<float> p = [] {
    auto q = default_amlfc_params<float>();
    q.paper_literal = true;
    return q;
  }();
  return step(p, g_state, e_deg, de_dps).u;
}
