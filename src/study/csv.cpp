// SPDX-License-Identifier: GPL-3.0-or-later
// The study's CSV (RFC 4180 quoting), its reader and the merge of shards.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

std::string quoted(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string seconds(double s) {
  if (s < 0) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", s);
  return buf;
}

// Splits one CSV record starting at `pos`; advances pos past its line end.
std::vector<std::string> record(const std::string& text, std::size_t& pos) {
  std::vector<std::string> fields(1);
  bool in_quotes = false;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (in_quotes) {
      if (c == '"' && pos + 1 < text.size() && text[pos + 1] == '"') fields.back() += '"', ++pos;
      else if (c == '"') in_quotes = false;
      else fields.back() += c;
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      ++pos;
      break;
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  return fields;
}

constexpr std::size_t kColumns = 9 + kStageCount + 1;

}  // namespace

std::string csv_header() {
  std::string h = "mesh,perturbation,trial,arithmetic,seed,result,stage,invariant,message";
  for (std::size_t s = 0; s < kStageCount; ++s) h += "," + std::string(to_string(static_cast<Stage>(s))) + "_s";
  return h + ",peak_rss_mb";
}

std::string to_csv(const std::vector<CaseResult>& results) {
  std::string out = csv_header() + "\n";
  for (const auto& r : results) {
    out += quoted(r.c.mesh) + "," + to_string(r.c.perturbation) + "," + std::to_string(r.c.trial) + "," +
           to_string(r.c.arithmetic) + "," + std::to_string(r.c.seed) + "," + to_string(r.result) + "," + (r.stage ? to_string(*r.stage) : "") + "," +
           quoted(r.invariant) + "," + quoted(r.message);
    for (const double s : r.stage_s) out += "," + seconds(s);
    char mb[32];
    std::snprintf(mb, sizeof mb, "%.1f", r.peak_rss_mb);
    out += std::string(",") + mb + "\n";
  }
  return out;
}

std::vector<CaseResult> read_csv(const std::string& text, const std::string& path) {
  std::size_t pos = 0;
  const auto header = record(text, pos);
  std::string joined;
  for (std::size_t i = 0; i < header.size(); ++i) joined += (i ? "," : "") + header[i];
  if (joined != csv_header()) throw InputError(path, "not a study CSV (its header differs from hatch3d study's)");
  std::vector<CaseResult> out;
  std::size_t line = 1;
  while (pos < text.size()) {
    ++line;
    const auto f = record(text, pos);
    if (f.size() == 1 && f[0].empty()) continue;
    const std::string where = "line " + std::to_string(line);
    if (f.size() != kColumns) throw InputError(path, where + ": " + std::to_string(f.size()) + " fields, not " + std::to_string(kColumns));
    CaseResult r;
    try {
      r.c.mesh = f[0];
      r.c.perturbation = parse_perturbation(f[1], where);
      r.c.trial = std::stoi(f[2]);
      r.c.arithmetic = parse_arithmetic(f[3], where);
      r.c.seed = std::stoull(f[4]);
      r.result = parse_result(f[5], where);
      if (!f[6].empty()) r.stage = parse_stage(f[6], where);
      r.invariant = f[7];
      r.message = f[8];
      for (std::size_t s = 0; s < kStageCount; ++s) r.stage_s[s] = f[9 + s].empty() ? -1 : std::stod(f[9 + s]);
      r.peak_rss_mb = std::stod(f[9 + kStageCount]);
    } catch (const InputError& e) {
      throw InputError(path, e.path() + ": " + e.reason());
    } catch (const std::exception&) {
      throw InputError(path, where + ": a number cannot be read");
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<CaseResult> merge_results(std::vector<std::vector<CaseResult>> parts, const std::vector<std::string>& paths) {
  std::vector<std::pair<CaseResult, std::size_t>> all;
  for (std::size_t p = 0; p < parts.size(); ++p)
    for (auto& r : parts[p]) all.emplace_back(std::move(r), p);
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return case_less(a.first.c, b.first.c); });
  for (std::size_t i = 1; i < all.size(); ++i) {
    if (!case_less(all[i - 1].first.c, all[i].first.c)) {
      const Case& c = all[i].first.c;
      const std::string p = paths.at(all[i].second);
      throw InputError(p, "case " + c.mesh + " " + to_string(c.perturbation) + " trial " + std::to_string(c.trial) +
                              " " + to_string(c.arithmetic) + " is also in " + paths.at(all[i - 1].second) + " (duplicate cases are refused)");
    }
  }
  std::vector<CaseResult> out;
  for (auto& r : all) out.push_back(std::move(r.first));
  return out;
}

}  // namespace hatch3d::study
