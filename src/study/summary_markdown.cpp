// SPDX-License-Identifier: GPL-3.0-or-later
// The study's Markdown summary. Counts only: nothing here depends on timings or memory.
#include <cstdio>

#include "study/study.h"

namespace hatch3d::study {
namespace {

std::string per_thousand(std::size_t failures, std::size_t total) {
  if (total == 0) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 1000.0 * double(failures) / double(total));
  return buf;
}

std::string escaped(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

template <std::size_t N>
std::string table(const char* first, const std::array<std::array<std::size_t, kResultCount>, N>& counts,
                  const std::function<std::string(std::size_t)>& name) {
  std::string t = std::string("| ") + first;
  for (std::size_t r = 0; r < kResultCount; ++r) t += std::string(" | ") + to_string(static_cast<Result>(r));
  t += " | cases | failures per 1000 |\n|---";
  for (std::size_t r = 0; r < kResultCount + 2; ++r) t += "|---:";
  t += "|\n";
  std::array<std::size_t, kResultCount> total{};
  for (std::size_t i = 0; i < N; ++i) {
    std::size_t cases = 0;
    for (const auto c : counts[i]) cases += c;
    if (cases == 0) continue;
    t += "| " + name(i);
    for (std::size_t r = 0; r < kResultCount; ++r) t += " | " + std::to_string(counts[i][r]), total[r] += counts[i][r];
    t += " | " + std::to_string(cases) + " | " + per_thousand(cases - counts[i][0], cases) + " |\n";
  }
  std::size_t cases = 0;
  for (const auto c : total) cases += c;
  t += "| **all**";
  for (std::size_t r = 0; r < kResultCount; ++r) t += " | " + std::to_string(total[r]);
  t += " | " + std::to_string(cases) + " | " + per_thousand(cases - total[0], cases) + " |\n";
  return t;
}

}  // namespace

std::string summary_markdown(const std::vector<CaseResult>& results, const std::string& title) {
  std::array<std::array<std::size_t, kResultCount>, kPerturbationCount> by_perturbation{};
  std::array<std::array<std::size_t, kResultCount>, kStageCount + 1> by_stage{};  // last: no stage
  for (const auto& r : results) {
    ++by_perturbation[static_cast<std::size_t>(r.c.perturbation)][static_cast<std::size_t>(r.result)];
    ++by_stage[r.stage ? static_cast<std::size_t>(*r.stage) : kStageCount][static_cast<std::size_t>(r.result)];
  }
  std::string md = "# " + title + "\n\n" + std::to_string(results.size()) +
                   " cases. A failure is any result but ok; a diagnostic is a clean error (exit code 2) on input "
                   "the pipeline refuses.\n\n## By perturbation\n\n";
  md += table("perturbation", by_perturbation, [](std::size_t i) { return std::string(to_string(static_cast<Perturbation>(i))); });
  md += "\n## By stage (where the result was decided; ok: the last stage run)\n\n";
  md += table("stage", by_stage, [](std::size_t i) {
    return i < kStageCount ? std::string(to_string(static_cast<Stage>(i))) : std::string("(none)");
  });
  md += "\n## Failures other than diagnostics\n\n";
  std::size_t listed = 0;
  for (const auto& r : results) {
    if (r.result == Result::ok || r.result == Result::diagnostic) continue;
    if (listed == 0) md += "| mesh | perturbation | trial | result | stage | invariant | message |\n|---|---|---:|---|---|---|---|\n";
    md += "| " + escaped(r.c.mesh) + " | " + to_string(r.c.perturbation) + " | " + std::to_string(r.c.trial) + " | " +
          to_string(r.result) + " | " + (r.stage ? to_string(*r.stage) : "") + " | " + escaped(r.invariant) + " | " +
          escaped(r.message) + " |\n";
    ++listed;
  }
  if (listed == 0) md += "None.\n";
  return md;
}

}  // namespace hatch3d::study
