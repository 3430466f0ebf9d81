// SPDX-License-Identifier: GPL-3.0-or-later
// OBJ read by our own parser (exact numbers, 64-bit indices checked, any corner count,
// compact storage), MTL through tinyobjloader's LoadMtl. Polygons keep every corner's own
// vertex and texcoord index; we triangulate them ourselves.
//
// The file is read in chunks of whole lines on every core. A first parallel pass counts the
// lines and the `v` and `vt` lines of each chunk, so that the second (the parse) knows each
// chunk's first line number and vertex and texcoord numbers: relative indices and messages come
// out as a single pass gives them. What depends on earlier lines in other ways (the faces
// before a message, `usemtl`, `mtllib`, `g`/`o`) is recorded per chunk and resolved in file
// order afterwards; the first error in file order is the one reported.
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "core/error.h"
#include "internal/huge_pages.h"
#include "internal/import.h"

namespace hatch3d::mesh::detail {
namespace {

constexpr std::uint32_t kNone = 0xFFFFFFFFu;
// Small enough for a few chunks per core on meshes of a few MB, large enough that the
// per-chunk bookkeeping does not show.
constexpr std::uint64_t kChunkBytes = std::uint64_t{1} << 20;
constexpr std::size_t kReadBytes = std::size_t{1} << 18;

struct Face {
  std::uint32_t first = 0, count = 0;  // into the chunk's corner_v / corner_vt
  std::int32_t material = -1, part = 0;
  std::size_t line = 0;
};

// A line that changes the reader's state, with how many of the chunk's faces precede it.
struct StateLine {
  enum Kind : std::uint8_t { group, use_material, material_library } kind = group;
  std::uint32_t faces_before = 0;
  std::string text;
};

// A parse error; `face` (1-based within the chunk, 0: none) becomes "face N" once the faces
// of the chunks before are counted.
struct ChunkError {
  std::size_t line = 0;
  std::size_t face = 0;
  std::string text;
};

// The lines that start in [from, to). About 8 bytes per corner (tinyobjloader's per-face
// vectors took ~200 MB for a million triangles); positions and texcoords go straight into the
// file's arrays.
struct Chunk {
  std::uint64_t from = 0, to = 0;
  std::size_t lines = 0, v = 0, vt = 0;                   // counted by the first pass
  std::size_t f = 0;  // `f` lines, also counted first: room for the faces, none grown by copying
  std::size_t first_line = 1, first_v = 0, first_vt = 0;  // of the chunks before, plus one line
  std::vector<Face> faces;
  std::vector<std::uint32_t> corner_v, corner_vt;  // resolved, 0-based; kNone: no texcoord
  std::vector<Rgba> colors;                        // while every `v` line of the chunk has r g b
  bool every_vertex_colored = true;
  std::size_t lines_and_points = 0, short_faces = 0, huge_polygons = 0;
  std::vector<StateLine> state_lines;
  std::optional<ChunkError> error;
  std::exception_ptr exception;  // anything else, e.g. bad_alloc
  std::size_t first_face = 0, first_triangle = 0, triangles = 0;
};

struct ObjFile {
  std::vector<Vec3> positions;
  std::vector<Vec2> texcoords;
  std::vector<Chunk> chunks;
  bool every_vertex_colored = true;
  std::size_t faces = 0, triangles = 0;
  std::size_t lines_and_points = 0;
  std::size_t short_faces = 0;       // `f` lines with fewer than three corners, skipped
  std::size_t parts = 0;             // groups/objects that hold faces
  std::vector<std::string> mtllibs;  // as written, in order
  std::vector<tinyobj::material_t> materials;
  std::map<std::string, int> material_ids;
  std::vector<std::string> warnings;
};

class FileDescriptor {
 public:
  explicit FileDescriptor(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {}
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

// Lines of a file through a small window read with pread, so that chunks read on their own.
// Lines end at LF, CRLF or a lone CR (old Mac exports).
class LineReader {
 public:
  struct Line {
    const char* begin;
    const char* end;
    bool terminated;
    std::uint64_t next;  // where the next line starts
  };

  LineReader(int fd, std::uint64_t size) : fd_(fd), size_(size), buffer_(kReadBytes) {}

  // The line from offset `start` (never less than the previous call's) to the first line end.
  Line at(std::uint64_t start) {
    for (;;) {
      if (start < offset_ || start >= offset_ + length_) fill_from(start);
      const char* b = buffer_.data() + (start - offset_);
      const char* e = buffer_.data() + length_;
      const char* t = has_cr_ ? find_line_end(b, e) : static_cast<const char*>(std::memchr(b, '\n', length_ - (start - offset_)));
      if (!t) t = e;
      const bool at_file_end = offset_ + length_ >= size_;
      if (t == e) {
        if (at_file_end) return {b, e, false, start + static_cast<std::uint64_t>(e - b)};
        fill_from(start);
        continue;
      }
      if (*t == '\r' && t + 1 == e && !at_file_end) {  // CR LF may straddle the window's end
        fill_from(start);
        continue;
      }
      const bool crlf = *t == '\r' && t + 1 < e && t[1] == '\n';
      return {b, t, true, start + static_cast<std::uint64_t>(t - b) + (crlf ? 2 : 1)};
    }
  }

 private:
  static const char* find_line_end(const char* b, const char* e) {
    while (b < e && *b != '\n' && *b != '\r') ++b;
    return b;
  }

  // Keeps what is left from `start` on, grows the window if that fills it (a very long line).
  void fill_from(std::uint64_t start) {
    std::size_t keep = 0;
    if (start >= offset_ && start < offset_ + length_) {
      keep = static_cast<std::size_t>(offset_ + length_ - start);
      std::memmove(buffer_.data(), buffer_.data() + (start - offset_), keep);
    }
    if (keep == buffer_.size()) buffer_.resize(buffer_.size() * 2);
    offset_ = start;
    length_ = keep;
    while (length_ < buffer_.size() && offset_ + length_ < size_) {
      const ssize_t n = ::pread(fd_, buffer_.data() + length_, buffer_.size() - length_, static_cast<off_t>(offset_ + length_));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {  // a read error or a file that shrank: its end, as fread would see it
        size_ = offset_ + length_;
        break;
      }
      length_ += static_cast<std::size_t>(n);
    }
    has_cr_ = std::memchr(buffer_.data(), '\r', length_) != nullptr;
  }

  int fd_;
  std::uint64_t size_;
  std::vector<char> buffer_;
  std::uint64_t offset_ = 0;
  std::size_t length_ = 0;
  bool has_cr_ = false;
};

// Calls on_line(begin, end, terminated) for each line that starts in [from, to).
template <class OnLine>
void for_each_line(LineReader& reader, std::uint64_t from, std::uint64_t to, OnLine&& on_line) {
  // The first line start at or after `from` is where the line through byte from - 1 ends.
  std::uint64_t start = from == 0 ? 0 : reader.at(from - 1).next;
  while (start < to) {
    const LineReader::Line line = reader.at(start);
    on_line(line.begin, line.end, line.terminated);
    start = line.next;
  }
}

const char* skip_blanks(const char* c, const char* end) {
  while (c < end && (*c == ' ' || *c == '\t')) ++c;
  return c;
}

// The first pass's test for the word the parser sees: `word` then a blank, '#' or the end.
bool starts_with_word(const char* c, const char* end, std::string_view word) {
  if (static_cast<std::size_t>(end - c) < word.size() || std::memcmp(c, word.data(), word.size()) != 0) return false;
  c += word.size();
  return c == end || *c == ' ' || *c == '\t' || *c == '#';
}

// A double as from_chars reads it (correctly rounded; tinyobjloader's parser can be one ulp
// off, which moves vertices off the planes a user put them on), with an optional '+'.
const char* parse_double(const char* c, const char* end, double& value) {
  c = skip_blanks(c, end);
  if (c < end && *c == '+') ++c;
  const auto result = std::from_chars(c, end, value);
  if (result.ec == std::errc::result_out_of_range) {
    // Overflow or underflow: strtod says which (inf or 0); the finiteness check names it.
    const std::string token(c, result.ptr);
    value = std::strtod(token.c_str(), nullptr);
    return result.ptr;
  }
  return result.ec == std::errc() ? result.ptr : nullptr;
}

// Parses one chunk: positions and texcoords into the file's arrays at the chunk's place.
class ChunkParser {
 public:
  ChunkParser(Chunk& chunk, ObjFile& file) : c_(chunk), positions_(file.positions.data()), texcoords_(file.texcoords.data()) {
    // Triangles in most files; larger polygons grow the corner arrays.
    c_.faces.reserve(c_.f);
    c_.corner_v.reserve(3 * c_.f);
    c_.corner_vt.reserve(3 * c_.f);
  }

  void line(const char* begin, const char* end, std::size_t line_number) {
    line_ = line_number;
    begin = skip_blanks(begin, end);
    end = std::find(begin, end, '#');
    while (end > begin && (end[-1] == ' ' || end[-1] == '\t')) --end;
    const char* word_end = begin;
    while (word_end < end && *word_end != ' ' && *word_end != '\t') ++word_end;
    const std::string_view word(begin, static_cast<std::size_t>(word_end - begin));
    const char* rest = word_end;
    if (word == "v") vertex(rest, end);
    else if (word == "vt") texcoord(rest, end);
    else if (word == "f") face(rest, end);
    else if (word == "l" || word == "p") ++c_.lines_and_points;
    else if (word == "o" || word == "g") state(StateLine::group, {});
    else if (word == "usemtl") state(StateLine::use_material, std::string(skip_blanks(rest, end), end));
    else if (word == "mtllib") state(StateLine::material_library, std::string(rest, end));
    // vn, vp, s, curves and anything else: not used for printing.
  }

 private:
  [[noreturn]] void fail(std::string what) const { throw ChunkError{line_, 0, std::move(what)}; }
  [[noreturn]] void fail_face(std::string what) const { throw ChunkError{line_, c_.faces.size() + 1, std::move(what)}; }

  void vertex(const char* c, const char* end) {
    const std::size_t number = c_.first_v + v_ + 1;
    // NaN and infinity are the only words from_chars reads: letters are looked for only when
    // a number is not finite or the line is wrong, their message coming first as before.
    const auto check_letters = [&] {
      for (const char* k = c; k < end; ++k) {
        if (std::isalpha(static_cast<unsigned char>(*k)) && *k != 'e' && *k != 'E') {
          fail("vertex " + std::to_string(number) + " has a coordinate that is not a finite number (NaN or infinite)");
        }
      }
    };
    const auto bad = [&](const char* what) {
      check_letters();
      fail("vertex " + std::to_string(number) + what);
    };
    std::array<double, 7> v{};
    int n = 0;
    const char* p = c;
    for (; n < 7; ++n) {
      if (skip_blanks(p, end) == end) break;
      p = parse_double(p, end, v[n]);
      if (!p) bad(" has a coordinate that is not a number");
    }
    if (skip_blanks(p, end) != end) bad(" has more than 7 numbers");
    for (int k = 0; k < n; ++k) {
      if (!std::isfinite(v[k])) check_letters();  // 1e999 is no NaN: require_finite_positions names it
    }
    if (n < 3) bad(" has fewer than three coordinates");
    if (v_ >= c_.v) fail("the file changed while it was read");
    positions_[c_.first_v + v_] = {v[0], v[1], v[2]};
    ++v_;
    if (n == 6 && c_.every_vertex_colored) {
      c_.colors.push_back({v[3], v[4], v[5], 1.0});
    } else if (c_.every_vertex_colored) {
      c_.every_vertex_colored = false;
      c_.colors = {};
    }
  }

  void texcoord(const char* c, const char* end) {
    Vec2 uv{0, 0};
    for (int k = 0; k < 2 && skip_blanks(c, end) != end; ++k) {
      c = parse_double(c, end, uv[k]);
      if (!c) fail("texture coordinate " + std::to_string(c_.first_vt + vt_ + 1) + " is not a number");
    }
    if (vt_ >= c_.vt) fail("the file changed while it was read");
    texcoords_[c_.first_vt + vt_] = uv;
    ++vt_;
  }

  // An OBJ index: 1-based, or negative counting back from the last one defined so far.
  std::uint32_t resolve(long long index, std::size_t defined, const char* what) const {
    if (index == 0) fail_face(std::string(" has ") + what + " index 0 (OBJ counts from 1)");
    const long long resolved = index > 0 ? index - 1 : static_cast<long long>(defined) + index;
    if (resolved < 0) {
      fail_face(std::string(" refers to ") + what + " " + std::to_string(index) + " but only " + std::to_string(defined) +
                " precede it");
    }
    if (resolved >= static_cast<long long>(kNone)) {
      fail_face(std::string(" refers to ") + what + " " + std::to_string(index) + ", beyond the 4294967294 that can be indexed");
    }
    return static_cast<std::uint32_t>(resolved);
  }

  void face(const char* c, const char* end) {
    Face face;
    face.first = static_cast<std::uint32_t>(c_.corner_v.size());
    face.line = line_;
    bool all_uv = true;
    while ((c = skip_blanks(c, end)) < end) {
      // v, v/vt, v//vn or v/vt/vn
      long long v = 0, vt = 0;
      auto r = std::from_chars(c, end, v);
      if (r.ec != std::errc()) fail_face(" has a corner that is not an index");
      c = r.ptr;
      bool has_vt = false;
      if (c < end && *c == '/') {
        ++c;
        if (c == end || *c == ' ' || *c == '\t') fail_face(" has a corner cut short after '/'");
        if (*c != '/') {
          r = std::from_chars(c, end, vt);
          if (r.ec != std::errc()) fail_face(" has a texture index that is not a number");
          c = r.ptr;
          has_vt = true;
        }
        if (c < end && *c == '/') {
          ++c;
          long long vn = 0;  // normals are not used, but must be there
          r = std::from_chars(c, end, vn);
          if (r.ec != std::errc()) fail_face(" has a normal index that is not a number");
          c = r.ptr;
        }
      }
      if (c < end && *c != ' ' && *c != '\t') fail_face(" has a malformed corner");
      c_.corner_v.push_back(resolve(v, c_.first_v + v_, "vertex"));
      c_.corner_vt.push_back(has_vt ? resolve(vt, c_.first_vt + vt_, "texture coordinate") : kNone);
      all_uv = all_uv && has_vt;
    }
    face.count = static_cast<std::uint32_t>(c_.corner_v.size() - face.first);
    if (face.count < 3) {  // a point or a line written as a face: nothing to print
      c_.corner_v.resize(face.first);
      c_.corner_vt.resize(face.first);
      ++c_.short_faces;
      return;
    }
    if (!all_uv) std::fill(c_.corner_vt.begin() + face.first, c_.corner_vt.end(), kNone);
    c_.faces.push_back(face);
    c_.triangles += face.count - 2;
  }

  void state(StateLine::Kind kind, std::string text) {
    c_.state_lines.push_back({kind, static_cast<std::uint32_t>(c_.faces.size()), std::move(text)});
  }

  Chunk& c_;
  Vec3* positions_;
  Vec2* texcoords_;
  std::size_t line_ = 0, v_ = 0, vt_ = 0;
};

// Groups and materials in file order, as one pass over the file would see them.
class StateReplay {
 public:
  StateReplay(const std::string& path, ObjFile& file) : base_dir_(std::filesystem::path(path).parent_path().string()), f_(file) {}

  void chunk(Chunk& chunk) {
    std::size_t done = 0;
    const auto faces_until = [&](std::size_t n) {
      for (std::size_t k = done; k < n; ++k) {
        chunk.faces[k].material = material_;
        chunk.faces[k].part = static_cast<std::int32_t>(f_.parts);
      }
      if (n > done) part_has_faces_ = true;
      done = n;
    };
    for (const StateLine& s : chunk.state_lines) {
      faces_until(s.faces_before);
      if (s.kind == StateLine::group) new_part();
      else if (s.kind == StateLine::use_material) use_material(s.text);
      else material_library(s.text);
    }
    faces_until(chunk.faces.size());
    chunk.state_lines = {};
  }

  void finish() {
    if (part_has_faces_) ++f_.parts;
  }

 private:
  void new_part() {
    if (part_has_faces_) ++f_.parts;
    part_has_faces_ = false;
  }

  void use_material(const std::string& name) {
    const auto it = f_.material_ids.find(name);
    material_ = it == f_.material_ids.end() ? -1 : it->second;
    if (material_ < 0 && !name.empty() && missing_materials_.insert(name).second) {
      f_.warnings.push_back("material '" + name + "' is not defined in any material library");
    }
  }

  // Like tinyobjloader: the names on one line are alternatives, the first that opens is read.
  void material_library(const std::string& text) {
    std::istringstream names(text);
    std::vector<std::string> tried;
    for (std::string name; names >> name;) {
      f_.mtllibs.push_back(name);
      std::replace(name.begin(), name.end(), '\\', '/');
      const std::string mtl = (std::filesystem::path(base_dir_) / name).string();
      tried.push_back(name);
      std::ifstream in(mtl);
      if (!in) continue;
      std::string warning, error;
      tinyobj::LoadMtl(&f_.material_ids, &f_.materials, &in, &warning, &error);
      std::istringstream lines(warning + error);
      for (std::string l; std::getline(lines, l);) {
        if (!l.empty()) f_.warnings.push_back(name + ": " + l);
      }
      return;
    }
    if (!tried.empty()) f_.warnings.push_back("material library " + tried.front() + " not found");
  }

  std::string base_dir_;
  ObjFile& f_;
  std::int32_t material_ = -1;
  bool part_has_faces_ = false;
  std::set<std::string> missing_materials_;
};

// Throws the first error in file order: a chunk's error or exception comes after everything
// the chunks before it read without one.
void throw_first_error(const std::string& path, const std::vector<Chunk>& chunks) {
  std::size_t faces = 0;
  for (const Chunk& chunk : chunks) {
    if (chunk.error) {
      const ChunkError& e = *chunk.error;
      const std::string face = e.face > 0 ? "face " + std::to_string(faces + e.face) : std::string();
      throw InputError(path, face + e.text + " (line " + std::to_string(e.line) + ")");
    }
    if (chunk.exception) std::rethrow_exception(chunk.exception);
    faces += chunk.faces.size();
  }
}

// Runs `work` on every chunk in parallel, skipping those after one that failed.
template <class Work>
void each_chunk(std::vector<Chunk>& chunks, Work&& work) {
  std::atomic<std::size_t> first_failed{chunks.size()};
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t i) {
    if (i > first_failed.load(std::memory_order_relaxed)) return;
    Chunk& chunk = chunks[i];
    try {
      work(chunk);
    } catch (const ChunkError& e) {
      chunk.error = e;
    } catch (...) {
      chunk.exception = std::current_exception();
    }
    if (chunk.error || chunk.exception) {
      for (std::size_t seen = first_failed.load(); i < seen && !first_failed.compare_exchange_weak(seen, i);) {
      }
    }
  });
}

ObjFile read_obj(const std::string& path) {
  const FileDescriptor fd(path);
  struct stat status {};
  if (fd.get() < 0 || ::fstat(fd.get(), &status) != 0) throw InputError(path, "cannot be opened for reading");
  const std::uint64_t size = static_cast<std::uint64_t>(status.st_size);

  ObjFile file;
  const std::size_t chunk_count = static_cast<std::size_t>(std::max<std::uint64_t>(1, (size + kChunkBytes - 1) / kChunkBytes));
  file.chunks.resize(chunk_count);
  for (std::size_t i = 0; i < chunk_count; ++i) {
    file.chunks[i].from = size * i / chunk_count;
    file.chunks[i].to = size * (i + 1) / chunk_count;
  }

  // First pass: lines, `v` and `vt` lines per chunk; prefix sums place each chunk.
  tbb::parallel_for(std::size_t{0}, chunk_count, [&](std::size_t i) {
    Chunk& chunk = file.chunks[i];
    LineReader reader(fd.get(), size);
    for_each_line(reader, chunk.from, chunk.to, [&](const char* b, const char* e, bool terminated) {
      b = skip_blanks(b, e);
      if (starts_with_word(b, e, "v")) ++chunk.v;
      else if (starts_with_word(b, e, "vt")) ++chunk.vt;
      else if (starts_with_word(b, e, "f")) ++chunk.f;
      chunk.lines += terminated ? 1 : 0;
    });
  });
  std::size_t lines = 1, v = 0, vt = 0;
  for (Chunk& chunk : file.chunks) {
    chunk.first_line = lines;
    chunk.first_v = v;
    chunk.first_vt = vt;
    lines += chunk.lines;
    v += chunk.v;
    vt += chunk.vt;
  }
  // Faulted in by every core, then zeroed side by side (each resize on one thread). Reserved
  // one after the other, not side by side: so, one core populated for 80 ms while the other
  // slept (as if an allocation waits for the memory-map lock a population holds).
  reserve_faulted_in(file.positions, v);
  reserve_faulted_in(file.texcoords, vt);
  tbb::parallel_invoke([&] { file.positions.resize(v); }, [&] { file.texcoords.resize(vt); });

  each_chunk(file.chunks, [&](Chunk& chunk) {
    LineReader reader(fd.get(), size);
    ChunkParser parser(chunk, file);
    std::size_t line = chunk.first_line;
    for_each_line(reader, chunk.from, chunk.to, [&](const char* b, const char* e, bool terminated) {
      parser.line(b, e, line);
      line += terminated ? 1 : 0;
    });
  });
  throw_first_error(path, file.chunks);

  StateReplay replay(path, file);
  for (Chunk& chunk : file.chunks) {
    replay.chunk(chunk);
    file.every_vertex_colored = file.every_vertex_colored && chunk.every_vertex_colored;
    file.lines_and_points += chunk.lines_and_points;
    file.short_faces += chunk.short_faces;
    chunk.first_face = file.faces;
    chunk.first_triangle = file.triangles;
    file.faces += chunk.faces.size();
    file.triangles += chunk.triangles;
  }
  replay.finish();
  return file;
}

// The triangles of one chunk's faces into their place in `out`; the chunk's faces are freed.
void triangulate_chunk(const std::string& path, const ObjFile& file, Chunk& chunk, TexturedMesh& out) {
  const std::size_t vertex_count = file.positions.size();
  const std::size_t texcoord_count = file.texcoords.size();
  std::size_t t = chunk.first_triangle;
  std::vector<Vec3> corners;
  std::vector<std::array<std::uint32_t, 3>> local;
  for (std::size_t f = 0; f < chunk.faces.size(); ++f) {
    const Face& face = chunk.faces[f];
    const std::uint32_t* v = chunk.corner_v.data() + face.first;
    const std::uint32_t* vt = chunk.corner_vt.data() + face.first;
    corners.clear();
    for (std::uint32_t k = 0; k < face.count; ++k) {
      if (v[k] >= vertex_count) {
        throw InputError(path, "face " + std::to_string(chunk.first_face + f + 1) + " (line " + std::to_string(face.line) +
                                   ") refers to vertex " + std::to_string(std::uint64_t{v[k]} + 1) + " but the file has " +
                                   std::to_string(vertex_count) + " vertices");
      }
      if (vt[k] != kNone && vt[k] >= texcoord_count) {
        throw InputError(path, "face " + std::to_string(chunk.first_face + f + 1) + " (line " + std::to_string(face.line) +
                                   ") refers to texture coordinate " + std::to_string(std::uint64_t{vt[k]} + 1) +
                                   " but the file has " + std::to_string(texcoord_count));
      }
      corners.push_back(file.positions[v[k]]);
    }
    const bool face_has_uv = vt[0] != kNone;  // a face's corners all have one or none have
    const std::int32_t material =
        (face.material >= 0 && static_cast<std::size_t>(face.material) < out.materials.size()) ? face.material : -1;
    local.clear();
    if (triangulate_polygon(corners, local) != face.count - 2) throw std::logic_error("OBJ: polygon not triangulated");
    if (face.count > kMaxEarClippingCorners) ++chunk.huge_polygons;
    for (const auto& tri : local) {
      std::array<std::uint32_t, 3> triangle{};
      std::array<Vec2, 3> uv{};
      for (int c = 0; c < 3; ++c) {
        triangle[c] = v[tri[c]];
        if (face_has_uv) uv[c] = file.texcoords[vt[tri[c]]];
      }
      out.triangles[t] = triangle;
      out.corner_uv[t] = uv;
      out.has_uv[t] = face_has_uv ? 1 : 0;
      out.triangle_material[t] = material;
      out.triangle_part[t] = face.part;
      ++t;
    }
  }
  chunk.faces = {};
  chunk.corner_v = {};
  chunk.corner_vt = {};
}

}  // namespace

FileConventions import_obj(const std::string& path, TexturedMesh& out) {
  namespace fs = std::filesystem;
  const std::string base_dir = fs::path(path).parent_path().string();
  ObjFile file = read_obj(path);
  for (const std::string& w : file.warnings) out.report.warnings.push_back("OBJ: " + w);
  if (file.short_faces > 0) {
    out.report.warnings.push_back("OBJ: skipped " + std::to_string(file.short_faces) + " faces with fewer than three corners");
  }

  // Texture names are relative to the MTL file; the OBJ's folder is tried last.
  std::vector<std::string> texture_dirs;
  for (const std::string& mtl : file.mtllibs) {
    std::string cleaned = mtl;
    std::replace(cleaned.begin(), cleaned.end(), '\\', '/');
    const std::string dir = (fs::path(base_dir) / fs::path(cleaned).parent_path()).lexically_normal().string();
    if (std::find(texture_dirs.begin(), texture_dirs.end(), dir) == texture_dirs.end()) texture_dirs.push_back(dir);
  }
  if (std::find(texture_dirs.begin(), texture_dirs.end(), base_dir) == texture_dirs.end()) texture_dirs.push_back(base_dir);

  const std::size_t vertex_count = file.positions.size();
  out.report.format = "obj";
  out.report.file_vertices = vertex_count;
  out.report.parts = file.parts;
  if (file.every_vertex_colored && vertex_count > 0) {
    out.vertex_colors.reserve(vertex_count);
    for (Chunk& chunk : file.chunks) {
      out.vertex_colors.insert(out.vertex_colors.end(), chunk.colors.begin(), chunk.colors.end());
      chunk.colors = {};
    }
  }

  for (const tinyobj::material_t& m : file.materials) {
    Material material;
    material.name = m.name;
    material.base_color = {m.diffuse[0], m.diffuse[1], m.diffuse[2], m.dissolve};
    if (!m.diffuse_texname.empty()) {
      TextureRef texture;
      texture.name = m.diffuse_texname;
      for (const std::string& dir : texture_dirs) {
        if (texture.path.empty()) texture.path = resolve_texture_path(dir, m.diffuse_texname);
      }
      texture.exists = !texture.path.empty();
      if (!texture.exists) texture.path = (fs::path(base_dir) / m.diffuse_texname).string();
      // Materials often share an image: keep one TextureRef per resolved path.
      int found = -1;
      for (std::size_t t = 0; t < out.textures.size(); ++t) {
        if (out.textures[t].path == texture.path) found = static_cast<int>(t);
      }
      if (found < 0) {
        found = static_cast<int>(out.textures.size());
        out.textures.push_back(std::move(texture));
      }
      material.texture = found;
    }
    out.materials.push_back(std::move(material));
  }

  // Every face's triangles have their place (n - 2 per n-gon), so chunks fill them in parallel.
  // As the positions above: faulted in by every core, one array after the other, then zeroed
  // side by side.
  const std::size_t n = file.triangles;
  reserve_faulted_in(out.corner_uv, n);
  reserve_faulted_in(out.triangles, n);
  reserve_faulted_in(out.triangle_material, n);
  reserve_faulted_in(out.triangle_part, n);
  reserve_faulted_in(out.has_uv, n);
  tbb::parallel_invoke([&] { out.corner_uv.resize(n); }, [&] { out.triangles.resize(n); },
                       [&] { out.triangle_material.resize(n), out.triangle_part.resize(n), out.has_uv.resize(n); });
  each_chunk(file.chunks, [&](Chunk& chunk) { triangulate_chunk(path, file, chunk, out); });
  std::size_t huge_polygons = 0;
  for (const Chunk& chunk : file.chunks) {
    if (chunk.exception) std::rethrow_exception(chunk.exception);  // the first face in file order
    huge_polygons += chunk.huge_polygons;
  }
  out.report.file_faces = file.faces;
  out.report.file_triangles = file.triangles;
  out.positions = std::move(file.positions);
  if (huge_polygons > 0) {
    out.report.warnings.push_back(std::to_string(huge_polygons) + " faces with more than " +
                                  std::to_string(kMaxEarClippingCorners) + " corners were triangulated as fans");
  }
  if (out.triangles.empty()) {
    throw InputError(path, file.lines_and_points + file.short_faces > 0 ? "no faces (the file has only lines or points)" : "no faces");
  }
  return FileConventions{Unit::mm, UpAxis::z};
}

}  // namespace hatch3d::mesh::detail
