// SPDX-License-Identifier: GPL-3.0-or-later
// The header, written last (it needs the time, the filament and the extent of the body) but
// placed first. Griffin follows CuraEngine's Ultimaker 3 header field for field, so the
// printer's own checks (material volume, size, time) read it.
#include <cmath>
#include <cstdint>
#include <string>

#include "internal/emit.h"

#ifndef HATCH3D_VERSION
#define HATCH3D_VERSION "0.0.0"
#endif
#ifndef HATCH3D_BUILD_DATE
#define HATCH3D_BUILD_DATE "1970-01-01"
#endif

namespace hatch3d::gcode::detail {

namespace {

std::string number(double v, int decimals = 3) {
  std::string s;
  append_number(s, v, decimals);
  return s;
}

// A UUID-shaped name that depends only on the body: identical slices, identical files.
std::string slice_uuid(const BodyDigest& body) {
  std::uint64_t a = body.a, b = body.b;
  b ^= a >> 29;  // the two runs differ only by their start: mix them
  static const char* hex = "0123456789abcdef";
  std::string digits;
  for (int i = 15; i >= 0; --i) digits += hex[(a >> (4 * i)) & 0xf];
  for (int i = 15; i >= 0; --i) digits += hex[(b >> (4 * i)) & 0xf];
  digits[12] = '8';                                        // version 8: custom (RFC 9562)
  digits[16] = hex[0x8 | ((b >> 60) & 0x3)];              // variant 10xx
  return digits.substr(0, 8) + "-" + digits.substr(8, 4) + "-" + digits.substr(12, 4) + "-" + digits.substr(16, 4) + "-" +
         digits.substr(20, 12);
}

}  // namespace

std::string make_header(const BodyDigest& body, const Machine& m, const JobInfo& job, const EmitSummary& s,
                        const BodyInfo& info, const std::vector<Thumbnail>& thumbnails) {
  std::string generated = std::string(";Generated with hatch3d ") + HATCH3D_VERSION + "\n";
  for (const SourceFile& source : job.sources) {
    generated += ";Source: " + one_line(source.path) + "\n";
    if (!source.placement.empty()) generated += ";Placement: " + one_line(source.placement) + "\n";
  }
  const long long seconds = std::llround(s.time_s);
  std::string h;
  if (m.flavour != Flavour::griffin) {
    h += m.flavour == Flavour::marlin ? ";FLAVOR:Marlin\n" : m.flavour == Flavour::klipper ? ";FLAVOR:Klipper\n" : ";FLAVOR:RepRapFirmware\n";
    h += ";TIME:" + std::to_string(seconds) + "\n";
    h += ";Filament used: ";
    for (std::size_t t = 0; t < s.filament_mm.size(); ++t) {
      h += (t ? ", " : "") + number(s.filament_mm[t] / 1000, 5) + "m";
    }
    h += "\n;Layer height: " + number(info.layer_height) + "\n";
    h += ";MINX:" + number(s.min[0]) + "\n;MINY:" + number(s.min[1]) + "\n;MINZ:" + number(s.min[2]) + "\n";
    h += ";MAXX:" + number(s.max[0]) + "\n;MAXY:" + number(s.max[1]) + "\n;MAXZ:" + number(s.max[2]) + "\n";
    return h + generated + thumbnail_blocks(thumbnails);
  }
  h += ";START_OF_HEADER\n;HEADER_VERSION:0.1\n;FLAVOR:Griffin\n";
  h += ";GENERATOR.NAME:hatch3d\n";
  h += std::string(";GENERATOR.VERSION:") + HATCH3D_VERSION + "\n";
  h += std::string(";GENERATOR.BUILD_DATE:") + HATCH3D_BUILD_DATE + "\n";
  h += ";TARGET_MACHINE.NAME:" + one_line(m.name) + "\n";
  for (std::size_t t = 0; t < m.extruders.size(); ++t) {
    if (!info.used[t]) continue;  // as Cura: only the trains that print
    const Extruder& x = m.extruders[t];
    const std::string p = ";EXTRUDER_TRAIN." + std::to_string(t) + ".";
    h += p + "INITIAL_TEMPERATURE:" + number(x.initial_temperature, 1) + "\n";
    h += p + "MATERIAL.VOLUME_USED:" + std::to_string(std::llround(s.filament_mm3[t])) + "\n";
    h += p + "NOZZLE.DIAMETER:" + number(x.nozzle_diameter) + "\n";
    h += p + "NOZZLE.NAME:" + (x.name.empty() ? std::string("unknown") : one_line(x.name)) + "\n";
  }
  h += ";BUILD_PLATE.INITIAL_TEMPERATURE:" + number(m.bed_temperature, 1) + "\n";
  h += ";PRINT.TIME:" + std::to_string(seconds) + "\n";
  h += ";PRINT.GROUPS:1\n";
  h += ";PRINT.SIZE.MIN.X:" + number(s.min[0]) + "\n;PRINT.SIZE.MIN.Y:" + number(s.min[1]) + "\n;PRINT.SIZE.MIN.Z:" +
       number(s.min[2]) + "\n";
  h += ";PRINT.SIZE.MAX.X:" + number(s.max[0]) + "\n;PRINT.SIZE.MAX.Y:" + number(s.max[1]) + "\n;PRINT.SIZE.MAX.Z:" +
       number(s.max[2]) + "\n";
  h += ";SLICE_UUID:" + slice_uuid(body) + "\n";
  h += ";END_OF_HEADER\n";
  return h + generated + thumbnail_blocks(thumbnails);
}

}  // namespace hatch3d::gcode::detail
