// SPDX-License-Identifier: GPL-3.0-or-later
// A one-line progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
#pragma once
#include "core/progress.h"

namespace hatch3d::cli {

class ProgressBar {
 public:
  explicit ProgressBar(bool quiet);
  ~ProgressBar();  // erases the bar
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // A callback for the stages; empty when nothing is to be drawn.
  ProgressCallback callback();

 private:
  void draw(const char* step, double fraction);
  bool enabled_ = false;
  bool drawn_ = false;
};

}  // namespace hatch3d::cli
