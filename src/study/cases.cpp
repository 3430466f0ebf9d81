// SPDX-License-Identifier: GPL-3.0-or-later
// The case list: meshes x perturbations x trials, each case with its own seed; shards.
#include <algorithm>
#include <tuple>

#include "study/study.h"

namespace hatch3d::study {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

}  // namespace

std::uint64_t case_seed(std::uint64_t study_seed, const std::string& mesh, Perturbation p, int trial) {
  const std::string key = mesh + "\n" + to_string(p) + "\n" + std::to_string(trial);
  // Kept below 2^53 so that it survives any tool that reads the CSV's numbers as doubles.
  return splitmix64(splitmix64(study_seed) ^ fnv1a(key)) >> 11;
}

bool case_less(const Case& a, const Case& b) {
  return std::tie(a.mesh, a.perturbation, a.trial, a.arithmetic) < std::tie(b.mesh, b.perturbation, b.trial, b.arithmetic);
}

std::vector<Case> make_cases(const std::vector<std::string>& meshes, const std::vector<Perturbation>& perturbations,
                             int trials, std::uint64_t seed, const std::vector<Arithmetic>& arithmetics) {
  std::vector<Case> cases;
  for (const auto& m : meshes)
    for (const Perturbation p : perturbations)
      for (int t = 0; t < trials; ++t)
        for (const Arithmetic a : arithmetics) cases.push_back({m, p, t, case_seed(seed, m, p, t), a});
  std::sort(cases.begin(), cases.end(), case_less);
  cases.erase(std::unique(cases.begin(), cases.end(),
                          [](const Case& a, const Case& b) { return !case_less(a, b) && !case_less(b, a); }),
              cases.end());
  return cases;
}

std::vector<Case> shard(const std::vector<Case>& sorted_cases, std::size_t index, std::size_t count) {
  std::vector<Case> out;
  for (std::size_t k = 0; k < sorted_cases.size(); ++k)
    if (k % count == index - 1) out.push_back(sorted_cases[k]);
  return out;
}

}  // namespace hatch3d::study
