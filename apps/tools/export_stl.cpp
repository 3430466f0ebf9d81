// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d_export_stl MESH OUT.stl [--scale S]
// The triangles `hatch3d slice MESH [--scale S]` slices, as a binary STL: for the peer slicers
// (CuraEngine, PrusaSlicer), which read STL, while the benchmark's real models are OBJ, SMD and
// COLLADA files (scripts/bench-pipeline --real). The mesh is loaded by the mesh stage with slice's
// options for one model: unit and up axis from the file, the scale, centred on x = y = 0 and
// standing on z = 0, repaired, no whole-mesh self-intersection test (slice skips it too; it does
// not move a vertex). Errors: "error: FILE: reason", exit 2.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <limits>
#include <new>
#include <ostream>
#include <string>

#include "core/atomic_file.h"
#include "core/error.h"
#include "mesh/mesh.h"

namespace {

// STL's numbers are little-endian: written byte by byte, whatever the machine's order.
void put_u32(std::ostream& out, std::uint32_t v) {
  const char bytes[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff), static_cast<char>((v >> 16) & 0xff),
                         static_cast<char>((v >> 24) & 0xff)};
  out.write(bytes, 4);
}

void put_vec(std::ostream& out, const std::array<float, 3>& v) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "STL holds IEEE 754 single floats");
  for (const float x : v) {
    std::uint32_t bits = 0;
    std::memcpy(&bits, &x, 4);
    put_u32(out, bits);
  }
}

std::array<float, 3> to_float(const hatch3d::mesh::Vec3& p) {
  return {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
}

// The facet normal from the mesh's own (double) corners; readers recompute it from the corners
// anyway (CuraEngine and PrusaSlicer do), so a zero normal on a needle is harmless.
std::array<float, 3> unit_normal(const hatch3d::mesh::Vec3& a, const hatch3d::mesh::Vec3& b, const hatch3d::mesh::Vec3& c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) return {0, 0, 0};
  return {static_cast<float>(n[0] / len), static_cast<float>(n[1] / len), static_cast<float>(n[2] / len)};
}

void write_stl(std::ostream& out, const hatch3d::mesh::TexturedMesh& m) {
  // The header must not start with "solid": some readers take such a file for ASCII STL.
  char header[80] = {};
  const std::string text = "hatch3d_export_stl: mm, placed as hatch3d slice places it";
  std::memcpy(header, text.data(), std::min(text.size(), sizeof header));
  out.write(header, sizeof header);
  put_u32(out, static_cast<std::uint32_t>(m.triangle_count()));
  const char attribute[2] = {0, 0};
  for (const auto& t : m.triangles) {
    const auto& a = m.positions[t[0]];
    const auto& b = m.positions[t[1]];
    const auto& c = m.positions[t[2]];
    put_vec(out, unit_normal(a, b, c));
    put_vec(out, to_float(a));
    put_vec(out, to_float(b));
    put_vec(out, to_float(c));
    out.write(attribute, 2);
  }
}

constexpr const char* kUsage = "usage: hatch3d_export_stl MESH OUT.stl [--scale S]";

// Every error is one line, usage ones too (scripts show the last line of stderr).
int usage_error(const std::string& what, const std::string& reason) {
  std::cerr << "error: " << what << ": " << reason << " (" << kUsage << ")\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hatch3d;
  std::string in, out, scale_text;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage << "\n";
      return 0;
    }
    if (arg == "--scale") {
      if (k + 1 >= argc) return usage_error("--scale", "needs a value");
      scale_text = argv[++k];
    } else if (arg.rfind("--scale=", 0) == 0) {
      scale_text = arg.substr(8);
    } else if (arg.size() > 1 && arg[0] == '-') {
      return usage_error(arg, "unknown option");
    } else if (in.empty()) {
      in = arg;
    } else if (out.empty()) {
      out = arg;
    } else {
      return usage_error(arg, "one MESH and one OUT.stl only");
    }
  }
  if (in.empty() || out.empty()) return usage_error(in.empty() ? "MESH" : "OUT.stl", "required");
  try {
    // What `hatch3d slice MESH --scale S` gives mesh::load_mesh (MeshOptions::load_options in
    // apps/hatch3d with only --scale set; self_intersection_test off for slice). One model is not
    // arranged (load_plate moves models only when there are several), so this is its place.
    mesh::LoadOptions load;
    if (!scale_text.empty()) {
      char* end = nullptr;
      load.scale = std::strtod(scale_text.c_str(), &end);
      if (end != scale_text.c_str() + scale_text.size() || !(load.scale > 0) || !std::isfinite(load.scale)) {
        throw InputError("--scale", "must be a positive finite number, got '" + scale_text + "'");
      }
    }
    load.check_self_intersections = false;
    check_can_write(out);  // before the load, which can take a while
    const mesh::TexturedMesh m = mesh::load_mesh(in, load);
    if (m.triangle_count() > std::numeric_limits<std::uint32_t>::max()) {
      throw InputError(in, "more triangles than a binary STL holds");
    }
    write_file_atomically(out, [&](std::ostream& s) { write_stl(s, m); });
    const auto& [lo, hi] = m.report.bbox_mm;
    std::cout << out << ": " << m.triangle_count() << " triangles, box " << lo[0] << " " << lo[1] << " " << lo[2] << " .. "
              << hi[0] << " " << hi[1] << " " << hi[2] << " mm\n";
    return 0;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.path() << ": " << e.reason() << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << "error: " << in << ": out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << "error: " << in << ": internal error: " << e.what() << "\n";
  }
  return 2;
}
