// SPDX-License-Identifier: GPL-3.0-or-later
// OFF (Princeton / Geomview Object File Format), ASCII, read by our own line-based reader:
// the keyword [ST][C][N]OFF, then "V F [E]" (on the keyword's line or the next), V vertex lines
// "x y z [nx ny nz] [colour] [s t]" and F face lines "n i1 .. in [colour]"; `#` starts a comment
// anywhere, blank lines are skipped. Coordinates are read in double. COFF vertex colours become
// TexturedMesh::vertex_colors, face colours one material per distinct colour. Normals and
// texture coordinates are read past (an OFF file names no texture image).
// Not CGAL's reader: CGAL 5.5's File_scanner_OFF reads past its vector on COFF lines with too few
// colour numbers and casts out-of-range colours to unsigned char (UB). Not assimp's either: it
// rejects comments and loops for minutes on absurd declared counts.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string_view>

#include "core/error.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

// A token as it may appear in a one-line reason: printable, at most 24 characters.
std::string printable(std::string_view token) {
  std::string s;
  for (char c : token.substr(0, 24)) s += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (token.size() > 24) s += "...";
  return "'" + s + "'";
}

// A whole token as a number (from_chars: locale-independent, no leading '+', which we allow).
bool parse_double(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') {
    t.remove_prefix(1);
    if (!t.empty() && t[0] == '-') return false;
  }
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (end != t.data() + t.size()) return false;
  // Beyond double's range: strtod gives +-inf (refused downstream) or the underflowed value.
  if (ec == std::errc::result_out_of_range) v = std::strtod(std::string(t).c_str(), nullptr);
  return ec == std::errc() || ec == std::errc::result_out_of_range;
}

bool parse_count(std::string_view t, std::uint64_t& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  if (t.empty() || t[0] == '-' || t[0] == '+') return false;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && end == t.data() + t.size();
}

class OffReader {
 public:
  OffReader(const std::string& path, TexturedMesh& out) : path_(path), out_(out) {}

  void read() {
    load_file();
    read_header();
    read_vertices();
    read_faces();
    report();
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const { throw InputError(path_, reason); }
  [[noreturn]] void fail_here(const std::string& what) const {
    fail(what + " (line " + std::to_string(line_) + ")");
  }

  void load_file() {
    std::ifstream in(path_, std::ios::binary);
    if (!in) fail("cannot be opened for reading");
    data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) fail("cannot be read");
    if (data_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;  // UTF-8 byte order mark
  }

  // Splits the next line holding anything but blanks and a comment into tokens_; false at the
  // end of the file. line_ is then that line's number.
  bool next_line() {
    while (pos_ < data_.size()) {
      std::size_t end = data_.find('\n', pos_);
      if (end == std::string::npos) end = data_.size();
      std::string_view text(data_.data() + pos_, end - pos_);
      pos_ = end + 1;
      ++line_;
      const std::size_t hash = text.find('#');
      if (hash != std::string_view::npos) text = text.substr(0, hash);
      tokens_.clear();
      std::size_t i = 0;
      const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
      while (i < text.size()) {
        while (i < text.size() && blank(text[i])) ++i;
        const std::size_t start = i;
        while (i < text.size() && !blank(text[i])) ++i;
        if (i > start) tokens_.push_back(text.substr(start, i - start));
      }
      if (!tokens_.empty()) return true;
    }
    return false;
  }

  void read_header() {
    if (!next_line()) fail("no OFF header: the file holds only blank lines and comments");
    const std::string_view keyword = tokens_[0];
    if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF") {
      if (keyword.find("SKEL") != std::string_view::npos) fail("SKEL files (points and polylines) have no faces to print");
      if (!keyword.empty() && (std::isdigit(static_cast<unsigned char>(keyword[0])) != 0)) {
        fail("no OFF header keyword: the file must start with OFF (or COFF, NOFF, STOFF, ...)");
      }
      fail("not an OFF file: the first word is " + printable(keyword) + ", not [ST][C][N]OFF");
    }
    std::string_view prefix = keyword.substr(0, keyword.size() - 3);
    if (prefix.substr(0, 2) == "ST") { textures_ = true; prefix.remove_prefix(2); }
    if (!prefix.empty() && prefix[0] == 'C') { colors_ = true; prefix.remove_prefix(1); }
    if (!prefix.empty() && prefix[0] == 'N') { normals_ = true; prefix.remove_prefix(1); }
    if (!prefix.empty() && prefix[0] == '4') {
      fail(std::string(keyword) + " is not supported: its vertices have 4 homogeneous coordinates, hatch3d reads 3D x y z");
    }
    if (!prefix.empty() && prefix[0] == 'n') {
      fail(std::string(keyword) + " is not supported: its vertices have a declared dimension, hatch3d reads 3D x y z");
    }
    if (!prefix.empty()) fail("unknown OFF header keyword " + printable(keyword) + " (expected [ST][C][N]OFF)");

    std::vector<std::string_view> counts(tokens_.begin() + 1, tokens_.end());
    if (!counts.empty() && counts[0] == "BINARY") {
      fail("binary OFF (" + std::string(keyword) + " BINARY) is not supported: convert it to ASCII OFF");
    }
    if (counts.empty()) {
      if (!next_line()) fail("the file ends before the counts line \"vertices faces edges\"");
      counts = tokens_;
    }
    if (counts.size() < 2 || counts.size() > 3) {
      fail_here("the counts line should be \"vertices faces [edges]\", not " + std::to_string(counts.size()) + " numbers");
    }
    std::uint64_t v = 0, f = 0, e = 0;
    if (!parse_count(counts[0], v)) fail_here("the vertex count " + printable(counts[0]) + " is not a non-negative integer");
    if (!parse_count(counts[1], f)) fail_here("the face count " + printable(counts[1]) + " is not a non-negative integer");
    if (counts.size() == 3 && !parse_count(counts[2], e)) {
      fail_here("the edge count " + printable(counts[2]) + " is not a non-negative integer");
    }
    // Declared counts far beyond what the file's bytes can hold mean a corrupt header: reject
    // before anything is allocated (each vertex needs at least "0 0 0\n", each face "3 0 0 0\n").
    const double size = static_cast<double>(data_.size());
    if (double(v) * 6 > size || double(f) * 8 > size) {
      fail("the header declares " + std::to_string(v) + " vertices and " + std::to_string(f) +
           " faces, more than a file of " + std::to_string(data_.size()) + " bytes can hold");
    }
    if (v > std::numeric_limits<std::uint32_t>::max()) fail("more than 2^32 - 1 vertices");
    vertex_count_ = static_cast<std::size_t>(v);
    face_count_ = static_cast<std::size_t>(f);
  }

  // Reads tokens_[first, first + n) as a colour (3 or 4 numbers: integers 0-255 or floats
  // 0-1; alpha is ignored). Out-of-range components are clamped and counted.
  std::array<unsigned char, 3> read_color(std::size_t first, std::size_t n) {
    double c[4] = {0, 0, 0, 0};
    bool all_integral = true, has_point = false;
    double max = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::string_view t = tokens_[first + k];
      if (!parse_double(t, c[k])) fail_here("colour component " + printable(t) + " is not a number");
      if (!std::isfinite(c[k])) fail_here("colour component " + printable(t) + " is not a finite number");
      if (k < 3) {
        all_integral = all_integral && std::floor(c[k]) == c[k];
        has_point = has_point || t.find_first_of(".eE") != std::string_view::npos;
        max = std::max(max, c[k]);
      }
    }
    // "192 192 192" and "192.0 128.0 0.0" are 0-255; "0.9 0 0" and "1.0 1.0 1.0" are 0-1.
    const bool bytes = all_integral && (!has_point || max > 1);
    std::array<unsigned char, 3> rgb{};
    for (int k = 0; k < 3; ++k) {
      double value = bytes ? c[k] : c[k] * 255;  // truncated like CGAL: 0.9 is 229
      if (value < 0 || value > 255) {
        if (clamped_colors_++ == 0) first_clamp_line_ = line_;
        value = std::clamp(value, 0.0, 255.0);
      }
      rgb[k] = static_cast<unsigned char>(value);
    }
    return rgb;
  }

  void read_vertices() {
    const std::size_t need = 3 + (normals_ ? 3 : 0) + (textures_ ? 2 : 0);
    out_.positions.reserve(vertex_count_);
    std::vector<Rgba> colors;
    for (std::size_t i = 0; i < vertex_count_; ++i) {
      if (!next_line()) {
        fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(vertex_count_) +
             " vertices its header declares");
      }
      if (tokens_.size() < need) {
        fail_here("vertex " + std::to_string(i) + " has " + std::to_string(tokens_.size()) + " numbers, fewer than the " +
                  std::to_string(need) + " of x y z" + (normals_ ? " nx ny nz" : "") + (textures_ ? " s t" : ""));
      }
      double x[3];
      for (int k = 0; k < 3; ++k) {
        if (!parse_double(tokens_[k], x[k])) fail_here("vertex " + std::to_string(i) + ": " + printable(tokens_[k]) + " is not a number");
      }
      out_.positions.push_back({x[0], x[1], x[2]});
      if (!colors_) continue;  // extra numbers on a plain OFF vertex line are ignored, as CGAL did
      const std::size_t first = 3 + (normals_ ? 3 : 0);
      const std::size_t n = tokens_.size() - need;
      if (n == 0) continue;
      if (n == 1) {
        ++color_map_indices_;
      } else if (n == 3 || n == 4) {
        const auto rgb = read_color(first, n);
        colors.resize(i, Rgba{});  // filled only when every vertex has a colour
        colors.push_back({rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 1.0});
        ++colored_vertices_;
      } else {
        fail_here("vertex " + std::to_string(i) + " has " + std::to_string(n) +
                  " colour numbers; a COFF colour is 1 (a colour-map index), 3 (RGB) or 4 (RGBA) numbers");
      }
    }
    if (colored_vertices_ == vertex_count_ && vertex_count_ > 0) out_.vertex_colors = std::move(colors);
  }

  void read_faces() {
    out_.triangles.reserve(face_count_);
    out_.corner_uv.reserve(face_count_);
    out_.has_uv.reserve(face_count_);
    out_.triangle_material.reserve(face_count_);
    out_.triangle_part.reserve(face_count_);
    std::map<std::array<unsigned char, 3>, std::int32_t> material_of_color;
    std::vector<std::uint32_t> polygon;
    std::vector<Vec3> corners;
    std::vector<std::array<std::uint32_t, 3>> local;
    for (std::size_t f = 0; f < face_count_; ++f) {
      if (!next_line()) {
        fail("the file ends after " + std::to_string(f) + " of the " + std::to_string(face_count_) +
             " faces its header declares");
      }
      ++out_.report.file_faces;
      std::uint64_t n = 0;
      if (!parse_count(tokens_[0], n)) fail_here("face " + std::to_string(f) + ": the corner count " + printable(tokens_[0]) + " is not a non-negative integer");
      if (n > tokens_.size() - 1) {
        fail_here("face " + std::to_string(f) + " declares " + std::to_string(n) + " corners but lists " +
                  std::to_string(tokens_.size() - 1) + " numbers");
      }
      polygon.clear();
      corners.clear();
      for (std::size_t k = 1; k <= n; ++k) {
        std::uint64_t v = 0;
        if (!parse_count(tokens_[k], v)) {
          fail_here("face " + std::to_string(f) + ": corner " + printable(tokens_[k]) + " is not a vertex index (0, 1, 2, ...)");
        }
        if (v >= vertex_count_) {
          fail_here("face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " but the file has " +
                    std::to_string(vertex_count_) + " vertices (indices from 0)");
        }
        polygon.push_back(static_cast<std::uint32_t>(v));
        corners.push_back(out_.positions[v]);
      }
      // Face colours, in any OFF (Geomview reads them whatever the header's C says).
      std::int32_t material = -1;
      const std::size_t extra = tokens_.size() - 1 - n;
      if (extra == 1) {
        ++color_map_indices_;
      } else if (extra == 3 || extra == 4) {
        const auto key = read_color(1 + n, extra);
        const auto [it, inserted] = material_of_color.emplace(key, static_cast<std::int32_t>(out_.materials.size()));
        if (inserted) {
          Material m;
          m.name = "face colour " + std::to_string(key[0]) + " " + std::to_string(key[1]) + " " + std::to_string(key[2]);
          m.base_color = {key[0] / 255.0, key[1] / 255.0, key[2] / 255.0, 1.0};
          out_.materials.push_back(m);
        }
        material = it->second;
      } else if (extra != 0) {
        fail_here("face " + std::to_string(f) + " has " + std::to_string(extra) + " numbers after its " + std::to_string(n) +
                  " corners; a face colour is 1 (a colour-map index), 3 (RGB) or 4 (RGBA) numbers");
      }
      if (n < 3) {
        ++short_faces_;
        continue;
      }
      if (n > kMaxEarClippingCorners) ++huge_polygons_;
      local.clear();
      triangulate_polygon(corners, local);
      out_.report.file_triangles += local.size();
      for (const auto& tri : local) {
        out_.triangles.push_back({polygon[tri[0]], polygon[tri[1]], polygon[tri[2]]});
        out_.corner_uv.push_back({});
        out_.has_uv.push_back(0);
        out_.triangle_material.push_back(material);
        out_.triangle_part.push_back(0);
      }
    }
  }

  void report() {
    MeshReport& r = out_.report;
    r.format = "off";
    r.parts = 1;
    r.file_vertices = vertex_count_;
    if (short_faces_ > 0) r.warnings.push_back("OFF: skipped " + std::to_string(short_faces_) + " faces with fewer than three corners");
    if (colored_vertices_ > 0 && colored_vertices_ < vertex_count_) {
      r.warnings.push_back("OFF: only " + std::to_string(colored_vertices_) + " of " + std::to_string(vertex_count_) +
                           " vertices have a colour; vertex colours ignored");
    }
    if (color_map_indices_ > 0) {
      r.warnings.push_back("OFF: ignored " + std::to_string(color_map_indices_) + " colour-map indices (a single colour number)");
    }
    if (clamped_colors_ > 0) {
      r.warnings.push_back("OFF: clamped " + std::to_string(clamped_colors_) +
                           " colour components outside 0-255 (or 0-1), the first on line " + std::to_string(first_clamp_line_));
    }
    if (huge_polygons_ > 0) {
      r.warnings.push_back(std::to_string(huge_polygons_) + " faces with more than " + std::to_string(kMaxEarClippingCorners) +
                           " corners were triangulated as fans");
    }
    if (out_.triangles.empty()) fail(short_faces_ > 0 ? "no faces (every face has fewer than three corners)" : "no faces");
  }

  const std::string& path_;
  TexturedMesh& out_;
  std::string data_;
  std::size_t pos_ = 0, line_ = 0;
  std::vector<std::string_view> tokens_;
  bool textures_ = false, colors_ = false, normals_ = false;
  std::size_t vertex_count_ = 0, face_count_ = 0;
  std::size_t colored_vertices_ = 0, color_map_indices_ = 0, clamped_colors_ = 0, first_clamp_line_ = 0;
  std::size_t short_faces_ = 0, huge_polygons_ = 0;
};

}  // namespace

FileConventions import_off(const std::string& path, TexturedMesh& out) {
  OffReader(path, out).read();
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
