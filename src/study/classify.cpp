// SPDX-License-Identifier: GPL-3.0-or-later
// A child's protocol lines and exit status to a case's result.
#include <signal.h>

#include <cstring>
#include <sstream>

#include "study/study.h"

namespace hatch3d::study {

std::string one_line(const std::string& text) {
  std::string s;
  for (const char c : text) s += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

CaseResult classify(const Case& c, const std::string& protocol, const ChildOutcome& o, const std::string& stderr_text) {
  CaseResult r;
  r.c = c;
  r.stage_s.fill(-1);
  r.peak_rss_mb = o.peak_rss_mb;
  std::optional<Stage> started;
  std::string kind, message, invariant;
  std::optional<Stage> kind_stage;
  std::istringstream in(protocol);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line.substr(0, line.find('\t')));
    std::string word, stage;
    words >> word >> stage;
    Stage s = Stage::load;
    try {
      s = parse_stage(stage);
    } catch (...) {
      continue;
    }
    const std::string tail = line.find('\t') == std::string::npos ? "" : line.substr(line.find('\t') + 1);
    if (word == "start") {
      started = s;
    } else if (word == "done") {
      double seconds = 0;
      words >> seconds;
      r.stage_s[static_cast<std::size_t>(s)] = seconds;
    } else if (word == "invariant" || word == "diagnostic" || word == "oom" || word == "internal") {
      if (kind.empty()) {
        kind = word, kind_stage = s, message = tail;
        if (word == "invariant") words >> invariant;
      }
    }
  }
  r.stage = kind_stage ? kind_stage : started;
  auto first_stderr_line = [&]() {
    std::istringstream e(stderr_text);
    std::string l, last;
    while (std::getline(e, l))
      if (l.rfind("error: ", 0) == 0) return l.substr(7);
      else if (!l.empty() && last.empty()) last = l;
    return last;
  };
  if (o.timed_out) {
    r.result = Result::timeout;
    r.message = "killed at the wall-clock timeout";
  } else if (!o.exited) {
    const bool bad_alloc = stderr_text.find("bad_alloc") != std::string::npos;
    if (o.signal == SIGXCPU) {
      r.result = Result::timeout;
      r.message = "CPU time limit (SIGXCPU)";
    } else if (bad_alloc || o.signal == SIGKILL) {
      r.result = Result::out_of_memory;
      r.message = bad_alloc ? "std::bad_alloc in a place that cannot throw" : "killed by SIGKILL (the OOM killer?)";
    } else {
      r.result = Result::crash;
      const char* name = strsignal(o.signal);
      r.message = "signal " + std::to_string(o.signal) + " (" + (name ? name : "?") + ")";
    }
  } else if (o.exit_code == 0 && kind.empty()) {
    r.result = Result::ok;
  } else if (o.exit_code == 2 || kind == "diagnostic") {
    r.result = Result::diagnostic;
    r.message = kind == "diagnostic" ? message : first_stderr_line();
  } else if (o.exit_code == 3 || kind == "invariant") {
    r.result = Result::invariant_broken;
    r.invariant = invariant;
    r.message = message;
  } else if (o.exit_code == 4 || kind == "oom") {
    r.result = Result::out_of_memory;
    r.message = kind == "oom" ? message : "out of memory";
  } else {
    r.result = Result::crash;
    r.message = kind == "internal" ? "internal error: " + message
                                   : "exit code " + std::to_string(o.exit_code) + ": " + first_stderr_line();
  }
  r.message = one_line(r.message);
  if (r.message.size() > 300) r.message = r.message.substr(0, 300);
  return r;
}

}  // namespace hatch3d::study
