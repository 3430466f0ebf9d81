// SPDX-License-Identifier: GPL-3.0-or-later
// The positive-winding resolution on random rings: bytes become rings of points on a coarse
// grid (so that vertices coincide, edges overlap and lines pass through vertices: the
// degeneracies) with now and then a fine offset (nearly degenerate crossings). Whatever the
// input, the output must be a valid region boundary, decided exactly by boundary_problem.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "polygon/polygon.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using hatch3d::polygon::Ring;
  std::vector<Ring> rings;
  std::size_t at = 0;
  auto next = [&]() -> unsigned { return at < size ? data[at++] : 0u; };
  while (at < size && rings.size() < 16) {
    const unsigned n = 3 + next() % 30;
    Ring r;
    for (unsigned k = 0; k < n && at < size; ++k) {
      const unsigned b = next(), c = next();
      double x = static_cast<double>(b % 16), y = static_cast<double>(c % 16);
      if (b >= 240) x += 1e-9 * static_cast<double>(next());   // nearly on a grid line
      if (c >= 240) y += 0.1 * static_cast<double>(next() % 10);
      r.points.push_back({x, y});
      r.ids.push_back(static_cast<std::uint32_t>(rings.size()));
    }
    if (r.points.size() >= 3) rings.push_back(std::move(r));
  }
  const std::vector<Ring> out = hatch3d::polygon::resolve_positive_winding(rings);
  const std::string problem = hatch3d::polygon::boundary_problem(out);
  if (!problem.empty()) {
    std::fprintf(stderr, "resolve_positive_winding gave an invalid boundary: %s\n", problem.c_str());
    std::abort();
  }
  return 0;
}
