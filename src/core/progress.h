// SPDX-License-Identifier: GPL-3.0-or-later
// Progress of long work, reported by the stages and drawn (or not) by the CLI.
#pragma once
#include <functional>

namespace hatch3d {

// Called with the name of the current step and the fraction of the whole job done, in [0, 1].
// Stages call it between steps only, so it may be slow; an empty function is never called.
using ProgressCallback = std::function<void(const char* step, double fraction)>;

}  // namespace hatch3d
