// SPDX-License-Identifier: GPL-3.0-or-later
// load_mesh: import, check, place, weld, repair, orient, validate. The order matters: every
// exact decision (welding, degeneracy, orientation) is taken on the final coordinates.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include "core/error.h"
#include "internal/import.h"

namespace hatch3d::mesh {
namespace {

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

void require_readable_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw InputError(path, "no such file");
  if (fs::is_directory(status)) throw InputError(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(status)) throw InputError(path, "is not a regular file");
  if (fs::file_size(path, ec) == 0) throw InputError(path, "the file is empty");
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw InputError(path, "cannot be opened for reading");
  }
}

void compute_bbox(TexturedMesh& mesh) {
  Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const Vec3& p : mesh.positions) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  mesh.report.bbox_mm = {lo, hi};
}

}  // namespace

std::size_t TexturedMesh::uv_triangle_count() const {
  return static_cast<std::size_t>(std::count(has_uv.begin(), has_uv.end(), std::uint8_t{1}));
}

TexturedMesh load_mesh(const std::string& path, const LoadOptions& options) {
  if (!(options.scale > 0) || !std::isfinite(options.scale)) {
    throw InputError("--scale", "must be a positive finite number");
  }
  require_readable_file(path);
  TexturedMesh mesh;
  mesh.source_path = path;
  detail::StepTimer timer(mesh.report, options.progress);
  if (options.progress) options.progress("reading", 0.0);
  detail::FileConventions conventions;
  try {
    const std::string ext = lower_extension(path);
    if (ext == ".obj") conventions = detail::import_obj(path, mesh);
    else if (ext == ".off") conventions = detail::import_off(path, mesh);
    else conventions = detail::import_assimp(path, mesh);
  } catch (const std::bad_alloc&) {
    throw InputError(path, "the file declares more data than fits in memory");
  }
  timer.mark("import", "placing", 0.40);
  detail::require_finite_positions(mesh);
  detail::place(mesh, conventions, options);
  timer.mark("place", "welding", 0.42);

  const std::size_t merged = detail::weld_exact(mesh);
  if (merged > 0) {
    mesh.report.repairs.push_back("welded " + std::to_string(merged) + " vertices with identical coordinates");
  }
  timer.mark("weld", "repairing", 0.48);
  detail::remove_degenerate_and_duplicate_triangles(mesh, options.repair);
  if (mesh.triangles.empty()) throw InputError(path, "no faces left: every triangle is degenerate");
  timer.mark("repair", "orienting", 0.50);
  detail::orient_soup(mesh);
  timer.mark("orient soup", "removing zero-area faces", 0.58);
  // After orientation, so the neighbour across a needle's long edge runs the other way.
  mesh.report.degenerate_faces = detail::remove_collinear_triangles(mesh, options.repair);
  if (mesh.triangles.empty()) throw InputError(path, "no faces left: every triangle is degenerate");
  timer.mark("needles", "building the surface", 0.60);
  detail::check_and_repair(mesh, options);  // also fills mesh.opposite_corner
  compute_bbox(mesh);
  if (!options.texture.empty()) use_texture(mesh, options.texture, "--texture");
  move_on_plate(mesh, options.plate_offset_mm);
  return mesh;
}

Unit parse_unit(const std::string& text) {
  if (text == "mm") return Unit::mm;
  if (text == "cm") return Unit::cm;
  if (text == "m") return Unit::m;
  if (text == "in" || text == "inch") return Unit::in;
  if (text == "auto") return Unit::automatic;
  throw InputError("--unit", "unknown unit '" + text + "' (expected mm, cm, m, in or auto)");
}

UpAxis parse_up_axis(const std::string& text) {
  std::string t;
  for (char c : text) t += static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  if (t == "x" || t == "+x") return UpAxis::x;
  if (t == "-x") return UpAxis::neg_x;
  if (t == "y" || t == "+y") return UpAxis::y;
  if (t == "-y") return UpAxis::neg_y;
  if (t == "z" || t == "+z") return UpAxis::z;
  if (t == "-z") return UpAxis::neg_z;
  if (t == "auto") return UpAxis::automatic;
  throw InputError("--up", "unknown up axis '" + text + "' (expected x, y, z, -x, -y, -z or auto)");
}

const char* to_string(Unit unit) {
  switch (unit) {
    case Unit::mm: return "mm";
    case Unit::cm: return "cm";
    case Unit::m: return "m";
    case Unit::in: return "in";
    default: return "auto";
  }
}

const char* to_string(UpAxis up) {
  switch (up) {
    case UpAxis::x: return "x";
    case UpAxis::neg_x: return "-x";
    case UpAxis::y: return "y";
    case UpAxis::neg_y: return "-y";
    case UpAxis::z: return "z";
    case UpAxis::neg_z: return "-z";
    default: return "auto";
  }
}

}  // namespace hatch3d::mesh
