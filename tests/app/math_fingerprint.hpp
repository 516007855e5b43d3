#pragma once
// A fingerprint of how this process's C math library rounds: the bits of every libm function the
// twin calls, at 4,096 arguments each, hashed. glibc picks its code for exp, log, sin, cos, pow
// and others by CPU (one version for a CPU with FMA, another without), and a 20 s closed-loop
// run that crosses a threshold turns one last-bit difference into a visibly different result.
// The golden files of tests/data/golden/ hold the bytes of one such library; this says whether
// the machine running the tests has the same one (docs/SIMULATOR.md, reproducibility).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace amlfc::test {

inline std::uint64_t math_fingerprint() {
  std::uint64_t h = 14695981039346656037ull; // FNV-1a, 64 bits, a value at a time
  auto mix = [&h](auto v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof v);
    h = (h ^ bits) * 1099511628211ull;
  };
  volatile double scale = 60; // not a constant: the compiler must not fold the calls
  for (int k = 0; k < 4096; ++k) {
    // The golden-ratio sequence spreads the arguments and their mantissas over [-30, 30).
    const double f = static_cast<double>(k) * 0.6180339887498949;
    const double x = (f - std::floor(f)) * scale - 30, ax = std::fabs(x) + 1e-3;
    mix(std::exp(x));
    mix(std::expm1(x / 8));
    mix(std::log(ax));
    mix(std::log10(ax));
    mix(std::pow(ax, 1.7));
    mix(std::sin(x)); // GCC makes the pair one sincos call, as in the plant
    mix(std::cos(x));
    mix(std::tan(x / 20));
    mix(std::atan(x));
    mix(std::atan2(x, 1.3));
    mix(std::asin(x / 30.5));
    mix(std::hypot(x, 2.1));
    mix(std::tanh(x / 4));
    const float xf = static_cast<float>(x);
    mix(std::exp(xf));
    mix(std::sin(xf));
    mix(std::cos(xf));
    mix(std::log(static_cast<float>(ax)));
  }
  return h;
}

inline std::string to_hex(std::uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

} // namespace amlfc::test
