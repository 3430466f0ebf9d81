// SPDX-License-Identifier: GPL-3.0-or-later
// Wall time per stage of a command, for --timings and the report's runtime_s.
#pragma once
#include <chrono>
#include <string>
#include <utility>
#include <vector>

namespace hatch3d::cli {

class StageClock {
 public:
  // Ends the stage that ran since the last lap (or since construction) and names it.
  void lap(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    laps_.emplace_back(stage, std::chrono::duration<double>(now - last_).count());
    last_ = now;
  }
  const std::vector<std::pair<std::string, double>>& laps() const { return laps_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> laps_;
};

}  // namespace hatch3d::cli
