// SPDX-License-Identifier: GPL-3.0-or-later
// The preview's G-code reader: any text must be read or refused with InputError; every bead it
// returns has finite ends and a finite, non-negative width and height.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "render/render.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hatch3d::render::GcodeRead read = hatch3d::render::parse_gcode(text, "fuzz.gcode");
    for (const auto& b : read.beads) {
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(b.from[k]) || !std::isfinite(b.to[k])) std::abort();
      if (!(b.width >= 0) || !(b.height >= 0) || !std::isfinite(b.width) || !std::isfinite(b.height)) std::abort();
    }
  } catch (const hatch3d::InputError&) {
  }
  return 0;
}
