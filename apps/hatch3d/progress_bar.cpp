// SPDX-License-Identifier: GPL-3.0-or-later
#include "apps/hatch3d/progress_bar.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hatch3d::cli {

ProgressBar::ProgressBar(bool quiet) : enabled_(!quiet && isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fprintf(stderr, "\r\033[K");
}

ProgressCallback ProgressBar::callback() {
  if (!enabled_) return {};
  return [this](const char* step, double fraction) { draw(step, fraction); };
}

void ProgressBar::draw(const char* step, double fraction) {
  constexpr int width = 30;
  const int filled = static_cast<int>(std::clamp(fraction, 0.0, 1.0) * width + 0.5);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  std::fprintf(stderr, "\r\033[K[%s] %3d%% %s", bar, static_cast<int>(fraction * 100 + 0.5), step);
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace hatch3d::cli
