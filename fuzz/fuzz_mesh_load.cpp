// SPDX-License-Identifier: GPL-3.0-or-later
// The mesh importers' input path: any bytes, as a file of one of the formats load_mesh reads
// (the first byte picks the extension), must load or be refused with InputError, never crash,
// hang or read out of bounds. A loaded mesh must hold what load_mesh promises.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "mesh/mesh.h"

namespace {

const char* const kExtensions[] = {".obj", ".off", ".stl", ".ply", ".gltf", ".3mf"};

}  // namespace

// The assimp plugin (hatch3d_assimp.so) loaded before fuzzing starts, so that libFuzzer finds
// its coverage counters at start-up beside the binary's (else the first STL, PLY, glTF or 3MF
// input loads it).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hatch3d::mesh::reads_extension("stl");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const char* ext = kExtensions[data[0] % (sizeof kExtensions / sizeof kExtensions[0])];
  const std::string path = "/tmp/hatch3d_fuzz_" + std::to_string(getpid()) + ext;
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    return 0;
  }
  hatch3d::mesh::LoadOptions options;
  options.check_self_intersections = false;  // quadratic on adversarial soups; the rest is what matters
  try {
    const hatch3d::mesh::TexturedMesh m = hatch3d::mesh::load_mesh(path, options);
    // What load_mesh promises: triangles index existing vertices, finite positions, one UV
    // record per triangle, adjacency for every corner.
    if (m.corner_uv.size() != m.triangles.size() || m.opposite_corner.size() != 3 * m.triangles.size()) std::abort();
    for (const auto& t : m.triangles)
      for (std::uint32_t v : t)
        if (v >= m.positions.size()) std::abort();
    for (const auto& p : m.positions)
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) std::abort();
  } catch (const hatch3d::InputError&) {
    // Refused with a reason: fine.
  }
  std::remove(path.c_str());
  return 0;
}
