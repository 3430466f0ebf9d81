// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/atomic_file.h"
#include "core/error.h"
#include "preview/outlines.h"

namespace hatch3d::preview {

void write_outlines(const std::string& dir, const slice::LayerStack& stack, LayerRange range,
                    const SegmentTone& tone, const SummaryInfo& info, const WriteOptions& options) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw InputError(dir, "exists and is not a folder");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir, "cannot create the folder: " + ec.message());
  const fs::path folder(dir);
  const auto write = [](const fs::path& path, const std::string& text) {
    write_file_atomically(path.string(), [&text](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
  };
  const std::size_t end = std::min(range.end, stack.layers.size());
  const std::size_t begin = std::min(range.begin, end);
  if (options.svg_per_layer) {
    const Frame frame = picture_frame(stack, {begin, end});
    for (std::size_t i = begin; i < end; ++i) {
      if (options.progress) options.progress("writing layer pictures", double(i - begin) / double(end - begin));
      char name[40];
      std::snprintf(name, sizeof name, "layer_%04zu.svg", stack.layers[i].index);
      write(folder / name, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + layer_svg(stack.layers[i], frame, tone));
    }
  }
  if (options.progress) options.progress("writing outlines.html", 1.0);
  write(folder / "outlines.html", outlines_html(stack, {begin, end}, tone, info.mesh_path));
  // Last: a reader (or a script) that finds outlines.json can trust the pictures beside it.
  write(folder / "outlines.json", outlines_json(stack, {begin, end}, info));
}

}  // namespace hatch3d::preview
