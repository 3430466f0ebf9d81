// SPDX-License-Identifier: GPL-3.0-or-later
// Names of perturbations, stages and results, both ways.
#include <string>

#include "core/error.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

constexpr const char* kPerturbations[] = {"none", "rotate", "jitter", "snap-to-planes", "scale", "duplicate-faces",
                                          "flip-some-faces"};
constexpr const char* kStages[] = {"load", "slice", "hatch", "toolpath", "gcode"};
constexpr const char* kResults[] = {"ok", "diagnostic", "invariant-broken", "crash", "timeout", "out-of-memory"};

template <std::size_t N>
std::string choices(const char* const (&names)[N]) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + std::string(names[i]);
  return s;
}

template <std::size_t N>
std::size_t find(const char* const (&names)[N], const std::string& name, const std::string& option, const char* what) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) return i;
  throw InputError(option, "unknown " + std::string(what) + " '" + name + "' (expected " + choices(names) + ")");
}

}  // namespace

const char* to_string(Perturbation p) { return kPerturbations[static_cast<std::size_t>(p)]; }
const char* to_string(Stage s) { return kStages[static_cast<std::size_t>(s)]; }
const char* to_string(Result r) { return kResults[static_cast<std::size_t>(r)]; }

Perturbation parse_perturbation(const std::string& name, const std::string& option) {
  return static_cast<Perturbation>(find(kPerturbations, name, option, "perturbation"));
}
Stage parse_stage(const std::string& name, const std::string& option) {
  return static_cast<Stage>(find(kStages, name, option, "stage"));
}
Result parse_result(const std::string& name, const std::string& option) {
  return static_cast<Result>(find(kResults, name, option, "result"));
}

}  // namespace hatch3d::study
