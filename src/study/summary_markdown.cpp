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

// Results neither ok nor a diagnostic: what a robust pipeline never gives.
bool broken_result(Result r) { return r != Result::ok && r != Result::diagnostic; }

// Exact versus double side by side, per perturbation and per stage where the result was decided.
std::string arithmetic_comparison(const std::vector<CaseResult>& results) {
  struct Tally {
    std::array<std::size_t, 2> cases{}, failures{}, broken{};
  };
  std::array<Tally, kPerturbationCount + 1> by_perturbation{};  // last: all
  std::array<std::array<std::size_t, 2>, kStageCount> broken_by_stage{};
  for (const auto& r : results) {
    const std::size_t a = static_cast<std::size_t>(r.c.arithmetic);
    for (Tally* t : {&by_perturbation[static_cast<std::size_t>(r.c.perturbation)], &by_perturbation[kPerturbationCount]}) {
      ++t->cases[a];
      t->failures[a] += r.result != Result::ok;
      t->broken[a] += broken_result(r.result);
    }
    if (broken_result(r.result) && r.stage) ++broken_by_stage[static_cast<std::size_t>(*r.stage)][a];
  }
  std::string md =
      "\n## Exact versus double\n\nThe same meshes, perturbations and seeds with each arithmetic. *Broken* counts "
      "invariant-broken, crash, timeout and out-of-memory results (diagnostics are inputs refused with a clean "
      "error); per 1000 cases of that arithmetic.\n\n| perturbation | cases exact | cases double | broken per 1000 "
      "exact | broken per 1000 double | failures per 1000 exact | failures per 1000 double |\n|---|---:|---:|---:|---:|"
      "---:|---:|\n";
  for (std::size_t i = 0; i <= kPerturbationCount; ++i) {
    const Tally& t = by_perturbation[i];
    if (t.cases[0] + t.cases[1] == 0) continue;
    md += "| " + (i < kPerturbationCount ? std::string(to_string(static_cast<Perturbation>(i))) : std::string("**all**"));
    md += " | " + std::to_string(t.cases[0]) + " | " + std::to_string(t.cases[1]);
    md += " | " + per_thousand(t.broken[0], t.cases[0]) + " | " + per_thousand(t.broken[1], t.cases[1]);
    md += " | " + per_thousand(t.failures[0], t.cases[0]) + " | " + per_thousand(t.failures[1], t.cases[1]) + " |\n";
  }
  md += "\nBroken results by the stage that gave them:\n\n| stage | exact | double |\n|---|---:|---:|\n";
  for (std::size_t s = 0; s < kStageCount; ++s) {
    md += std::string("| ") + to_string(static_cast<Stage>(s)) + " | " + std::to_string(broken_by_stage[s][0]) + " | " +
          std::to_string(broken_by_stage[s][1]) + " |\n";
  }
  return md;
}

}  // namespace

std::string summary_markdown(const std::vector<CaseResult>& results, const std::string& title) {
  std::array<std::vector<CaseResult>, 2> by_arithmetic;
  for (const auto& r : results) by_arithmetic[static_cast<std::size_t>(r.c.arithmetic)].push_back(r);
  const bool both = !by_arithmetic[0].empty() && !by_arithmetic[1].empty();
  std::string md = "# " + title + "\n\n" + std::to_string(results.size()) +
                   " cases. A failure is any result but ok; a diagnostic is a clean error (exit code 2) on input "
                   "the pipeline refuses.\n";
  for (std::size_t a = 0; a < 2; ++a) {
    const auto& part = by_arithmetic[a];
    if (part.empty()) continue;
    const std::string suffix = both || a == 1 ? std::string(" (") + to_string(static_cast<Arithmetic>(a)) + " arithmetic)" : "";
    std::array<std::array<std::size_t, kResultCount>, kPerturbationCount> by_perturbation{};
    std::array<std::array<std::size_t, kResultCount>, kStageCount + 1> by_stage{};  // last: no stage
    for (const auto& r : part) {
      ++by_perturbation[static_cast<std::size_t>(r.c.perturbation)][static_cast<std::size_t>(r.result)];
      ++by_stage[r.stage ? static_cast<std::size_t>(*r.stage) : kStageCount][static_cast<std::size_t>(r.result)];
    }
    md += "\n## By perturbation" + suffix + "\n\n";
    md += table("perturbation", by_perturbation, [](std::size_t i) { return std::string(to_string(static_cast<Perturbation>(i))); });
    md += "\n## By stage" + suffix + " (where the result was decided; ok: the last stage run)\n\n";
    md += table("stage", by_stage, [](std::size_t i) {
      return i < kStageCount ? std::string(to_string(static_cast<Stage>(i))) : std::string("(none)");
    });
  }
  if (both) md += arithmetic_comparison(results);
  md += "\n## Failures other than diagnostics\n\n";
  std::size_t listed = 0;
  for (const auto& r : results) {
    if (!broken_result(r.result)) continue;
    if (listed == 0)
      md += "| mesh | perturbation | trial | arithmetic | result | stage | invariant | message |\n"
            "|---|---|---:|---|---|---|---|---|\n";
    md += "| " + escaped(r.c.mesh) + " | " + to_string(r.c.perturbation) + " | " + std::to_string(r.c.trial) + " | " +
          to_string(r.c.arithmetic) + " | " + to_string(r.result) + " | " + (r.stage ? to_string(*r.stage) : "") +
          " | " + escaped(r.invariant) + " | " + escaped(r.message) + " |\n";
    ++listed;
  }
  if (listed == 0) md += "None.\n";
  return md;
}

}  // namespace hatch3d::study
