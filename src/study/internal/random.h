// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/study: a portable deterministic generator (std's distributions are not
// specified bit for bit, so the draws are made here).
#pragma once
#include <cstdint>
#include <random>

namespace hatch3d::study::detail {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  std::uint64_t bits() { return engine_(); }
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // [0, n) without modulo bias worth caring about for n << 2^64.
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : engine_() % n; }
  bool coin() { return (engine_() >> 63) != 0; }

 private:
  std::mt19937_64 engine_;  // its sequence is fixed by the standard
};

}  // namespace hatch3d::study::detail
