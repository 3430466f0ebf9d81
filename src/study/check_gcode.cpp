// SPDX-License-Identifier: GPL-3.0-or-later
// G-code read back: by printrun's gcoder (an independent parser) through python3, or by our own
// reader of numbers when that is not available.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "study/study.h"

namespace hatch3d::study {
namespace {

// Reads the file with gcoder; prints "ok", or "broken NAME<TAB>MESSAGE"; exit 3 without printrun.
constexpr const char* kScript = R"PY(
import logging, math, re, sys
sys.path.insert(0, sys.argv[2])
logging.disable(logging.WARNING)
try:
    from printrun import gcoder
except ImportError:
    sys.exit(3)
raw = open(sys.argv[1], errors='replace').read().splitlines()
g = gcoder.GCode(raw)
def broken(name, msg):
    print('broken ' + name + '\t' + msg); sys.exit(0)
for i, ln in enumerate(raw):
    s = ln.split(';', 1)[0]
    if re.search(r'nan|inf', s, re.I):
        broken('gcode-finite', 'line %d: %s' % (i + 1, s.strip()[:60]))
vals = [g.xmin, g.xmax, g.ymin, g.ymax, g.zmin, g.zmax, g.filament_length]
if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in vals):
    broken('gcode-finite', 'gcoder reads a non-finite bounding box or filament length')
if g.layers_count < 1 or not g.filament_length > 0:
    broken('gcode-extrudes', 'gcoder reads %d layers, %g mm of filament' % (g.layers_count, g.filament_length))
print('ok')
)PY";

}  // namespace

std::optional<Broken> check_gcode_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Broken{"gcode-readable", "the G-code file cannot be read"};
  std::string line;
  std::size_t number = 0, extruding = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string code = line.substr(0, line.find(';'));
    std::istringstream words(code);
    std::string word, command;
    bool has_e = false, has_xy = false;
    while (words >> word) {
      if (command.empty()) {
        command = word;
        continue;
      }
      if (word.size() < 2) continue;
      const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(word[0])));
      char* end = nullptr;
      const double v = std::strtod(word.c_str() + 1, &end);
      if (letter == 'T' || letter == 'S' || letter == 'P' || letter == 'X' || letter == 'Y' || letter == 'Z' ||
          letter == 'E' || letter == 'F' || letter == 'I' || letter == 'J' || letter == 'R') {
        if (end == word.c_str() + 1 || *end != '\0' || !std::isfinite(v))
          return Broken{"gcode-finite", "line " + std::to_string(number) + ": " + one_line(code.substr(0, 60))};
      }
      has_e = has_e || (letter == 'E' && v > 0);
      has_xy = has_xy || letter == 'X' || letter == 'Y';
    }
    if ((command == "G1" || command == "G0") && has_e && has_xy) ++extruding;
  }
  if (extruding == 0) return Broken{"gcode-extrudes", "no extruding move"};
  return std::nullopt;
}

GcoderCheck check_gcode_with_gcoder(const std::string& path, const std::string& printrun_dir) {
  GcoderCheck out;
  if (!std::filesystem::exists(std::filesystem::path(printrun_dir) / "printrun" / "gcoder.py")) return out;
  const std::string script = path + ".check.py", result = path + ".check.txt";
  {
    std::ofstream s(script);
    s << kScript;
    if (!s) return out;
  }
  auto quote = [](const std::string& t) {
    std::string q = "'";
    for (const char c : t) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
  };
  const std::string command = "python3 " + quote(script) + " " + quote(path) + " " + quote(printrun_dir) + " >" +
                              quote(result) + " 2>/dev/null";
  const int status = std::system(command.c_str());
  std::ifstream r(result);
  std::string first;
  std::getline(r, first);
  std::filesystem::remove(script);
  std::filesystem::remove(result);
  if (status != 0) return out;  // no python3, or no printrun: not available
  out.available = true;
  if (first.rfind("broken ", 0) == 0) {
    const std::string rest = first.substr(7);
    const auto tab = rest.find('\t');
    out.broken = Broken{rest.substr(0, tab), tab == std::string::npos ? "" : rest.substr(tab + 1)};
  } else if (first != "ok") {
    out.broken = Broken{"gcode-readable", "gcoder did not read the file"};
  }
  return out;
}

}  // namespace hatch3d::study
