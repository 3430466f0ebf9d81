// SPDX-License-Identifier: GPL-3.0-or-later
// Measured lightness per patch, as a colorimeter's export or a hand-made table: "id,L*".
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "calibrate/calibrate.h"
#include "core/error.h"

namespace hatch3d::calibrate {
namespace {

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

std::vector<Measurement> read_measurements(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, "a folder, not a CSV of measurements");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot read the measurements (no such file?)");
  std::vector<Measurement> out;
  std::size_t n = 0;
  bool header_allowed = true;  // the first line that is not a comment may name the columns
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::string text = trim(line);
    if (text.empty() || text[0] == '#') continue;
    const std::size_t comma = text.find(',');
    const auto fail = [&](const std::string& reason) { return InputError(path, "line " + std::to_string(n) + ": " + reason); };
    if (comma == std::string::npos) throw fail("expected id,L* (a patch id and its L*, 0..100)");
    const std::string id = trim(text.substr(0, comma)), value = trim(text.substr(comma + 1));
    char* end = nullptr;
    const double l = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size()) {
      if (header_allowed) {
        header_allowed = false;
        continue;
      }
      throw fail("'" + value + "' is not a number (L*, 0..100)");
    }
    if (!(l >= 0 && l <= 100)) throw fail("L* " + value + " is outside 0..100");
    if (id.empty()) throw fail("no patch id");
    header_allowed = false;
    out.push_back({id, l / 100});
  }
  if (out.empty()) throw InputError(path, "no measurements");
  return out;
}

}  // namespace hatch3d::calibrate
