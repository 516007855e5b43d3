#pragma once
/// The scenarios shipped in scenarios/*.toml, compiled into the binary (cmake/embed_scenarios.cmake).

#include <span>

namespace amlfc::sim {

struct BuiltinScenario {
  const char* name; // file name without .toml
  const char* toml; // its text
};

std::span<const BuiltinScenario> builtin_scenarios();

} // namespace amlfc::sim
