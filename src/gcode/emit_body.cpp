// SPDX-License-Identifier: GPL-3.0-or-later
// The body of the file, layer by layer: each layer's moves are built (rounded once, here),
// timed by the planner, then printed; the time left in a layer decides where the next tool's
// pre-heat goes. The summary comes from the same moves, so it matches the file exactly.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <utility>
#include <string>
#include <vector>

#include "core/error.h"
#include "internal/emit.h"

namespace hatch3d::gcode::detail {

namespace {

using toolpath::Feature;
using toolpath::LayerPlan;
using toolpath::Path;
using toolpath::Vec2;

constexpr double kPi = 3.14159265358979323846;
constexpr double kToolChangeSeconds = 2;  // the T command itself: park, swap, unpark
constexpr double kFinalLift = 10;         // mm above the top layer at the end

std::int64_t um(double mm) { return std::llround(mm * kUnitsPerMm); }
double mm(std::int64_t units) { return static_cast<double>(units) / kUnitsPerMm; }
std::int64_t feed(double mm_per_s) { return std::llround(mm_per_s * kFUnitsPerMmS); }

struct Insert {
  std::size_t at;    // before moves[at]
  std::string text;  // whole lines
};

bool has_segments(const LayerPlan& layer) {
  for (const Path& p : layer.paths) {
    if (p.segment_count() > 0) return true;
  }
  return false;
}

std::string layer_name(std::size_t i) { return "layer " + std::to_string(i); }

std::string range_text(double lo, double hi) {
  std::string s;
  append_number(s, lo);
  s += " to ";
  append_number(s, hi);
  return s + " mm";
}

// The checks that would otherwise make a wrong file, layer by layer as the layers arrive; the
// box is checked against the build volume in finish(), before the file appears.
class PlanChecker {
 public:
  PlanChecker(const Machine& m, const std::string& where) : m_(m), where_(where) {
    first_layer.assign(m.extruders.size(), -1);
    std::fill(lo_, lo_ + 3, std::numeric_limits<double>::infinity());
    std::fill(hi_, hi_ + 3, -std::numeric_limits<double>::infinity());
  }

  std::vector<std::ptrdiff_t> first_layer;  // per extruder: first layer it prints, -1 if none
  std::map<std::int64_t, std::size_t> heights;  // um -> printing layers of that height

  // Whether layer i prints anything; throws InputError for what cannot be printed.
  bool check(const LayerPlan& layer, std::size_t i) {
    if (layer.extruder < 0 || static_cast<std::size_t>(layer.extruder) >= m_.extruders.size()) {
      throw InputError(where_, layer_name(i) + " uses extruder " + std::to_string(layer.extruder) + " but the machine has " +
                                   std::to_string(m_.extruders.size()) + " (numbered from 0)");
    }
    if (!std::isfinite(layer.z)) throw InputError(where_, "non-finite coordinate in layer " + std::to_string(i));
    if (!has_segments(layer)) return false;
    if (layer.z < previous_z_) {
      throw InputError(where_, layer_name(i) + " is at z = " + std::to_string(layer.z) + ", below the layer before it (z = " +
                                   std::to_string(previous_z_) + "); layers must go up");
    }
    previous_z_ = layer.z;
    const Extruder& x = m_.extruders[static_cast<std::size_t>(layer.extruder)];
    const double dx = m_.origin_x - (m_.apply_nozzle_offsets ? x.offset_x : 0);
    const double dy = m_.origin_y - (m_.apply_nozzle_offsets ? x.offset_y : 0);
    auto point = [&](const Vec2& p) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
        throw InputError(where_, "non-finite coordinate in layer " + std::to_string(i));
      }
      lo_[0] = std::min(lo_[0], p[0] + dx), hi_[0] = std::max(hi_[0], p[0] + dx);
      lo_[1] = std::min(lo_[1], p[1] + dy), hi_[1] = std::max(hi_[1], p[1] + dy);
    };
    for (const Path& path : layer.paths) {
      const std::size_t n = path.segment_count();
      if (n == 0) continue;
      if (path.width.size() != n || path.speed.size() != n) {
        throw InputError(where_, layer_name(i) + ": a path has " + std::to_string(path.width.size()) + " widths and " +
                                     std::to_string(path.speed.size()) + " speeds for " + std::to_string(n) + " segments");
      }
      for (const Vec2& p : path.travel_via) point(p);
      for (const Vec2& p : path.points) point(p);
      for (std::size_t k = 0; k < n; ++k) {
        if (!std::isfinite(path.width[k]) || path.width[k] < 0) {
          throw InputError(where_, layer_name(i) + ": a bead width is negative or not finite");
        }
        if (!std::isfinite(path.speed[k]) || path.speed[k] < kMinSpeed) {
          throw InputError(where_, layer_name(i) + ": a speed is below 0.01 mm/s or not finite");
        }
        if (path.width[k] > 0 && !(std::isfinite(layer.height) && layer.height > 0)) {
          throw InputError(where_, layer_name(i) + ": the layer height must be positive to extrude");
        }
        if (path.width[k] > 0 && path.feature != Feature::prime_tower && path.feature != Feature::skirt &&
            path.feature != Feature::ooze_shield) {
          part_ = true;
        }
      }
    }
    lo_[2] = std::min(lo_[2], layer.z), hi_[2] = std::max(hi_[2], layer.z);
    // The box only grows: a layer that leaves the build volume ends the print here, not after
    // every layer above it was planned (a mesh in metres read as millimetres, a 2 m part).
    check_volume(" (by " + layer_name(i) + ")");
    if (first_layer[static_cast<std::size_t>(layer.extruder)] < 0) {
      first_layer[static_cast<std::size_t>(layer.extruder)] = static_cast<std::ptrdiff_t>(i);
    }
    if (std::isfinite(layer.height)) ++heights[um(layer.height)];
    printing_ = true;
    return true;
  }

  // `writing`: a file, not only an estimate.
  void finish(bool writing) const {
    if (!printing_) throw InputError(where_, "nothing to print: no layer has a path");
    // A file of prime tower and skirt alone is no print (every outline of the mesh was open, or
    // thinner than a line): a sweep got 1000 layers of tower for a cube with a missing face.
    // An estimate is still given (the plain print beside a hatched one may lose its thinnest walls).
    if (writing && !part_) {
      throw InputError(where_, "nothing of the part to print: the layers hold only the prime tower and skirt "
                               "(are the mesh's outlines open, or all thinner than a line?)");
    }
    check_volume("");
  }

  // Throws unless the box so far lies in the build volume; `when` ends the message.
  void check_volume(const std::string& when) const {
    // Compared in the units printed: a model exactly as wide as the bed fits.
    const double c = m_.origin_at_center ? 0.5 : 0;
    const double bed_lo[3] = {-c * m_.width, -c * m_.depth, 0};
    const double bed_hi[3] = {bed_lo[0] + m_.width, bed_lo[1] + m_.depth, m_.height};
    const char* axis[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const bool below = a == 2 ? um(lo_[a]) <= 0 : um(lo_[a]) < um(bed_lo[a]);
      if (below || um(hi_[a]) > um(bed_hi[a])) {
        throw InputError(where_, std::string("the print does not fit the build volume: ") + axis[a] + " runs from " +
                                     range_text(lo_[a], hi_[a]) + " on the bed (nozzle offsets applied), the machine's " +
                                     axis[a] + " from " + range_text(bed_lo[a], bed_hi[a]) +
                                     (a == 2 ? " (z must be above 0)" : "") + when);
      }
    }
  }

  // The layer height most layers have (a thicker first layer is not "the" layer height).
  double common_layer_height() const {
    std::int64_t best = 0;
    std::size_t most = 0;
    for (const auto& [h, c] : heights) {
      if (c > most) best = h, most = c;
    }
    return mm(best);
  }

 private:
  const Machine& m_;
  std::string where_;
  double lo_[3], hi_[3];
  double previous_z_ = -std::numeric_limits<double>::infinity();
  bool printing_ = false;
  bool part_ = false;  // some layer extrudes something besides the prime tower and skirt
};

bool has_tool_command(const std::string& code) {
  std::size_t at = 0;
  while (at < code.size()) {
    std::size_t end = code.find('\n', at);
    if (end == std::string::npos) end = code.size();
    std::size_t i = at;
    while (i < end && (code[i] == ' ' || code[i] == '\t')) ++i;
    if (i + 1 < end && (code[i] == 'T' || code[i] == 't') && code[i + 1] >= '0' && code[i + 1] <= '9') return true;
    at = end + 1;
  }
  return false;
}

class BodyWriter {
 public:
  BodyWriter(const Machine& m, EmitSummary& s) : m_(m), s_(s) {
    retracted_.assign(m.extruders.size(), 0.0);
    at_initial_.assign(m.extruders.size(), false);
    for (const Extruder& x : m.extruders) filament_area_.push_back(kPi * 0.25 * x.filament_diameter * x.filament_diameter);
  }

  std::string out;

  void start(int tool) {
    tool_ = tool;
    at_initial_[static_cast<std::size_t>(tool)] = true;
    // What a tool change's placeholders know of the print while it is written: every tool, the
    // first one; the layer height is the layer's own (set at each change).
    info_.used.assign(m_.extruders.size(), true);
    info_.first_tool = tool;
  }

  void layer(const LayerPlan& layer, std::size_t index, int tool, bool first_of_tool, bool is_fan_layer,
             const LayerPlan* next, bool next_first_of_tool) {
    begin_layer(layer, index);
    const bool printing = has_segments(layer);
    LayerStart start;
    if (printing) {
      if (tool != tool_) {
        start = change_tool(layer, index, tool, first_of_tool);
      } else {
        continue_tool(layer, tool, first_of_tool);
      }
      pending_wait_ = 0;  // the wait for heat is paid by the change it was planned for
    }
    if (is_fan_layer && m_.fan_speed > 0) {
      insert("M106 S" + std::to_string(std::lround(255 * m_.fan_speed)) + "\n");
    }
    if (printing) paths(layer);

    plan_moves(moves_, x0_, y0_, z0_, m_);
    const double moving = tally_move_times();
    s_.tool_change_time_s += start.change_seconds;
    const Preheat preheat = plan_preheat(next, next_first_of_tool, start.earliest_preheat, moving);
    print_moves(preheat.at, preheat.text);
    end_layer(moving + start.change_seconds);
  }

  // Retract, lift clear of the print and turn the fan off; not part of the estimate.
  void finish() {
    moves_.clear();
    inserts_.clear();
    const Extruder& x = m_.extruders[static_cast<std::size_t>(tool_)];
    const std::size_t before = s_.retractions;
    retract(tool_, x.retraction_distance, x.retraction_speed);
    s_.retractions = before;
    lift(std::min(z_ + um(kFinalLift), um(m_.height)));
    print_moves(std::numeric_limits<std::size_t>::max(), {});
    out += "M107\n";
  }

  double elapsed() const { return elapsed_; }
  const std::vector<double>& filament_area() const { return filament_area_; }

 private:
  // What the start of a printing layer leaves for the rest of it.
  struct LayerStart {
    double change_seconds = 0;         // the tool change's, with its wait for the tool to heat
    std::size_t earliest_preheat = 0;  // after this layer's standby command, which it would undo
  };

  // Where the next tool's pre-heat goes (before moves_[at]; none: past the end) and its command.
  struct Preheat {
    std::size_t at = std::numeric_limits<std::size_t>::max();
    std::string text;
  };

  // A fresh layer: its moves start where the head is; with relative E, E counts from 0 again.
  void begin_layer(const LayerPlan& layer, std::size_t index) {
    moves_.clear();
    inserts_.clear();
    x0_ = x_, y0_ = y_, z0_ = z_;
    if (style_ == Comments::prusa) {
      // PrusaSlicer's layer change, before the move up: the layer's top and its thickness.
      std::string text = ";LAYER_CHANGE\n;Z:";
      append_fixed(text, um(layer.z), 3);
      text += "\n;HEIGHT:";
      append_fixed(text, um(layer.height), 3);
      insert(text + "\n");
      last_width_ = -1;
    }
    insert(";LAYER:" + std::to_string(index) + "\n");
    // Klipper's print_stats (its G-Codes document, SET_PRINT_STATS_INFO): the layer Mainsail,
    // Fluidd and the printer's screen show, counted from 1.
    if (m_.flavour == Flavour::klipper) insert("SET_PRINT_STATS_INFO CURRENT_LAYER=" + std::to_string(index + 1) + "\n");
    if (m_.relative_e) {
      insert("G92 E0\n");
      reset_e();
    }
  }

  // The layer starts with another tool: the old one retracts, lifts and goes to standby after the
  // change; the new one waits for its temperature and primes before it extrudes.
  LayerStart change_tool(const LayerPlan& layer, std::size_t index, int tool, bool first_of_tool) {
    const Extruder& x = m_.extruders[static_cast<std::size_t>(tool)];
    const int old = tool_;
    const Extruder& ox = m_.extruders[static_cast<std::size_t>(old)];
    retract(old, ox.tool_change_retraction, ox.retraction_speed);
    lift(um(layer.z));
    ToolChange change;
    change.previous = old;
    change.next = tool;
    change.layer = index;
    change.z = layer.z;
    change.next_temperature = first_of_tool ? x.initial_temperature : x.print_temperature;
    change.previous_standby_temperature = ox.standby_temperature;
    info_.layer_height = layer.height;
    const ToolChangeText text = tool_change_code(m_, info_, change);
    insert(text.select);
    if (!m_.relative_e) {
      insert("G92 E0\n");
      reset_e();
    }
    if (!text.temperatures.empty()) insert(text.temperatures);
    LayerStart start;
    start.earliest_preheat = moves_.size();
    at_initial_[static_cast<std::size_t>(old)] = false;
    at_initial_[static_cast<std::size_t>(tool)] = first_of_tool;
    tool_ = tool;
    pending_prime_ = x.prime_after_change;
    start.change_seconds = kToolChangeSeconds + pending_wait_;
    ++s_.tool_changes;
    return start;
  }

  // The layer starts with the tool of the layer before: up to its z, and past this tool's first
  // layer down to its print temperature.
  void continue_tool(const LayerPlan& layer, int tool, bool first_of_tool) {
    const Extruder& x = m_.extruders[static_cast<std::size_t>(tool)];
    lift(um(layer.z));
    if (at_initial_[static_cast<std::size_t>(tool)] && !first_of_tool) {
      // The first layer of this tool is done: from here on its print temperature.
      if (x.initial_temperature != x.print_temperature) insert(active_temperature_code(m_, tool, x.print_temperature));
      at_initial_[static_cast<std::size_t>(tool)] = false;
    }
  }

  // Adds the planned moves' times to the summary (per feature, travel, retraction); returns
  // their sum, the layer's time in motion.
  double tally_move_times() {
    double moving = 0;
    // The most moves any one second of the layer holds (a window from each move's start): what
    // the printer's planner and a host's serial line must keep up with.
    std::size_t window_first = 0;
    double window_time = 0;
    for (std::size_t k = 0; k < moves_.size(); ++k) {
      window_time += moves_[k].time;
      while (window_time > 1.0 && window_first < k) window_time -= moves_[window_first++].time;
      s_.peak_lines_per_second = std::max(s_.peak_lines_per_second, static_cast<double>(k + 1 - window_first));
    }
    for (const Move& mv : moves_) {
      moving += mv.time;
      if (mv.category < toolpath::kFeatureCount) {
        s_.feature_time_s[mv.category] += mv.time;
      } else if (mv.category == kTravel) {
        s_.travel_time_s += mv.time;
      } else {
        s_.retract_time_s += mv.time;
      }
    }
    return moving;
  }

  // Pre-heat the next layer's tool late enough to keep it at standby as long as possible,
  // early enough that it is hot when this layer ends; what is still missing then, the tool
  // change waits (pending_wait_).
  Preheat plan_preheat(const LayerPlan* next, bool next_first_of_tool, std::size_t earliest_preheat, double moving) {
    Preheat preheat;
    if (next != nullptr && next->extruder != tool_) {
      const Extruder& nx = m_.extruders[static_cast<std::size_t>(next->extruder)];
      const double target = next_first_of_tool ? nx.initial_temperature : nx.print_temperature;
      const double needed = (target - nx.standby_temperature) / nx.heat_up_rate;
      if (needed > 0) {
        // The last move from which at least `needed` seconds remain (or the first).
        std::size_t k = earliest_preheat;
        double left = moving;
        for (std::size_t i = 0; i < k; ++i) left -= moves_[i].time;
        while (k < moves_.size() && left - moves_[k].time >= needed) left -= moves_[k++].time;
        preheat.at = k;
        preheat.text = preheat_code(m_, next->extruder, target);
        pending_wait_ = std::max(0.0, needed - std::max(0.0, left));
      }
    }
    return preheat;
  }

  // The layer's time in the summary and, as the running total, in the file.
  void end_layer(double layer_seconds) {
    s_.layer_time_s.push_back(layer_seconds);
    elapsed_ += layer_seconds;
    out += ";TIME_ELAPSED:";
    append_fixed(out, std::llround(elapsed_ * 1e6), 6, false);
    out += '\n';
  }

  void insert(std::string text) { inserts_.push_back({moves_.size(), std::move(text)}); }

  void reset_e() {
    e_exact_ = 0;
    e_units_ = 0;
  }

  // Moves the filament by `amount` mm (negative: back) and returns the E word to print.
  std::int64_t advance_e(double amount) {
    e_exact_ += amount;
    const std::int64_t target = std::llround(e_exact_ * kEUnitsPerMm);
    const std::int64_t word = m_.relative_e ? target - e_units_ : target;
    e_units_ = target;
    return word;
  }

  void push(Kind kind, std::int64_t x, std::int64_t y, std::int64_t z, double speed, std::uint8_t category,
            double de = 0) {
    Move mv;
    mv.x = x, mv.y = y, mv.z = z;
    mv.kind = kind;
    mv.f = feed(speed);
    mv.category = category;
    mv.de = de;
    if (kind == Kind::extrude || kind == Kind::filament) mv.e = advance_e(de);
    moves_.push_back(mv);
    x_ = x, y_ = y, z_ = z;
  }

  void retract(int tool, double distance, double speed) {
    double& r = retracted_[static_cast<std::size_t>(tool)];
    if (distance <= r) return;
    push(Kind::filament, x_, y_, z_, speed, kRetract, -(distance - r));
    r = distance;
    ++s_.retractions;
  }

  // Before extruding: undo this tool's retraction, plus the prime after a tool change.
  void unretract() {
    double& r = retracted_[static_cast<std::size_t>(tool_)];
    const double amount = r + pending_prime_;
    if (amount <= 0) return;
    const Extruder& x = m_.extruders[static_cast<std::size_t>(tool_)];
    push(Kind::filament, x_, y_, z_, x.retraction_speed, kRetract, amount);
    s_.filament_mm[static_cast<std::size_t>(tool_)] += pending_prime_;
    r = 0;
    pending_prime_ = 0;
  }

  void lift(std::int64_t z) {
    if (z != z_) push(Kind::lift, x_, y_, z, m_.z_speed, kTravel);
  }

  void travel(std::int64_t x, std::int64_t y) {
    if (x != x_ || y != y_) push(Kind::travel, x, y, z_, m_.travel_speed, kTravel);
  }

  void paths(const LayerPlan& layer) {
    const Extruder& x = m_.extruders[static_cast<std::size_t>(tool_)];
    const double ox = m_.origin_x - (m_.apply_nozzle_offsets ? x.offset_x : 0);
    const double oy = m_.origin_y - (m_.apply_nozzle_offsets ? x.offset_y : 0);
    const std::int64_t z = um(layer.z);
    const double area = filament_area_[static_cast<std::size_t>(tool_)];
    std::string type;  // every layer names its first feature
    auto bx = [&](const Vec2& p) { return um(p[0] + ox); };
    auto by = [&](const Vec2& p) { return um(p[1] + oy); };
    for (const Path& path : layer.paths) {
      const std::size_t n = path.segment_count();
      if (n == 0) continue;
      // The travel: from here through the waypoints to the path's start.
      double length = 0;
      std::int64_t px = x_, py = y_;
      auto leg = [&](const Vec2& p) {
        length += std::hypot(mm(bx(p) - px), mm(by(p) - py));
        px = bx(p), py = by(p);
      };
      for (const Vec2& p : path.travel_via) leg(p);
      leg(path.points[0]);
      bool hop = false;
      if (path.retract && length > m_.min_travel_for_retraction) {
        retract(tool_, x.retraction_distance, x.retraction_speed);
        if (m_.z_hop > 0) {
          hop = true;
          lift(std::min(z + um(m_.z_hop), um(m_.height)));
        }
      }
      for (const Vec2& p : path.travel_via) travel(bx(p), by(p));
      travel(bx(path.points[0]), by(path.points[0]));
      if (hop) lift(z);
      // A comment where the name changes (Cura's style names the top skin and the skin alike).
      if (const char* name = type_name(path.feature, style_); type != name) {
        type = name;
        insert(";TYPE:" + type + "\n");
      }
      if (style_ == Comments::prusa) {
        // The path's bead width as the viewers draw it: its mean over the extruding length.
        double length = 0, area = 0;
        for (std::size_t k = 0; k < n; ++k) {
          if (!(path.width[k] > 0)) continue;
          const Vec2& a = path.points[k];
          const Vec2& b = path.points[(k + 1) % path.points.size()];
          const double d = std::hypot(b[0] - a[0], b[1] - a[1]);
          length += d, area += d * path.width[k];
        }
        const std::int64_t width = length > 0 ? um(area / length) : 0;
        if (width > 0 && width != last_width_) {
          std::string text = ";WIDTH:";
          append_fixed(text, width, 3);
          insert(text + "\n");
          last_width_ = width;
        }
      }
      const auto category = static_cast<std::uint8_t>(path.feature);
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2& p = path.points[(k + 1) % path.points.size()];
        const std::int64_t tx = bx(p), ty = by(p);
        if (tx == x_ && ty == y_) continue;  // shorter than the rounding: nothing to print
        if (path.width[k] > 0) {
          unretract();
          const double distance = std::hypot(mm(tx - x_), mm(ty - y_));
          const double de = toolpath::bead_area(path.width[k], layer.height) * distance / area;
          s_.filament_mm[static_cast<std::size_t>(tool_)] += de;
          extend_box(x_, y_, z);
          extend_box(tx, ty, z);
          push(Kind::extrude, tx, ty, z_, path.speed[k], category, de);
        } else {
          push(Kind::plain, tx, ty, z_, path.speed[k], kTravel);
        }
      }
    }
  }

  void extend_box(std::int64_t x, std::int64_t y, std::int64_t z) {
    const double p[3] = {mm(x), mm(y), mm(z)};
    for (int a = 0; a < 3; ++a) {
      if (!have_box_) s_.min[a] = s_.max[a] = p[a];
      s_.min[a] = std::min(s_.min[a], p[a]);
      s_.max[a] = std::max(s_.max[a], p[a]);
    }
    have_box_ = true;
  }

  void print_moves(std::size_t preheat_at, const std::string& preheat) {
    std::size_t k = 0;
    for (std::size_t i = 0;; ++i) {
      while (k < inserts_.size() && inserts_[k].at == i) out += inserts_[k++].text;
      if (i == preheat_at) out += preheat;
      if (i == moves_.size()) break;
      const Move& mv = moves_[i];
      const bool g1 = mv.kind == Kind::extrude || mv.kind == Kind::plain || mv.kind == Kind::filament;
      out += g1 ? "G1" : "G0";
      if (mv.f != f_) {
        out += " F";
        append_fixed(out, mv.f, 1);
        f_ = mv.f;
      }
      if (mv.kind == Kind::lift) {
        out += " Z";
        append_fixed(out, mv.z, 3);
      } else if (mv.kind != Kind::filament) {
        out += " X";
        append_fixed(out, mv.x, 3);
        out += " Y";
        append_fixed(out, mv.y, 3);
      }
      if (mv.kind == Kind::extrude || mv.kind == Kind::filament) {
        out += " E";
        append_fixed(out, mv.e, 5);
      }
      out += '\n';
    }
  }

  const Machine& m_;
  EmitSummary& s_;
  BodyInfo info_;
  const Comments style_ = comment_style(m_);  // after m_: members are set in this order
  std::int64_t last_width_ = -1;              // um: the last ;WIDTH: written in this layer
  std::vector<double> filament_area_;
  std::vector<double> retracted_;  // per tool: filament pulled back now, mm
  std::vector<bool> at_initial_;   // per tool: still at its first-layer temperature
  std::vector<Move> moves_;
  std::vector<Insert> inserts_;
  int tool_ = 0;
  double pending_prime_ = 0;  // mm to push with the next un-retraction (after a tool change)
  double pending_wait_ = 0;   // s the next tool change waits for its tool to heat
  std::int64_t x_ = 0, y_ = 0, z_ = 0;  // where the head is; assumed (0, 0, 0) after the start code
  std::int64_t x0_ = 0, y0_ = 0, z0_ = 0;
  double e_exact_ = 0;        // E since the last G92 E0, exact
  std::int64_t e_units_ = 0;  // the same as printed
  std::int64_t f_ = -1;       // the last F printed
  double elapsed_ = 0;
  bool have_box_ = false;
};

}  // namespace

// Layers are held back only as long as the text of a layer needs what comes after it: a
// printing layer waits for the next printing layer (whose tool it pre-heats), empty layers for
// the printing layer before or after them (whose tool they keep).
struct Emitter::State {
  State(const Machine& m, const JobInfo& j, std::string w, std::size_t count, std::FILE* out)
      : machine(m), job(j), where(std::move(w)), layer_count(count), sink(out), checker(machine, where),
        writer(machine, summary) {
    summary.layers = count;
    summary.filament_mm.assign(machine.extruders.size(), 0.0);
  }

  const Machine& machine;
  const JobInfo& job;
  std::string where;
  std::size_t layer_count;
  std::FILE* sink;
  EmitSummary summary;
  BodyInfo info;
  PlanChecker checker;
  BodyWriter writer;
  std::size_t added = 0;
  std::size_t reported = 0;
  int tool = -1;  // of the last printing layer
  bool have_pending = false;
  LayerPlan pending;  // the last printing layer, not yet written
  std::size_t pending_index = 0;
  std::vector<std::pair<std::size_t, LayerPlan>> empty;  // empty layers after it (or before the first)

  void flush() {
    summary.lines += static_cast<std::size_t>(std::count(writer.out.begin(), writer.out.end(), '\n'));
    summary.bytes += writer.out.size();
    if (sink && !writer.out.empty() && std::fwrite(writer.out.data(), 1, writer.out.size(), sink) != writer.out.size()) {
      throw InputError(where, "cannot write the temporary file of the layers (disk full?)");
    }
    writer.out.clear();
  }

  void write(const LayerPlan& layer, std::size_t index, int with_tool, const LayerPlan* next, bool next_first) {
    const bool first_of_tool = checker.first_layer[static_cast<std::size_t>(with_tool)] == static_cast<std::ptrdiff_t>(index);
    writer.layer(layer, index, with_tool, first_of_tool, static_cast<int>(index) == machine.fan_layer, next, next_first);
    flush();
  }

  // The tools used and the common layer height of the layers so far, with the first tool.
  BodyInfo body_info() const {
    BodyInfo i = info;
    i.used.assign(machine.extruders.size(), false);
    for (std::size_t t = 0; t < machine.extruders.size(); ++t) i.used[t] = checker.first_layer[t] >= 0;
    i.layer_height = checker.common_layer_height();
    return i;
  }

  // The text before the layers: start code, extrusion mode, first tool, layer count.
  std::string prefix(const BodyInfo& i, std::size_t written) const {
    std::string p = start_code(machine, i);
    p += machine.relative_e ? "M83 ;relative extrusion mode\n" : "M82 ;absolute extrusion mode\n";
    if (!has_tool_command(p)) p += "T" + std::to_string(i.first_tool) + "\n";
    p += ";LAYER_COUNT:" + std::to_string(written) + "\n";
    if (machine.flavour == Flavour::klipper) p += "SET_PRINT_STATS_INFO TOTAL_LAYER=" + std::to_string(written) + "\n";
    return p;
  }

  void write_empty(int with_tool) {
    for (const auto& [index, layer] : empty) write(layer, index, with_tool, nullptr, false);
    empty.clear();
  }
};

Emitter::Emitter(const Machine& machine, const JobInfo& job, std::string where, std::size_t layer_count, std::FILE* sink)
    : state_(std::make_unique<State>(machine, job, std::move(where), layer_count, sink)) {}

Emitter::~Emitter() = default;

void Emitter::add(LayerPlan layer) {
  State& st = *state_;
  const std::size_t i = st.added++;
  if (i >= st.layer_count) throw InputError(st.where, "more layers than the " + std::to_string(st.layer_count) + " announced");
  if (!st.checker.check(layer, i)) {
    st.empty.emplace_back(i, std::move(layer));
  } else {
    const bool first_of_tool = st.checker.first_layer[static_cast<std::size_t>(layer.extruder)] == static_cast<std::ptrdiff_t>(i);
    if (!st.have_pending) {
      // The first printing layer: its tool is the first tool, also of the empty layers before it.
      st.info.first_tool = layer.extruder;
      st.writer.start(layer.extruder);
      st.write_empty(layer.extruder);
    } else {
      st.write(st.pending, st.pending_index, st.tool, &layer, first_of_tool);
      st.write_empty(st.tool);
    }
    st.tool = layer.extruder;
    st.pending = std::move(layer);
    st.pending_index = i;
    st.have_pending = true;
  }
  if (st.job.progress && (100 * (i + 1)) / st.layer_count != st.reported) {
    st.reported = (100 * (i + 1)) / st.layer_count;
    st.job.progress("writing G-code", static_cast<double>(i + 1) / static_cast<double>(st.layer_count));
  }
}

void Emitter::finish(std::string& prefix, std::string& suffix) {
  State& st = *state_;
  if (st.added != st.layer_count) {
    throw InputError(st.where, std::to_string(st.added) + " layers of the " + std::to_string(st.layer_count) + " announced");
  }
  st.checker.finish(st.sink != nullptr);
  st.write(st.pending, st.pending_index, st.tool, nullptr, false);
  // Empty layers at the top (features too thin for a bead) are left out: the file announces and
  // holds the layers up to the last one that prints, as printers and viewers count them.
  const std::size_t written = st.layer_count - st.empty.size();
  st.empty.clear();
  st.summary.layers = written;

  const Machine& m = st.machine;
  st.info = st.body_info();
  prefix = st.prefix(st.info, written);

  st.writer.finish();
  suffix = std::move(st.writer.out);
  st.writer.out.clear();
  suffix += end_code(m, st.info);
  suffix += ";End of Gcode\n";
  for (const std::string& line : st.job.settings) suffix += ";SETTING " + one_line(line) + "\n";
  st.summary.lines += static_cast<std::size_t>(std::count(prefix.begin(), prefix.end(), '\n') +
                                               std::count(suffix.begin(), suffix.end(), '\n'));
  st.summary.bytes += prefix.size() + suffix.size();

  EmitSummary& s = st.summary;
  s.time_s = st.writer.elapsed();
  s.filament_mm3.resize(s.filament_mm.size());
  for (std::size_t t = 0; t < s.filament_mm.size(); ++t) s.filament_mm3[t] = s.filament_mm[t] * st.writer.filament_area()[t];
}

EmitSummary& Emitter::summary() { return state_->summary; }
const BodyInfo& Emitter::info() const { return state_->info; }

std::string Emitter::likely_prefix() const {
  const State& st = *state_;
  return st.have_pending ? st.prefix(st.body_info(), st.layer_count) : std::string();
}

}  // namespace hatch3d::gcode::detail
