// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "preview/outlines.h"
#include "internal/page.h"

namespace hatch3d::preview {

void write_outlines(const std::string& dir, const slice::LayerStack& stack, LayerRange range,
                    const SegmentTone& tone, const SummaryInfo& info, const WriteOptions& options) {
  page::prepare_folder(dir);
  const std::filesystem::path folder(dir);
  const auto write = [](const std::filesystem::path& path, const std::string& text) { page::write_text(path.string(), text); };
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
