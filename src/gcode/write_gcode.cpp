// SPDX-License-Identifier: GPL-3.0-or-later
// The entry points: the body first (into memory), then the header that summarises it, then
// both into a temporary that is renamed over the target. estimate_print runs the same code
// and keeps only the numbers, so the two always agree.
#include <algorithm>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "gcode/emit.h"

namespace hatch3d::gcode {

namespace {

struct Result {
  std::string header, body;
  EmitSummary summary;
};

Result run(const std::vector<toolpath::LayerPlan>& layers, const Machine& machine, const JobInfo& job,
           const std::string& where) {
  validate(machine);  // its errors name the setting, which says more than the output path
  Result r;
  detail::BodyInfo info;
  r.body = detail::emit_body(layers, machine, job, where, r.summary, info);
  r.header = detail::make_header(r.body, machine, job, r.summary, info);
  r.summary.lines = static_cast<std::size_t>(std::count(r.header.begin(), r.header.end(), '\n') +
                                             std::count(r.body.begin(), r.body.end(), '\n'));
  return r;
}

}  // namespace

EmitSummary write_gcode(const std::string& path, const std::vector<toolpath::LayerPlan>& layers, const Machine& machine,
                        const JobInfo& job) {
  Result r = run(layers, machine, job, path);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(r.header.data(), static_cast<std::streamsize>(r.header.size()));
    out.write(r.body.data(), static_cast<std::streamsize>(r.body.size()));
  });
  return std::move(r.summary);
}

EmitSummary estimate_print(const std::vector<toolpath::LayerPlan>& layers, const Machine& machine) {
  return run(layers, machine, JobInfo{}, "toolpaths").summary;
}

}  // namespace hatch3d::gcode
