// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d slice as a user runs it, end to end: the G-code it writes is read back by an
// independent parser (printrun's gcoder, through tests/gcode_read.py) and by a small scan of
// the text here, and checked for what a user of a dual-nozzle printer cares about: as many
// layers as the header and report say, one tool per layer by colour with one change per layer,
// the filament the report promises, nothing outside the bed, the print where the model is and as
// big as it is (plus no more than the hatching offsets), finite numbers, Z going up, one-line
// errors that leave no file behind, identical output for identical input, and a report whose
// hatched and unhatched time estimates agree with each other.
//
// Inputs: the bundled plaque and can, and the holy grail of ../shared/data (a small textured
// goblet with sloped surfaces), with both shipped profiles (Ultimaker 3 / Griffin and generic
// dual Marlin), hatched and with --no-hatching. They are scaled down and sliced at 0.2 mm with
// 0.2 mm outline sampling so that the whole file runs in about half a minute on two cores.
//
// ctest runs every test in its own process. So that each configuration is sliced (and read by
// gcoder) once, not once per property, the results are kept in a cache beside this test's
// executable, keyed by the command line and by the size and time of the hatch3d binary, the
// input files, the profile and gcode_read.py: a rebuilt binary or a changed input slices again.
// The determinism and error tests never use the cache.
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"
#include "gcode_moves.h"
#include "gcoder.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace hatch3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRound = 0.0005 + 1e-9;  // G-code coordinates are rounded to 1 um

// ---------------------------------------------------------------------------------------------
// The configurations

enum class Shape { box, cylinder, other };  // what the model is, for the per-bead test

struct Config {
  const char* name;     // test parameter name
  const char* mesh;     // under data/ (samples) or ../shared/data
  bool shared;          // in ../shared/data
  double scale;         // --scale
  const char* profile;  // shipped profile
  bool hatching;        // false: --no-hatching
  bool tower;           // prime tower and skirt on (off: the extent of the print is the model's)
  bool relative;        // relative E, z-hop 0.5 mm and a 0.3 mm first layer
  Shape shape;
  bool vertical_sides;  // every face the layers cut is vertical (no diagonal hatching term)
  bool light_in_first = false;  // the light filament in extruder 0 (colours swapped)
};

const char* const kPlaque = "samples/plaque/plaque.obj";  // 35 x 5 x 35 mm box, textured front
const char* const kCan = "samples/can/can.obj";           // cylinder d 33 h 40, textured label
const char* const kGrail = "textured/holy_grail/holy_grailref.smd";  // goblet 16.7 x 16.5 x 23.3 mm
const char* const kUm3 = "ultimaker3";
const char* const kMarlin = "generic-dual-marlin";

// Both profiles and both modes on every model; the tower runs add the prime tower, the skirt,
// relative E, z-hop and a thicker first layer.
const Config kConfigs[] = {
    {"PlaqueUltimaker3Hatched", kPlaque, false, 0.3, kUm3, true, false, false, Shape::box, true},
    {"PlaqueUltimaker3Plain", kPlaque, false, 0.3, kUm3, false, false, false, Shape::box, true},
    {"PlaqueMarlinHatched", kPlaque, false, 0.3, kMarlin, true, false, false, Shape::box, true},
    {"PlaqueMarlinPlain", kPlaque, false, 0.3, kMarlin, false, false, false, Shape::box, true},
    {"CanUltimaker3Hatched", kCan, false, 0.2, kUm3, true, false, false, Shape::cylinder, true},
    {"CanMarlinPlain", kCan, false, 0.2, kMarlin, false, false, false, Shape::cylinder, true},
    {"GrailUltimaker3Plain", kGrail, true, 0.4, kUm3, false, false, false, Shape::other, false},
    // At 0.4 the goblet's lip is thinner than a line at its top, and at 0.2 mm layers (eq. 1's
    // a = A h / 2 = 0.16 mm) its white layers, moved in, leave nothing a wall can follow: walls
    // need a line's width (the thin-feature limitation noted on issue 13). 0.5 keeps it printable.
    {"GrailMarlinHatched", kGrail, true, 0.5, kMarlin, true, false, false, Shape::other, false},
    {"PlaqueUltimaker3TowerRelativeE", kPlaque, false, 0.3, kUm3, true, true, true, Shape::box, true},
    {"PlaqueMarlinTowerRelativeE", kPlaque, false, 0.3, kMarlin, true, true, true, Shape::box, true, true},
};

// Test names show the configuration's name, not its bytes.
void PrintTo(const Config& c, std::ostream* os) { *os << c.name; }

std::string mesh_path(const Config& c) { return c.shared ? test::shared_data(c.mesh) : test::project_data(c.mesh); }

std::string slice_args(const Config& c) {
  std::string a = "slice -q " + test::quoted(mesh_path(c)) + " --scale " + std::to_string(c.scale) + " --profile " +
                  c.profile + (c.hatching ? "" : " --no-hatching") + " --set layer_height=0.2 --set sampling=0.2";
  a += c.relative ? " --set first_layer_height=0.3 --set relative_extrusion=true --set z_hop=0.5"
                  : " --set first_layer_height=0.2";
  if (!c.tower) a += " --set prime_tower=false --set skirt_loops=0";
  if (c.light_in_first) a += " --set extruder0.colour=#f0f0eb --set extruder1.colour=#1e1e1e";
  return a;
}

std::string info_args(const Config& c) {
  return "info -q " + test::quoted(mesh_path(c)) + " --scale " + std::to_string(c.scale);
}

// The same configuration with --no-hatching, if it is one of kConfigs.
const Config* plain_twin(const Config& c) {
  for (const Config& o : kConfigs) {
    if (!o.hatching && o.mesh == c.mesh && o.scale == c.scale && std::string(o.profile) == c.profile &&
        o.tower == c.tower && o.relative == c.relative)
      return &o;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// Running hatch3d

struct CliResult {
  int code = -1;
  std::string out, err;
};

std::string safe_name(std::string s) {
  for (char& ch : s)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return s;
}

// `args` appended to the binary's path; stdout and stderr captured beside `stem`. With
// `one_cpu`, under `taskset -c 0` (TBB then runs one thread), if taskset is there.
CliResult run_hatch3d(const std::string& args, const std::string& stem, bool one_cpu = false) {
  const std::string out = stem + ".out", err = stem + ".err";
  const std::string prefix = one_cpu && std::system("taskset -c 0 true >/dev/null 2>&1") == 0 ? "taskset -c 0 " : "";
  const std::string command = prefix + std::string(HATCH3D_CLI) + " " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = test::slurp(out);
  r.err = test::slurp(err);
  std::error_code ec;
  fs::remove(out, ec);
  fs::remove(err, ec);
  return r;
}

// ---------------------------------------------------------------------------------------------
// The cache

std::uint64_t fnv(const std::string& s, std::uint64_t h = 14695981039346656037ull) {
  for (const char ch : s) h = (h ^ static_cast<unsigned char>(ch)) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

std::string file_stamp(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  const auto time = fs::last_write_time(p, ec);
  return p.string() + ":" + std::to_string(ec ? 0 : size) + ":" +
         std::to_string(ec ? 0 : static_cast<long long>(time.time_since_epoch().count())) + ";";
}

// Every file of a folder (the mesh and its textures and material files).
std::string folder_stamp(const fs::path& dir) {
  std::vector<std::string> parts;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file()) parts.push_back(file_stamp(it->path()));
  std::sort(parts.begin(), parts.end());
  std::string s;
  for (const auto& p : parts) s += p;
  return s;
}

fs::path cache_root() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return (ec ? fs::path(::testing::TempDir()) : exe.parent_path()) / "cli_gcode_cache";
}

// The folder for this binary; folders of earlier binaries are removed.
const fs::path& cache_dir() {
  static const fs::path dir = [] {
    // The binary, the image plugin it loads (build/lib/hatch3d), the profiles, gcode_read.py.
    const fs::path build = fs::path(HATCH3D_CLI).parent_path().parent_path().parent_path();
    const std::string stamp = file_stamp(HATCH3D_CLI) + folder_stamp(build / "lib" / "hatch3d") +
                              file_stamp(HATCH3D_GCODE_READ) + folder_stamp(test::project_data("profiles"));
    const fs::path root = cache_root();
    const fs::path here = root / hex(fnv(stamp));
    std::error_code ec;
    for (fs::directory_iterator it(root, ec), end; !ec && it != end; it.increment(ec)) {
      std::error_code ignored;
      if (it->path() != here) fs::remove_all(it->path(), ignored);
    }
    fs::create_directories(here, ec);
    return here;
  }();
  return dir;
}

std::string unique_suffix() {
  static int n = 0;
  return "." + std::to_string(::getpid()) + "." + std::to_string(n++);
}

// Writes `text` to `path` through a temporary and a rename, so readers see all or nothing.
void publish(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + unique_suffix() + ".part";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
}

// ---------------------------------------------------------------------------------------------
// What the G-code text says (the things gcoder does not report)

struct Bead {
  double x, y;  // bed coordinates of one end of an extruding move
  int tool;
  int layer;
  std::string feature;
};

struct Scan {
  long layer_count_header = -1;  // ;LAYER_COUNT:
  std::size_t layer_comments = 0;
  std::vector<int> tools_before_first_layer;      // T commands of the start code
  std::vector<std::vector<int>> tool_commands;    // per layer: the T commands in it
  std::vector<std::set<int>> extruding_tools;     // per layer
  std::vector<std::set<std::int64_t>> extruding_z_um;  // per layer: Z of its extruding moves
  std::vector<Bead> beads;
  double xy_min[2] = {INFINITY, INFINITY}, xy_max[2] = {-INFINITY, -INFINITY};  // every move from layer 0 on
  double z_max = -INFINITY;
  std::size_t malformed_words = 0;
  std::vector<std::string> malformed_examples;
  std::size_t z_descents = 0;
  std::size_t z_hop_returns = 0;  // descents that bring a z-hop back to its layer
  std::vector<std::string> z_descent_examples;
  double first_extrusion_z = NAN;
  double last_time_elapsed = NAN;
  std::size_t nonfinite_comments = 0;
  std::vector<std::string> nonfinite_comment_examples;
};

bool is_number(const std::string& s) {
  // What a firmware parses: an optional sign, digits, an optional point and digits.
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '-' || s[i] == '+')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  return digits > 0 && i == s.size() && std::isfinite(std::strtod(s.c_str(), nullptr));
}

bool has_nonfinite_token(const std::string& text) {
  std::string lower;
  for (const char ch : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const char* bad : {"nan", "inf"}) {
    for (auto at = lower.find(bad); at != std::string::npos; at = lower.find(bad, at + 1)) {
      const bool start = at == 0 || !std::isalpha(static_cast<unsigned char>(lower[at - 1]));
      const std::size_t end = at + 3;
      const bool stop = end >= lower.size() || !std::isalpha(static_cast<unsigned char>(lower[end])) ||
                        lower.compare(end, 5, "inity") == 0;
      if (start && stop) return true;
    }
  }
  return false;
}

Scan scan_gcode(const std::string& text, double z_hop) {
  Scan s;
  std::istringstream in(text);
  int layer = -1, tool = -1;
  std::string feature;
  bool relative_xyz = false, relative_e = false;
  double x = 0, y = 0, z = 0, e = 0;
  double floor_z = -INFINITY;  // the highest Z extruded at so far
  auto note = [](std::size_t& n, std::vector<std::string>& ex, const std::string& what) {
    if (ex.size() < 5) ex.push_back(what);
    ++n;
  };
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto semi = line.find(';');
    const std::string comment = semi == std::string::npos ? "" : line.substr(semi + 1);
    const std::string code = line.substr(0, semi);
    if (!comment.empty()) {
      if (comment.rfind("LAYER_COUNT:", 0) == 0) {
        s.layer_count_header = std::strtol(comment.c_str() + 12, nullptr, 10);
      } else if (comment.rfind("LAYER:", 0) == 0) {
        layer = static_cast<int>(std::strtol(comment.c_str() + 6, nullptr, 10));
        ++s.layer_comments;
        if (layer >= 0 && static_cast<std::size_t>(layer) >= s.tool_commands.size()) {
          s.tool_commands.resize(static_cast<std::size_t>(layer) + 1);
          s.extruding_tools.resize(static_cast<std::size_t>(layer) + 1);
          s.extruding_z_um.resize(static_cast<std::size_t>(layer) + 1);
        }
      } else if (comment.rfind("TYPE:", 0) == 0) {
        feature = test::feature_of_type(comment.substr(5));
      } else if (comment.rfind("TIME_ELAPSED:", 0) == 0) {
        s.last_time_elapsed = std::strtod(comment.c_str() + 13, nullptr);
      }
      // Settings are echoed as comments ("infill_density = 10"): only other comments count.
      if (comment.rfind("SETTING ", 0) != 0 && comment.rfind("Source:", 0) != 0 && has_nonfinite_token(comment))
        note(s.nonfinite_comments, s.nonfinite_comment_examples, std::to_string(line_no) + ": " + line);
    }
    std::istringstream words(code);
    std::string command;
    if (!(words >> command)) continue;
    for (char& ch : command) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    std::map<char, double> w;
    for (std::string word; words >> word;) {
      const char letter = static_cast<char>(std::toupper(static_cast<unsigned char>(word[0])));
      const std::string value = word.substr(1);
      if (!std::isalpha(static_cast<unsigned char>(letter)) || !is_number(value)) {
        note(s.malformed_words, s.malformed_examples, std::to_string(line_no) + ": " + line);
        continue;
      }
      w[letter] = std::strtod(value.c_str(), nullptr);
    }
    if (command.size() >= 2 && command[0] == 'T' && std::isdigit(static_cast<unsigned char>(command[1]))) {
      if (!is_number(command.substr(1))) note(s.malformed_words, s.malformed_examples, std::to_string(line_no) + ": " + line);
      tool = std::atoi(command.c_str() + 1);
      if (layer < 0) {
        s.tools_before_first_layer.push_back(tool);
      } else {
        s.tool_commands[static_cast<std::size_t>(layer)].push_back(tool);
      }
      continue;
    }
    if (command == "G90") relative_xyz = false;
    if (command == "G91") relative_xyz = true;
    if (command == "M82") relative_e = false;
    if (command == "M83") relative_e = true;
    if (command == "G92") {
      if (w.count('X')) x = w['X'];
      if (w.count('Y')) y = w['Y'];
      if (w.count('Z')) z = w['Z'];
      if (w.count('E')) e = w['E'];
      continue;
    }
    if (command == "G28") {
      const bool all = !w.count('X') && !w.count('Y') && !w.count('Z');
      if (all || w.count('X')) x = 0;
      if (all || w.count('Y')) y = 0;
      if (all || w.count('Z')) z = 0;
      continue;
    }
    if (command != "G0" && command != "G1") continue;
    const double nx = w.count('X') ? (relative_xyz ? x + w['X'] : w['X']) : x;
    const double ny = w.count('Y') ? (relative_xyz ? y + w['Y'] : w['Y']) : y;
    const double nz = w.count('Z') ? (relative_xyz ? z + w['Z'] : w['Z']) : z;
    double de = 0;
    if (w.count('E')) {
      de = relative_e || relative_xyz ? w['E'] : w['E'] - e;
      e = relative_e || relative_xyz ? e + w['E'] : w['E'];
    }
    const bool moves_xy = nx != x || ny != y;
    const bool extruding = command == "G1" && de > 0 && moves_xy;
    if (layer >= 0) {
      // Z from the first layer on: up only, except that a z-hop comes back to the layer.
      if (nz < z) {
        const bool after_first_extrusion = std::isfinite(floor_z);
        const bool hop_return = z_hop > 0 && std::abs(nz - floor_z) <= kRound && z <= floor_z + z_hop + kRound;
        if (after_first_extrusion && hop_return) ++s.z_hop_returns;
        if (after_first_extrusion && !hop_return) {
          note(s.z_descents, s.z_descent_examples,
               "line " + std::to_string(line_no) + " (layer " + std::to_string(layer) + "): Z " + std::to_string(z) +
                   " -> " + std::to_string(nz) + ": " + line);
        }
      }
      if (moves_xy) {
        s.xy_min[0] = std::min(s.xy_min[0], nx), s.xy_max[0] = std::max(s.xy_max[0], nx);
        s.xy_min[1] = std::min(s.xy_min[1], ny), s.xy_max[1] = std::max(s.xy_max[1], ny);
      }
      s.z_max = std::max(s.z_max, nz);
      if (extruding) {
        if (!std::isfinite(s.first_extrusion_z)) s.first_extrusion_z = nz;
        if (nz < floor_z - kRound) {
          note(s.z_descents, s.z_descent_examples,
               "line " + std::to_string(line_no) + ": extrudes at Z " + std::to_string(nz) + " below Z " +
                   std::to_string(floor_z) + " printed before");
        }
        floor_z = std::max(floor_z, nz);
        const auto li = static_cast<std::size_t>(layer);
        s.extruding_tools[li].insert(tool);
        s.extruding_z_um[li].insert(std::llround(nz * 1000));
        s.beads.push_back({x, y, tool, layer, feature});
        s.beads.push_back({nx, ny, tool, layer, feature});
      }
    }
    x = nx, y = ny, z = nz;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// One sliced configuration: the report, gcoder's reading, the scan, the mesh as loaded

struct Sliced {
  bool ok = false;
  std::string failure;  // why not
  std::string gcode_path;
  json report, gcoder, info;
  Scan scan;
};

double setting(const json& report, const std::string& key) {
  const json& v = report.at("settings").at(key);
  return v.is_string() ? std::stod(v.get<std::string>()) : v.get<double>();
}

bool flag(const json& report, const std::string& key) { return report.at("settings").at(key).get<std::string>() == "true"; }

std::optional<json> read_json(const fs::path& p) {
  if (!fs::exists(p)) return std::nullopt;
  try {
    return json::parse(test::slurp(p.string()));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

const Sliced& sliced(const Config& c) {
  static std::map<std::string, Sliced> memo;  // in this process
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  const std::string args = slice_args(c);
  if (auto it = memo.find(args); it != memo.end()) return it->second;
  Sliced& s = memo[args];
  const fs::path dir = cache_dir();
  const std::string key = hex(fnv(args + folder_stamp(fs::path(mesh_path(c)).parent_path())));
  const fs::path gcode = dir / (key + ".gcode"), report = dir / (key + ".report.json"),
                 gcoder = dir / (key + ".gcoder.json"), info = dir / (key + ".info.json");
  s.gcode_path = gcode.string();

  // The slice: G-code and report renamed into place in that order, so the report says both are there.
  if (!fs::exists(report)) {
    const std::string tmp = (dir / key).string() + unique_suffix();
    const CliResult r = run_hatch3d(args + " -o '" + tmp + ".gcode' --report '" + tmp + ".json'", tmp);
    if (r.code != 0) {
      s.failure = "hatch3d " + args + " exited with " + std::to_string(r.code) + ": " + r.err;
      return s;
    }
    std::error_code ec;
    fs::rename(tmp + ".gcode", gcode, ec);
    if (!ec) fs::rename(tmp + ".json", report, ec);
    if (ec) {
      s.failure = "cannot move the slice into the cache: " + ec.message();
      return s;
    }
  }
  const auto rep = read_json(report);
  if (!rep) {
    s.failure = "unreadable report " + report.string();
    return s;
  }
  s.report = *rep;

  // gcoder's reading, from a link of our own (gcode_read.py's outputs sit beside its input).
  if (auto g = read_json(gcoder)) {
    s.gcoder = *g;
  } else {
    const fs::path link = gcode.string() + unique_suffix() + ".gcode";
    std::error_code ec;
    fs::create_hard_link(gcode, link, ec);
    if (ec) fs::copy_file(gcode, link, ec);
    s.gcoder = test::read_gcode(link.string());
    fs::remove(link, ec);
    fs::remove(link.string() + ".json", ec);
    fs::remove(link.string() + ".err", ec);
    if (s.gcoder.empty()) {
      s.failure = "gcoder could not read " + gcode.string();
      return s;
    }
    publish(gcoder, s.gcoder.dump());
  }

  // The mesh as hatch3d places it (same mesh options as the slice).
  if (auto m = read_json(info)) {
    s.info = *m;
  } else {
    const std::string tmp = (dir / key).string() + unique_suffix();
    const CliResult r = run_hatch3d(info_args(c), tmp);
    if (r.code != 0) {
      s.failure = "hatch3d " + info_args(c) + " exited with " + std::to_string(r.code) + ": " + r.err;
      return s;
    }
    s.info = json::parse(r.out);
    publish(info, r.out);
  }

  s.scan = scan_gcode(test::slurp(gcode.string()), setting(s.report, "z_hop"));
  s.ok = true;
  return s;
}

// ---------------------------------------------------------------------------------------------
// Fixtures: every configuration; those without tower and skirt; the hatched ones

std::string param_name(const ::testing::TestParamInfo<Config>& info) { return info.param.name; }

class CliGcodeRun : public ::testing::TestWithParam<Config> {
 protected:
  // The slice of this test's configuration (skips when a shared model is missing).
  const Sliced* get() {
    const Config& c = GetParam();
    if (c.shared && !fs::exists(mesh_path(c))) {
      skipped_ = true;
      return nullptr;
    }
    if (!test::printrun_available()) return nullptr;
    const Sliced& s = sliced(c);
    EXPECT_TRUE(s.ok) << s.failure;
    return s.ok ? &s : nullptr;
  }
  bool skipped_ = false;
};

#define GET_SLICE(s)                                                             \
  HATCH3D_REQUIRE_PRINTRUN();                                                    \
  const Sliced* s = get();                                                       \
  if (skipped_) GTEST_SKIP() << "not found: " << mesh_path(GetParam());          \
  ASSERT_NE(s, nullptr)

class CliGcodeShapeRun : public CliGcodeRun {};
class CliGcodeHatchedRun : public CliGcodeRun {};

std::vector<Config> configs_where(bool (*keep)(const Config&)) {
  std::vector<Config> v;
  for (const Config& c : kConfigs)
    if (keep(c)) v.push_back(c);
  return v;
}

// The machine as the run used it (from the report's settings, as pipeline::machine builds it).
struct Bed {
  double lo[3], hi[3];       // build volume, bed coordinates
  double origin[2];          // where the model's (0, 0) goes
  double offset[2][2];       // per tool: the nozzle offset subtracted from its coordinates
};

Bed bed_of(const json& r) {
  Bed b{};
  const double w = setting(r, "machine_width"), d = setting(r, "machine_depth"), h = setting(r, "machine_height");
  const bool centred = flag(r, "machine_origin_at_center");
  b.lo[0] = centred ? -w / 2 : 0, b.hi[0] = b.lo[0] + w;
  b.lo[1] = centred ? -d / 2 : 0, b.hi[1] = b.lo[1] + d;
  b.lo[2] = 0, b.hi[2] = h;
  b.origin[0] = (centred ? 0 : w / 2) + setting(r, "object_x");
  b.origin[1] = (centred ? 0 : d / 2) + setting(r, "object_y");
  const bool apply = flag(r, "apply_nozzle_offsets");
  for (int t = 0; t < 2; ++t) {
    b.offset[t][0] = apply ? setting(r, "extruder" + std::to_string(t) + ".offset_x") : 0;
    b.offset[t][1] = apply ? setting(r, "extruder" + std::to_string(t) + ".offset_y") : 0;
  }
  return b;
}

// The extruder of the darker filament: its luminance from the settings' sRGB colour (Rec. 709).
int dark_extruder(const json& r) {
  const auto luminance = [&](int t) {
    const std::string hex = r.at("settings").at("extruder" + std::to_string(t) + ".colour").get<std::string>();
    double y = 0;
    const double weight[3] = {0.2126, 0.7152, 0.0722};
    for (int k = 0; k < 3; ++k) {
      const double c = std::stoi(hex.substr(1 + 2 * k, 2), nullptr, 16) / 255.0;
      y += weight[k] * (c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
    return y;
  };
  return luminance(0) < luminance(1) ? 0 : 1;
}

// The tool that prints layer i: colour by parity (first_layer_colour), black by the darker
// filament.
int tool_of_layer(const json& r, std::size_t i) {
  const bool even_black = r.at("settings").at("first_layer_colour").get<std::string>() == "black";
  const bool black = (i % 2 == 0) == even_black;
  return black ? dark_extruder(r) : 1 - dark_extruder(r);
}

// How far the outer wall's centre line may lie outside (grow) or inside (shrink) the model's
// outline, from the settings. The hatched outline is the slice outline displaced per point by
// Δ = C + (Δv − C) + k (Δd − C) (DESIGN.md eq. 1-2) with |Δv − C| ≤ a and
// |Δd − C| ≤ ½ h tan θmax (zero where the faces are vertical); a corner moves at most b·Δ
// (beyond that it is bevelled at b·Δ), and the outer wall runs w/2 inside it; everything else
// lies inside the outer wall. Without hatching Δ = 0. An inset moves a straight edge by exactly
// its depth and a corner of turning angle θ by depth / cos(θ/2): the shrink side allows
// corners up to about 50° (factor 1.1) at the extremes.
struct Tolerance {
  double grow = 0;    // largest outward distance of a bead centre from the model
  double shrink = 0;  // largest inward distance of the print's extent from the model's
  std::string why;
};

Tolerance tolerance(const json& r, const Config& c) {
  const double w = setting(r, "line_width");
  const double h = std::max(setting(r, "layer_height"), setting(r, "first_layer_height"));
  Tolerance t;
  std::ostringstream why;
  // Sloped sides: the model's extent between two slicing planes lies up to h/2 tan(theta) beyond
  // the nearest plane's outline (theta up to theta_max; steeper parts are ledges, not sides).
  const double between_planes = c.vertical_sides ? 0 : 0.5 * h * std::tan(setting(r, "max_slope") * kPi / 180);
  if (!r.at("hatching").get<bool>()) {
    t.grow = -w / 2 + kRound;
    t.shrink = 1.1 * w / 2 + between_planes + kRound;
    why << "no hatching: outer wall centre w/2 = " << w / 2 << " mm inside the outline";
    if (between_planes > 0) why << ", sloped sides up to h/2·tan θmax = " << between_planes << " mm between planes";
  } else {
    EXPECT_EQ(r.at("settings").at("sag_table").get<std::string>(), "") << "the bound assumes the linear sag model";
    const double C = setting(r, "static_offset");
    const double a = flag(r, "vertical_hatching") ? 0.5 * setting(r, "sag_ratio") * h : 0;  // a = A h / 2
    const double k = flag(r, "diagonal_hatching") ? setting(r, "diagonal_weight") : 0;
    const double diag = c.vertical_sides ? 0 : k * 0.5 * h * std::tan(setting(r, "max_slope") * kPi / 180);
    const double b = setting(r, "bevel_ratio");
    const double most = C + a + diag, least = C - a - diag;
    t.grow = b * std::max(most, 0.0) - w / 2 + kRound;
    t.shrink = 1.1 * (w / 2 - std::min(least, w / 2)) + between_planes + kRound;
    why << "hatched: offsets " << least << ".." << most << " mm (C " << C << ", a " << a << ", k·h/2·tan θmax " << diag
        << "), bevel ratio " << b << ", outer wall w/2 = " << w / 2 << " mm inside";
  }
  t.why = why.str();
  return t;
}

// ---------------------------------------------------------------------------------------------
// Layers

TEST_P(CliGcodeRun, LayerCountOfGcoderEqualsReportAndHeaderAndCoversTheModel) {
  GET_SLICE(s);
  const long report_layers = s->report.at("layers").get<long>();
  const long gcoder_layers = s->gcoder.at("layers").get<long>();
  EXPECT_EQ(s->scan.layer_count_header, report_layers) << ";LAYER_COUNT: against the report's layers";
  EXPECT_EQ(static_cast<long>(s->scan.layer_comments), report_layers) << ";LAYER:n comments";
  std::size_t empty = 0;
  for (const auto& tools : s->scan.extruding_tools) empty += tools.empty() ? 1 : 0;
  EXPECT_EQ(gcoder_layers, report_layers)
      << "gcoder (a host program) sees " << gcoder_layers << " layers that print, the report and ;LAYER_COUNT: say "
      << report_layers << "; " << empty << " ;LAYER: blocks extrude nothing";
  // The layers reach the model's top: the last one's top within half a layer of it. (Layers at
  // the top too thin for a bead are left out of the file: the goblet's rim at this scale.)
  if (!GetParam().vertical_sides) return;
  const double height = s->info.at("bbox_mm").at("max")[2].get<double>() - s->info.at("bbox_mm").at("min")[2].get<double>();
  const double h = setting(s->report, "layer_height"), first = setting(s->report, "first_layer_height");
  const double top = first + static_cast<double>(report_layers - 1) * h;
  EXPECT_NEAR(top, height, h / 2 + 1e-9) << report_layers << " layers for a " << height << " mm tall model";
}

TEST_P(CliGcodeRun, FirstLayerIsAtTheFirstLayerHeightAndEachLayerOneLayerHigher) {
  GET_SLICE(s);
  const double h = setting(s->report, "layer_height"), first = setting(s->report, "first_layer_height");
  const auto& z = s->gcoder.at("extrusion_z");
  ASSERT_FALSE(z.empty());
  EXPECT_NEAR(z[0].get<double>(), first, 1e-9) << "gcoder's first extrusion height";
  EXPECT_NEAR(s->scan.first_extrusion_z, first, 1e-9);
  for (std::size_t i = 1; i < z.size(); ++i) {
    EXPECT_NEAR(z[i].get<double>() - z[i - 1].get<double>(), h, kRound) << "gcoder's extrusion heights " << i - 1 << ", " << i;
  }
  // Each layer block extrudes at one height: the first layer's plus i layer heights.
  for (std::size_t i = 0; i < s->scan.extruding_z_um.size(); ++i) {
    const auto& zs = s->scan.extruding_z_um[i];
    if (zs.empty()) continue;
    EXPECT_EQ(zs.size(), 1u) << "layer " << i << " extrudes at " << zs.size() << " heights";
    EXPECT_EQ(*zs.begin(), std::llround((first + static_cast<double>(i) * h) * 1000)) << "layer " << i;
  }
}

TEST_P(CliGcodeRun, ZNeverDecreasesExceptAZHopComingBack) {
  GET_SLICE(s);
  std::string examples;
  for (const auto& e : s->scan.z_descent_examples) examples += "\n  " + e;
  EXPECT_EQ(s->scan.z_descents, 0u) << "Z goes down after the first layer started printing:" << examples;
  const Bed bed = bed_of(s->report);
  EXPECT_LE(s->scan.z_max, bed.hi[2]) << "above the build volume";
  if (setting(s->report, "z_hop") > 0) {
    EXPECT_GT(s->scan.z_hop_returns, 0u) << "z-hop is on but never used";
  }
}

// ---------------------------------------------------------------------------------------------
// Tools

TEST_P(CliGcodeRun, ToolAlternatesByLayerColourWithOneToolChangePerLayer) {
  GET_SLICE(s);
  const Scan& sc = s->scan;
  const json& r = s->report;
  // The start code selects the first layer's tool, once.
  EXPECT_EQ(sc.tools_before_first_layer, std::vector<int>{tool_of_layer(r, 0)}) << "T commands before ;LAYER:0";
  std::size_t printing = 0;
  for (std::size_t i = 0; i < sc.extruding_tools.size(); ++i) {
    const int tool = tool_of_layer(r, i);
    if (sc.extruding_tools[i].empty()) {
      EXPECT_TRUE(sc.tool_commands[i].empty()) << "layer " << i << " prints nothing but changes tool";
      continue;
    }
    ++printing;
    EXPECT_EQ(sc.extruding_tools[i], std::set<int>{tool}) << "layer " << i << " (colour by parity)";
    // Exactly one change, to this layer's tool, in every printing layer after the first.
    const std::vector<int> expected = i == 0 ? std::vector<int>{} : std::vector<int>{tool};
    EXPECT_EQ(sc.tool_commands[i], expected) << "T commands in layer " << i;
  }
  ASSERT_GT(printing, 0u);
  // gcoder's reading: one tool per extrusion height, alternating; T commands in all.
  const auto& runs = s->gcoder.at("extrusion_tools");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    ASSERT_EQ(runs[k].size(), 1u) << "gcoder: several tools extrude at height " << s->gcoder["extrusion_z"][k];
    if (k > 0) {
      EXPECT_NE(runs[k][0], runs[k - 1][0]) << "gcoder: the same tool at heights " << k - 1 << " and " << k;
    }
  }
  EXPECT_EQ(runs.size(), printing);
  std::size_t t_commands = 0;
  for (const auto& [name, n] : s->gcoder.at("counts").at("T").items()) t_commands += n.get<std::size_t>();
  EXPECT_EQ(t_commands, printing) << "gcoder's T commands: the start code's and one per change";
  EXPECT_EQ(r.at("tool_changes").get<std::size_t>(), printing - 1) << "the report's tool changes";
}

// ---------------------------------------------------------------------------------------------
// Filament

TEST_P(CliGcodeRun, FilamentPerExtruderFromGcoderEqualsTheReport) {
  GET_SLICE(s);
  const json& r = s->report;
  EXPECT_EQ(s->gcoder.at("counts").at(GetParam().relative ? "M83" : "M82"), 1) << "extrusion mode declared once";
  EXPECT_EQ(s->gcoder.at("counts").at(GetParam().relative ? "M82" : "M83"), 0);
  ASSERT_EQ(r.at("extruders").size(), 2u);
  const auto& per_tool = s->gcoder.at("filament_mm_per_tool");
  ASSERT_GE(per_tool.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    const json& x = r["extruders"][t];
    const double reported = x.at("filament_mm").get<double>();
    const double read = per_tool[t].get<double>();
    EXPECT_GT(reported, 0) << "extruder " << t << " prints nothing";
    EXPECT_NEAR(read, reported, 0.005 * reported) << "extruder " << t << ": gcoder against the report";
    const double d = setting(r, "extruder" + std::to_string(t) + ".filament_diameter");
    EXPECT_NEAR(x.at("filament_mm3").get<double>(), reported * kPi * d * d / 4, 1e-6 * reported) << "extruder " << t;
    EXPECT_EQ(x.at("colour").get<std::string>(), static_cast<int>(t) == dark_extruder(r) ? "black" : "white");
    EXPECT_EQ(x.at("filament_colour"), r.at("settings").at("extruder" + std::to_string(t) + ".colour"));
  }
  // The header promises the same amounts.
  const json& header = s->gcoder.at("header");
  if (r.at("settings").at("gcode_flavour") == "griffin") {
    for (std::size_t t = 0; t < 2; ++t) {
      const std::string key = "EXTRUDER_TRAIN." + std::to_string(t) + ".MATERIAL.VOLUME_USED";
      ASSERT_TRUE(header.contains(key)) << key;
      EXPECT_EQ(std::stol(header[key].get<std::string>()), std::lround(r["extruders"][t]["filament_mm3"].get<double>())) << key;
    }
  } else {
    ASSERT_TRUE(header.contains("Filament used"));
    std::istringstream in(header["Filament used"].get<std::string>());
    for (std::size_t t = 0; t < 2; ++t) {
      double metres = NAN;
      char unit = 0, comma = 0;
      in >> metres >> unit;
      if (t == 0) in >> comma;
      EXPECT_EQ(unit, 'm');
      EXPECT_NEAR(metres * 1000, r["extruders"][t]["filament_mm"].get<double>(), 0.01) << ";Filament used: tool " << t;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Where the print is

TEST_P(CliGcodeRun, EveryMoveLiesInsideTheBuildVolume) {
  GET_SLICE(s);
  const Bed bed = bed_of(s->report);
  const json& g = s->gcoder;
  // gcoder's extent of the extruding moves.
  EXPECT_GE(g["bbox_x"][0].get<double>(), bed.lo[0]);
  EXPECT_LE(g["bbox_x"][1].get<double>(), bed.hi[0]);
  EXPECT_GE(g["bbox_y"][0].get<double>(), bed.lo[1]);
  EXPECT_LE(g["bbox_y"][1].get<double>(), bed.hi[1]);
  // Every X/Y from the first layer on, travel included.
  for (int a = 0; a < 2; ++a) {
    EXPECT_GE(s->scan.xy_min[a], bed.lo[a]) << "axis " << a;
    EXPECT_LE(s->scan.xy_max[a], bed.hi[a]) << "axis " << a;
  }
  EXPECT_GT(s->scan.first_extrusion_z, 0);
  EXPECT_LE(s->scan.z_max, bed.hi[2]);
}

INSTANTIATE_TEST_SUITE_P(Slices, CliGcodeRun, ::testing::ValuesIn(kConfigs), param_name);

// The model's box in bed coordinates for tool t.
std::array<double, 4> model_box_on_bed(const json& info, const Bed& bed, int t) {
  const json& b = info.at("bbox_mm");
  return {b["min"][0].get<double>() + bed.origin[0] - bed.offset[t][0], b["min"][1].get<double>() + bed.origin[1] - bed.offset[t][1],
          b["max"][0].get<double>() + bed.origin[0] - bed.offset[t][0], b["max"][1].get<double>() + bed.origin[1] - bed.offset[t][1]};
}

TEST_P(CliGcodeShapeRun, ExtrusionBoundingBoxIsTheModelsOnTheBedWithinTheHatchingOffsets) {
  GET_SLICE(s);
  const Bed bed = bed_of(s->report);
  const Tolerance tol = tolerance(s->report, GetParam());
  // Both tools print layers from bottom to top: the extent is the union of the model's box placed
  // for each tool (the right nozzle's coordinates are shifted by minus its offset).
  const auto t0 = model_box_on_bed(s->info, bed, 0), t1 = model_box_on_bed(s->info, bed, 1);
  const double expected[4] = {std::min(t0[0], t1[0]), std::min(t0[1], t1[1]), std::max(t0[2], t1[2]), std::max(t0[3], t1[3])};
  const json& g = s->gcoder;
  const double read[4] = {g["bbox_x"][0].get<double>(), g["bbox_y"][0].get<double>(), g["bbox_x"][1].get<double>(),
                          g["bbox_y"][1].get<double>()};
  const char* side[4] = {"min x", "min y", "max x", "max y"};
  for (int i = 0; i < 4; ++i) {
    const double outward = i < 2 ? expected[i] - read[i] : read[i] - expected[i];
    EXPECT_LE(outward, tol.grow) << side[i] << " of the extruding moves: " << read[i] << ", " << outward
                                 << " mm outside the model's edge at " << expected[i] << "; allowed: at most " << tol.grow
                                 << " mm outside (negative: inside) (" << tol.why << ")";
    EXPECT_GE(outward, -tol.shrink) << side[i] << " of the extruding moves: " << read[i] << ", " << -outward
                                    << " mm inside the model's edge at " << expected[i] << "; allowed: at most "
                                    << tol.shrink << " mm inside (" << tol.why << ")";
  }
  // The report and the header say what gcoder read.
  const json& box = s->report.at("bounding_box_mm");
  EXPECT_NEAR(box["min"][0].get<double>(), read[0], kRound);
  EXPECT_NEAR(box["min"][1].get<double>(), read[1], kRound);
  EXPECT_NEAR(box["max"][0].get<double>(), read[2], kRound);
  EXPECT_NEAR(box["max"][1].get<double>(), read[3], kRound);
  const json& header = g.at("header");
  const bool griffin = header.value("FLAVOR", "") == "Griffin";
  const char* keys[4] = {"MINX", "MINY", "MAXX", "MAXY"};
  const char* gkeys[4] = {"PRINT.SIZE.MIN.X", "PRINT.SIZE.MIN.Y", "PRINT.SIZE.MAX.X", "PRINT.SIZE.MAX.Y"};
  for (int i = 0; i < 4; ++i) {
    const std::string key = griffin ? gkeys[i] : keys[i];
    ASSERT_TRUE(header.contains(key)) << key;
    EXPECT_NEAR(std::stod(header[key].get<std::string>()), read[i], kRound) << key;
  }
}

// The per-point form of the same bound, per tool: every bead centre inside the model's shape
// (the plaque's box, the can's disc, the grail's box) grown by the largest outward offset.
// A bounding box only sees the extremes; this sees a wall or skin line that leaves the
// model anywhere along its outline.
TEST_P(CliGcodeShapeRun, EveryBeadLiesInsideTheModelGrownByTheLargestHatchingOffset) {
  GET_SLICE(s);
  const Config& c = GetParam();
  const Bed bed = bed_of(s->report);
  const Tolerance tol = tolerance(s->report, c);
  const json& b = s->info.at("bbox_mm");
  const double lo[2] = {b["min"][0].get<double>(), b["min"][1].get<double>()};
  const double hi[2] = {b["max"][0].get<double>(), b["max"][1].get<double>()};
  const double radius = 0.5 * (hi[0] - lo[0]);
  const double centre[2] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])};
  std::size_t outside = 0;
  double worst = -INFINITY;
  const Bead* worst_bead = nullptr;
  std::map<std::string, std::size_t> by_feature;
  for (const Bead& p : s->scan.beads) {
    ASSERT_TRUE(p.tool == 0 || p.tool == 1) << "tool " << p.tool;
    const double q[2] = {p.x - bed.origin[0] + bed.offset[p.tool][0], p.y - bed.origin[1] + bed.offset[p.tool][1]};
    double beyond;  // distance outside the model's shape (negative: inside)
    if (c.shape == Shape::cylinder) {
      beyond = std::hypot(q[0] - centre[0], q[1] - centre[1]) - radius;
    } else {
      beyond = std::max({lo[0] - q[0], q[0] - hi[0], lo[1] - q[1], q[1] - hi[1]});
    }
    if (beyond > tol.grow) {
      ++outside;
      ++by_feature[p.feature];
    }
    if (beyond > worst) worst = beyond, worst_bead = &p;
  }
  ASSERT_NE(worst_bead, nullptr) << "nothing extruded";
  std::string features;
  for (const auto& [f, n] : by_feature) features += " " + f + " " + std::to_string(n);
  EXPECT_EQ(outside, 0u) << outside << " of " << s->scan.beads.size() << " bead ends lie more than " << tol.grow
                         << " mm outside the model (" << tol.why << "); by feature:" << features << "; worst "
                         << worst << " mm outside, layer " << worst_bead->layer << " " << worst_bead->feature << " T"
                         << worst_bead->tool << " at bed (" << worst_bead->x << ", " << worst_bead->y << ")";
}

INSTANTIATE_TEST_SUITE_P(Slices, CliGcodeShapeRun,
                         ::testing::ValuesIn(configs_where([](const Config& c) { return !c.tower; })), param_name);

// ---------------------------------------------------------------------------------------------
// Numbers

TEST_P(CliGcodeRun, NoNaNOrInfinityAnywhereInTheFile) {
  GET_SLICE(s);
  EXPECT_EQ(s->gcoder.at("nan_words").get<int>(), 0) << "gcoder's reading";
  std::string examples;
  for (const auto& e : s->scan.malformed_examples) examples += "\n  " + e;
  EXPECT_EQ(s->scan.malformed_words, 0u) << "words that are not a letter and a finite decimal number:" << examples;
  examples.clear();
  for (const auto& e : s->scan.nonfinite_comment_examples) examples += "\n  " + e;
  EXPECT_EQ(s->scan.nonfinite_comments, 0u) << "comments with nan or inf:" << examples;
  for (const auto& [key, value] : s->gcoder.at("header").items()) {
    if (key == "Source" || key == "FLAVOR" || key.find("NAME") != std::string::npos || key == "SLICE_UUID") continue;
    EXPECT_FALSE(has_nonfinite_token(value.get<std::string>())) << key << ":" << value;
  }
}

// ---------------------------------------------------------------------------------------------
// Time estimate

TEST_P(CliGcodeHatchedRun, ReportTimeWithoutHatchingAgreesWithTheIncreaseAndThePlainPrint) {
  GET_SLICE(s);
  const json& r = s->report;
  ASSERT_TRUE(r.contains("without_hatching")) << "a hatched run's report holds the estimate without hatching";
  ASSERT_TRUE(r.contains("time_increase_from_hatching"));
  const double hatched = r.at("estimated_time_s").get<double>();
  const double plain = r.at("without_hatching").at("estimated_time_s").get<double>();
  const double increase = r.at("time_increase_from_hatching").get<double>();
  ASSERT_TRUE(std::isfinite(hatched) && hatched > 0) << hatched;
  ASSERT_TRUE(std::isfinite(plain) && plain > 0) << plain;
  EXPECT_NEAR(increase, hatched / plain - 1, 1e-9) << "increase against the two estimates";
  EXPECT_NEAR(hatched, plain * (1 + increase), 1e-6 * hatched);
  // The file's own clock agrees with the report.
  EXPECT_NEAR(s->scan.last_time_elapsed, hatched, 1e-5 * hatched + 1e-6) << "the last ;TIME_ELAPSED:";
  const json& header = s->gcoder.at("header");
  const std::string key = header.contains("PRINT.TIME") ? "PRINT.TIME" : "TIME";
  ASSERT_TRUE(header.contains(key)) << key;
  EXPECT_EQ(std::stol(header[key].get<std::string>()), std::lround(hatched)) << key;
  // The estimate "without hatching" is the estimate of the print --no-hatching makes.
  if (const Config* twin = plain_twin(GetParam())) {
    const Sliced& p = sliced(*twin);
    ASSERT_TRUE(p.ok) << p.failure;
    EXPECT_NEAR(plain, p.report.at("estimated_time_s").get<double>(), 1e-9 * plain)
        << "the report's without_hatching against the --no-hatching run (" << twin->name << ")";
    EXPECT_FALSE(p.report.contains("without_hatching")) << "a plain run has nothing to compare with";
  }
}

INSTANTIATE_TEST_SUITE_P(Slices, CliGcodeHatchedRun,
                         ::testing::ValuesIn(configs_where([](const Config& c) { return c.hatching; })), param_name);

// ---------------------------------------------------------------------------------------------
// Determinism (fresh runs, no cache)

TEST(CliGcode, SameInputGivesByteIdenticalGcodeAndReport) {
  const Config& c = kConfigs[8];  // the plaque on the Ultimaker 3 with tower, skirt, relative E, z-hop
  ASSERT_STREQ(c.name, "PlaqueUltimaker3TowerRelativeE");
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  std::string texts[2];
  json reports[2];
  for (int i = 0; i < 2; ++i) {
    const std::string stem = dir + "/run" + std::to_string(i);
    // The second run on one CPU: TBB's one thread, so thread scheduling cannot change the output.
    const CliResult r = run_hatch3d(slice_args(c) + " -o '" + stem + ".gcode' --report '" + stem + ".json'", stem, i == 1);
    ASSERT_EQ(r.code, 0) << r.err;
    texts[i] = test::slurp(stem + ".gcode");
    reports[i] = json::parse(test::slurp(stem + ".json"));
    reports[i].erase("runtime_s");
    reports[i].erase("gcode");
  }
  ASSERT_GT(texts[0].size(), 1000u);
  if (texts[0] != texts[1]) {
    std::size_t at = 0;
    while (at < texts[0].size() && at < texts[1].size() && texts[0][at] == texts[1][at]) ++at;
    const std::size_t line = static_cast<std::size_t>(std::count(texts[0].begin(), texts[0].begin() + static_cast<long>(at), '\n')) + 1;
    ADD_FAILURE() << "the two G-code files differ from line " << line << ": '" << texts[0].substr(at, 60) << "' against '"
                  << texts[1].substr(at, 60) << "'";
  }
  EXPECT_EQ(reports[0], reports[1]) << "reports differ (runtime and output path aside)";
}

// ---------------------------------------------------------------------------------------------
// Refusals (fresh runs, no cache)

std::vector<std::string> folder_listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `args -o OUT --report REP` twice, once without OUT and once with an OUT from before, and
// expects exit code 2, one line `error: <names>: ...` on stderr, nothing on stdout, no G-code,
// no report and no temporary left, and the earlier OUT as it was.
void expect_refused(const std::string& args, const std::string& names, const std::string& dir, bool twice = true) {
  SCOPED_TRACE(args);
  fs::create_directories(dir);
  const std::string out = dir + "/out.gcode", report = dir + "/out.json";
  for (int existing = twice ? 0 : 1; existing < 2; ++existing) {
    SCOPED_TRACE(existing ? "with an earlier out.gcode" : "without an earlier out.gcode");
    const std::string before = "; an earlier print\nG1 X1 Y1\n";
    if (existing) std::ofstream(out, std::ios::binary) << before;
    const auto listing = folder_listing(dir);
    const fs::path stem = fs::path(dir).parent_path() / (fs::path(dir).filename().string() + "_run");
    const CliResult r = run_hatch3d(args + " -o '" + out + "' --report '" + report + "'", stem.string());
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("error: " + names + ": ", 0), 0u) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_EQ(folder_listing(dir), listing) << "files appeared or went in " << dir;
    EXPECT_FALSE(fs::exists(report)) << "a report was written";
    if (existing) {
      EXPECT_EQ(test::slurp(out), before) << "the earlier out.gcode was changed";
    } else {
      EXPECT_FALSE(fs::exists(out)) << "a G-code file was written";
    }
    fs::remove(out);
  }
}

std::string plaque_args(const std::string& more = "") {
  return "slice -q " + test::quoted(test::project_data(kPlaque)) + " --scale 0.3 --set layer_height=0.2 --set first_layer_height=0.2 " + more;
}

// Monotone-chain convex hull, counter-clockwise (an independent check of the shield's shape).
std::vector<std::array<double, 2>> hull_of(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// --tone-source and --default-grey are the settings tone_source and default_grey: the G-code and
// the report record what the run used, and given, they win over the profile and --set.
TEST(CliGcode, ToneOptionsAreWhatTheGcodeAndReportRecord) {
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  const std::string profile = dir + "/blue.json";
  std::ofstream(profile) << R"({"name": "blue", "settings": {"tone_source": "blue", "default_grey": 0.2}})";
  const std::string mesh = test::quoted(test::project_data("samples/cube/cube.obj"));
  // The G-code without its ;SETTING lines (what the printer does), and the recorded values.
  struct Run {
    std::string body, source, grey;
  };
  const auto slice = [&](const std::string& name, const std::string& options) {
    const std::string stem = dir + "/" + name;
    const CliResult r = run_hatch3d("slice -q " + mesh + " --set layer_height=0.2 --set first_layer_height=0.2 " + options +
                                        " -o '" + stem + ".gcode' --report '" + stem + ".json'",
                                    stem, false);
    EXPECT_EQ(r.code, 0) << r.err;
    Run run;
    std::istringstream in(test::slurp(stem + ".gcode"));
    for (std::string line; std::getline(in, line);) {
      if (line.rfind(";SETTING ", 0) != 0) run.body += line + "\n";
      if (line.rfind(";SETTING tone_source = ", 0) == 0) run.source = line.substr(23);
      if (line.rfind(";SETTING default_grey = ", 0) == 0) run.grey = line.substr(24);
    }
    const json report = json::parse(test::slurp(stem + ".json"));
    EXPECT_EQ(report["settings"]["tone_source"], run.source) << name;
    EXPECT_EQ(report["settings"]["default_grey"], run.grey) << name;
    return run;
  };
  const Run plain = slice("default", ""), red = slice("red", "--tone-source red --default-grey 0.7");
  EXPECT_EQ(plain.source, "lightness");
  EXPECT_EQ(red.source, "red");
  EXPECT_EQ(red.grey, "0.7");
  EXPECT_NE(red.body, plain.body) << "a grey texture's red value is not its lightness";
  // The flag over --set and over the profile; without the flag the profile's value is used.
  const Run over_set = slice("over_set", "--set tone_source=blue --tone-source red --default-grey 0.7");
  EXPECT_EQ(over_set.source, "red");
  EXPECT_EQ(over_set.body, red.body);
  const Run over_profile = slice("over_profile", "--profile " + test::quoted(profile) + " --tone-source lightness --default-grey 0.5");
  EXPECT_EQ(over_profile.source, "lightness");
  EXPECT_EQ(over_profile.grey, "0.5");
  EXPECT_EQ(over_profile.body, plain.body);
  const Run from_profile = slice("from_profile", "--profile " + test::quoted(profile));
  EXPECT_EQ(from_profile.source, "blue");
  EXPECT_EQ(from_profile.grey, "0.2");
}

// Every command that slices takes the same slicing options with the same defaults: the first
// layer follows the layer height unless told otherwise, so slice-outlines and slice cut the
// 20 mm cube into the same 100 layers at 0.2 mm, given as a flag or as a setting.
TEST(CliGcode, EveryCommandSlicesWithTheSameOptionsAndDefaults) {
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  const std::string mesh = test::quoted(test::project_data("samples/cube/cube.obj"));
  const auto outline_layers = [&](const std::string& name, const std::string& options) {
    const CliResult r = run_hatch3d("slice-outlines -q " + mesh + " " + options + " -o '" + dir + "/" + name + "'",
                                    dir + "/" + name, false);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(test::slurp(dir + "/" + name + "/outlines.json"))["layers"].size();
  };
  const auto gcode_layers = [&](const std::string& name, const std::string& options) {
    const std::string stem = dir + "/" + name;
    const CliResult r =
        run_hatch3d("slice -q " + mesh + " " + options + " -o '" + stem + ".gcode' --report '" + stem + ".json'", stem, false);
    EXPECT_EQ(r.code, 0) << r.err;
    const json report = json::parse(test::slurp(stem + ".json"));
    EXPECT_EQ(report["settings"]["layer_height"], "0.2") << name << ": what the run used is recorded";
    EXPECT_NE(test::slurp(stem + ".gcode").find(";SETTING layer_height = 0.2\n"), std::string::npos) << name;
    return report["layers"].get<std::size_t>();
  };
  EXPECT_EQ(outline_layers("outlines_flag", "--layer-height 0.2"), 100u);
  EXPECT_EQ(outline_layers("outlines_set", "--set layer_height=0.2"), 100u);
  EXPECT_EQ(gcode_layers("slice_flag", "--layer-height 0.2"), 100u);
  EXPECT_EQ(gcode_layers("slice_set", "--set layer_height=0.2"), 100u);
  // A first layer of its own, either way.
  EXPECT_EQ(gcode_layers("slice_first", "--layer-height 0.2 --first-layer-height 0.3"), 100u);
  EXPECT_EQ(outline_layers("outlines_first", "--set layer_height=0.2 --set first_layer_height=0.3"), 100u);
  // A G-code was sliced already: slicing options are refused for it, as --set is.
  const CliResult g = run_hatch3d("preview -q '" + dir + "/slice_flag.gcode' --layer-height 0.1 -o '" + dir + "/p.png'",
                                  dir + "/p", false);
  EXPECT_EQ(g.code, 2);
  EXPECT_EQ(g.err.rfind("error: --layer-height: applies to a mesh input", 0), 0u) << g.err;
}

TEST(CliGcode, OozeShieldIsAWallAroundThePartOnEveryLayerByThatLayersTool) {
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  const std::string out = dir + "/shield.gcode";
  const std::string report = dir + "/shield.json";
  const CliResult r = run_hatch3d(plaque_args("--set ooze_shield=true --set ooze_shield_distance=2 --set prime_tower=false "
                                              "--set skirt_loops=0 -o " + test::quoted(out) + " --report " +
                                              test::quoted(report)),
                                  dir + "/shield");
  ASSERT_EQ(r.code, 0) << r.err;
  // The report names the shield's time as its own, and so does the G-code (;TYPE:Ooze shield).
  const nlohmann::json times = nlohmann::json::parse(test::slurp(report))["time_per_feature_s"];
  EXPECT_GT(times.value("OOZE-SHIELD", 0.0), 0.0) << times.dump();
  EXPECT_EQ(times.value("SKIRT", -1.0), 0.0) << "no skirt loops: " << times.dump();
  const Scan scan = scan_gcode(test::slurp(out), 0);
  ASSERT_GT(scan.layer_comments, 10u);
  std::map<int, std::vector<std::array<double, 2>>> shield, part;
  std::map<int, std::set<int>> shield_tools, part_tools;
  for (const Bead& b : scan.beads) {
    (b.feature == "OOZE-SHIELD" ? shield : part)[b.layer].push_back({b.x, b.y});
    (b.feature == "OOZE-SHIELD" ? shield_tools : part_tools)[b.layer].insert(b.tool);
  }
  std::size_t checked = 0;
  for (const auto& [layer, points] : part) {
    ASSERT_TRUE(shield.count(layer)) << "layer " << layer << " has no shield";
    EXPECT_EQ(shield_tools[layer], part_tools[layer]) << "layer " << layer;
    const auto ring = hull_of(shield[layer]);
    ASSERT_GE(ring.size(), 3u);
    double nearest = INFINITY;  // part beads keep the shield's distance, less the hatching offsets
    for (const auto& q : points) {
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const auto &a = ring[k], &b = ring[(k + 1) % ring.size()];
        const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
        nearest = std::min(nearest, ((b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])) / len);
      }
    }
    EXPECT_GT(nearest, 1.5) << "layer " << layer;
    ++checked;
  }
  EXPECT_EQ(checked, part.size());
}

TEST(CliGcode, MissingMeshExitsWith2AndWritesNothing) {
  const std::string missing = test::project_data("samples/plaque/no-such-file.obj");
  expect_refused("slice " + test::quoted(missing), missing, test::out_dir());
  const std::string folder = test::project_data("samples/plaque");
  expect_refused("slice " + test::quoted(folder), folder, test::out_dir("_folder"));
}

TEST(CliGcode, CorruptMeshExitsWith2AndWritesNothing) {
  const std::string dir = test::out_dir("_inputs");
  fs::create_directories(dir);
  // The can cut off in the middle of its face list, and a face naming a vertex that is not there.
  const std::string can = test::slurp(test::project_data(kCan));
  const auto faces = can.find("\nf ");
  ASSERT_NE(faces, std::string::npos);
  const std::string cut = dir + "/cut.obj";
  std::ofstream(cut, std::ios::binary) << can.substr(0, faces + 200) << "\nf 1/1 2/";
  const std::string bad_index = dir + "/bad_index.obj";
  std::ofstream(bad_index) << "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 99\n";
  // A binary STL whose header promises 1000 triangles and which holds 10 bytes of one.
  const std::string binary = dir + "/short.stl";
  {
    std::ofstream stl(binary, std::ios::binary);
    stl << std::string(80, 'x');
    const unsigned char count[4] = {0xe8, 0x03, 0, 0};
    stl.write(reinterpret_cast<const char*>(count), 4);
    stl << std::string(10, '\x01');
  }
  for (const std::string& mesh : {cut, bad_index, binary}) {
    SCOPED_TRACE(mesh);
    expect_refused("slice " + test::quoted(mesh), mesh, test::out_dir("_" + safe_name(fs::path(mesh).stem().string())));
  }
  // A real file with NaN coordinates (../shared/data).
  const std::string nan_box = test::shared_data("degenerate/assimp/BoxWithInfinites.glb");
  if (fs::exists(nan_box)) expect_refused("slice " + test::quoted(nan_box), nan_box, test::out_dir("_nan"));
}

TEST(CliGcode, AbsurdSettingExitsWith2AndWritesNothing) {
  // Out of range, not a number, no line at all, thicker than the nozzle, a negative bed.
  for (const std::string set : {"layer_height=-1", "layer_height=nan", "line_width=0", "layer_height=0.6", "machine_width=-5"}) {
    // The error names the --set that caused it.
    expect_refused(plaque_args("--set " + set), "--set " + set, test::out_dir("_" + safe_name(set)));
  }
}

TEST(CliGcode, PrintOffTheBedFailsAfterPlanningAndKeepsTheEarlierFile) {
  // object_x = 110 puts the plaque's centre on the bed's right edge: refused only when the
  // G-code is written, after all the work; the earlier file must survive.
  const std::string dir = test::out_dir();
  fs::create_directories(dir);
  expect_refused(plaque_args("--profile generic-dual-marlin --set object_x=110 --set prime_tower=false --set skirt_loops=0"),
                 dir + "/out.gcode", dir, false);
}

}  // namespace
}  // namespace hatch3d

namespace hatch3d {
namespace {

// The tool that prints each layer, from ;LAYER:n to the last T before its first extrusion.
std::vector<int> tools_by_layer(const std::string& gcode) {
  std::vector<int> tools;
  std::istringstream in(gcode);
  int tool = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(";LAYER:", 0) == 0) tools.push_back(-1);
    if (line.size() >= 2 && line[0] == 'T' && std::isdigit(static_cast<unsigned char>(line[1]))) tool = line[1] - '0';
    if (!tools.empty() && tools.back() < 0 && line.rfind("G1 ", 0) == 0 && line.find(" E") != std::string::npos) tools.back() = tool;
  }
  return tools;
}

// --black-extruder N: the tool N prints the black layers (the first, by default), its colour and
// material are the darker filament's, and the summary line says which tool holds which colour;
// naming the extruder that already holds black changes nothing.
TEST(CliGcode, BlackExtruderPutsTheDarkFilamentOnThatTool) {
  const std::string mesh = test::project_data("samples/cube/cube.obj");
  const std::string dir = test::out_dir("_black_extruder");
  std::filesystem::create_directories(dir);
  const auto slice = [&](const std::string& name, const std::string& options) {
    const test::CliRun r = test::run_cli("slice " + test::quoted(mesh) + " -o " + test::quoted(dir + "/" + name + ".gcode") +
                                         " --set layer_height=0.3 --set first_layer_height=0.3 " + options);
    EXPECT_EQ(r.code, 0) << r.err;
    return std::make_pair(r, test::slurp(dir + "/" + name + ".gcode"));
  };
  const auto [plain_run, plain] = slice("plain", "");
  const auto [one_run, one] = slice("one", "--black-extruder 1");
  const auto [zero_run, zero] = slice("zero", "--black-extruder 0");
  const std::vector<int> by_default = tools_by_layer(plain), swapped = tools_by_layer(one);
  ASSERT_GE(by_default.size(), 4u);
  ASSERT_EQ(by_default.size(), swapped.size());
  EXPECT_EQ(by_default[0], 0);  // the first layer is black, on the tool with the dark filament
  for (std::size_t i = 0; i < by_default.size(); ++i) EXPECT_EQ(swapped[i], 1 - by_default[i]) << "layer " << i;
  EXPECT_NE(one.find(";SETTING extruder1.colour = #333333"), std::string::npos);
  EXPECT_NE(one.find(";SETTING extruder1.material = black PLA"), std::string::npos);
  EXPECT_NE(one_run.err.find("T0 white "), std::string::npos) << one_run.err;
  EXPECT_NE(one_run.err.find("T1 black "), std::string::npos) << one_run.err;
  EXPECT_EQ(tools_by_layer(zero), by_default);
  const test::CliRun bad = test::run_cli("slice " + test::quoted(mesh) + " -o " + test::quoted(dir + "/bad.gcode") + " --black-extruder 2");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.err.rfind("error: --black-extruder: ", 0), 0u) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.gcode"));
}

}  // namespace
}  // namespace hatch3d
