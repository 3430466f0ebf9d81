// SPDX-License-Identifier: GPL-3.0-or-later
// Texture names in material files come from every operating system: "./a.png", ".\\a.png",
// "TX\\B.JPG" for a file named "tx/b.jpg", absolute paths from the author's machine.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Walks `relative` component by component from `dir`, matching each name case-insensitively.
std::string find_ignoring_case(const fs::path& dir, const fs::path& relative) {
  fs::path current = dir.empty() ? fs::path(".") : dir;
  std::error_code ec;
  for (const fs::path& component : relative) {
    const std::string name = component.string();
    if (name.empty() || name == ".") continue;
    if (name == "..") {
      current /= "..";
      continue;
    }
    fs::path match;
    for (fs::directory_iterator it(current, ec), end; !ec && it != end; it.increment(ec)) {
      if (lower(it->path().filename().string()) == lower(name)) {
        match = it->path();
        break;
      }
    }
    if (match.empty()) return {};
    current = match;
  }
  return fs::is_regular_file(current, ec) ? current.string() : std::string();
}

}  // namespace

std::string resolve_texture_path(const std::string& base_dir, const std::string& name) {
  if (name.empty()) return {};
  std::string cleaned = name;
  std::replace(cleaned.begin(), cleaned.end(), '\\', '/');
  std::error_code ec;
  const fs::path given(cleaned);
  const fs::path base(base_dir);
  if (given.is_absolute() && fs::is_regular_file(given, ec)) return given.string();
  const fs::path relative = given.is_absolute() ? given.relative_path() : given;
  if (fs::is_regular_file(base / relative, ec)) return (base / relative).lexically_normal().string();
  std::string found = find_ignoring_case(base, relative);
  if (!found.empty()) return fs::path(found).lexically_normal().string();
  // Authors' absolute or deep relative paths: look for the bare file name beside the mesh.
  found = find_ignoring_case(base, given.filename());
  return found.empty() ? std::string() : fs::path(found).lexically_normal().string();
}

}  // namespace hatch3d::mesh::detail
