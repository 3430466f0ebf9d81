// SPDX-License-Identifier: GPL-3.0-or-later
// The entry points: the layers' text into an anonymous temporary as they come, then the header
// that summarises them, the start code, the layers and the end code into a temporary that is
// renamed over the target. estimate_print runs the same code and keeps only the numbers, so
// the two always agree.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode {

struct GcodeWriter::State {
  State(std::string p, Machine m, JobInfo j, std::size_t count)
      : path(std::move(p)), machine(std::move(m)), job(std::move(j)) {
    validate(machine);  // its errors name the setting, which says more than the output path
    if (!path.empty()) {
      check_can_write(path);  // now, not after every layer was planned (finish() writes the file)
      layers = std::tmpfile();  // deleted by the system when closed, also if the process dies
      if (!layers) throw InputError(path, "cannot create a temporary file for the layers");
    }
    emitter = std::make_unique<detail::Emitter>(machine, job, path.empty() ? "toolpaths" : path, count, layers);
  }
  ~State() {
    if (layers) std::fclose(layers);
  }

  std::string path;
  Machine machine;
  JobInfo job;
  std::FILE* layers = nullptr;
  std::unique_ptr<detail::Emitter> emitter;
  bool finished = false;

  // The header names the file by a digest of all that follows it, which begins with the prefix
  // known only at the end. So that the digest need not pass over the layers then (one core
  // hashing 8 MB while the other waits), it is begun once some layers are in, from the prefix
  // they make likely, and follows the layers as they come, on the thread that writes them.
  // finish() keeps it only if the prefix came out as guessed; else it hashes the file anew, so
  // the digest is always that of the file.
  static constexpr std::size_t kGuessAfter = 16;  // layers: the common layer height is settled
  std::size_t added = 0;
  std::string guessed_prefix;
  std::optional<detail::BodyDigest> running;
  std::uint64_t digested = 0;  // bytes of the layers' file in `running`
  std::vector<char> buffer;

  // The layers' bytes written since the last call into `running`.
  void follow_layers() {
    if (std::fflush(layers) != 0) throw InputError(path, "cannot write the temporary file of the layers (disk full?)");
    buffer.resize(std::size_t{1} << 16);
    for (;;) {
      const ssize_t n = ::pread(::fileno(layers), buffer.data(), buffer.size(), static_cast<off_t>(digested));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path, "cannot read back the temporary file of the layers");
      if (n == 0) return;
      running->update(buffer.data(), static_cast<std::size_t>(n));
      digested += static_cast<std::uint64_t>(n);
    }
  }
};

GcodeWriter::GcodeWriter(std::string path, Machine machine, JobInfo job, std::size_t layer_count)
    : state_(std::make_unique<State>(std::move(path), std::move(machine), std::move(job), layer_count)) {}

GcodeWriter::~GcodeWriter() = default;

void GcodeWriter::add(toolpath::LayerPlan layer) {
  State& st = *state_;
  if (st.finished) throw InputError(st.path, "a layer after the G-code was finished");
  st.emitter->add(std::move(layer));
  if (!st.layers) return;
  if (!st.running && ++st.added >= State::kGuessAfter) {
    st.guessed_prefix = st.emitter->likely_prefix();
    if (st.guessed_prefix.empty()) return;  // nothing printed yet
    st.running.emplace();
    st.running->update(st.guessed_prefix.data(), st.guessed_prefix.size());
  }
  if (st.running) st.follow_layers();
}

EmitSummary GcodeWriter::finish(const std::vector<Thumbnail>& thumbnails) {
  State& st = *state_;
  if (st.finished) throw InputError(st.path, "the G-code was finished already");
  st.finished = true;
  std::string prefix, suffix;
  st.emitter->finish(prefix, suffix);
  EmitSummary summary = std::move(st.emitter->summary());

  // The header names the body by its digest: the one begun while the layers came if the prefix
  // was guessed right, else one made now from the prefix and the layers' file. Then the layers
  // are copied after the header (by the kernel: copy_all).
  if (!st.running || prefix != st.guessed_prefix) {
    st.running.emplace();
    st.digested = 0;
    st.running->update(prefix.data(), prefix.size());
  }
  if (st.layers) st.follow_layers();  // the last layer's text came with finish()
  detail::BodyDigest digest = *st.running;
  digest.update(suffix.data(), suffix.size());
  const std::string header = detail::make_header(digest, st.machine, st.job, summary, st.emitter->info(), thumbnails);
  summary.lines += static_cast<std::size_t>(std::count(header.begin(), header.end(), '\n'));
  summary.bytes += header.size();
  if (st.path.empty()) return summary;

  write_fd_atomically(st.path, [&](int fd) {
    write_all(st.path, fd, header.data(), header.size());
    write_all(st.path, fd, prefix.data(), prefix.size());
    if (st.layers) copy_all(st.path, ::fileno(st.layers), fd);  // flushed by follow_layers
    write_all(st.path, fd, suffix.data(), suffix.size());
  });
  return summary;
}

namespace {

EmitSummary run(const std::string& path, const std::vector<toolpath::LayerPlan>& layers, const Machine& machine,
                const JobInfo& job) {
  GcodeWriter writer(path, machine, job, layers.size());
  for (const toolpath::LayerPlan& layer : layers) writer.add(layer);
  return writer.finish();
}

}  // namespace

EmitSummary write_gcode(const std::string& path, const std::vector<toolpath::LayerPlan>& layers, const Machine& machine,
                        const JobInfo& job) {
  if (path.empty()) throw InputError("-o", "an output G-code file is required");
  return run(path, layers, machine, job);
}

EmitSummary estimate_print(const std::vector<toolpath::LayerPlan>& layers, const Machine& machine) {
  return run("", layers, machine, JobInfo{});
}

}  // namespace hatch3d::gcode
