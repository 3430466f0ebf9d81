// SPDX-License-Identifier: GPL-3.0-or-later
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "internal/image_decoders.h"
#include "texture/texture.h"

namespace hatch3d::texture {
namespace {

using detail::ImageBytes;
using detail::ImageError;
using detail::ImageHeader;

// OIIO chooses its reader from the file name's extension, so embedded bytes get a synthetic
// name: from the hint ("png", ".png", "image/png"), else from the magic bytes.
std::string embedded_filename(const mesh::TextureRef& texture) {
  std::string ext = texture.format_hint;
  if (const auto slash = ext.rfind('/'); slash != std::string::npos) ext = ext.substr(slash + 1);
  if (!ext.empty() && ext[0] == '.') ext = ext.substr(1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext.empty()) {
    const auto& b = texture.bytes;
    auto starts = [&b](std::initializer_list<unsigned char> magic) {
      return b.size() >= magic.size() && std::equal(magic.begin(), magic.end(), b.begin());
    };
    if (starts({'G', 'I', 'F', '8'})) ext = "gif";
    else if (starts({'B', 'M'})) ext = "bmp";
    else if (b.size() >= 12 && starts({'R', 'I', 'F', 'F'}) && b[8] == 'W' && b[9] == 'E' &&
             b[10] == 'B' && b[11] == 'P')
      ext = "webp";
    else ext = "png";  // glTF allows PNG and JPEG only; PNG's reader gives a clear error
  }
  return "embedded." + ext;
}

}  // namespace

void detail::check_header(const ImageHeader& h, const char* what) {
  if (h.width <= 0 || h.height <= 0) throw ImageError("image has zero size");
  if (h.channels < 1 || h.channels > 4) throw ImageError("image has no usable channels");
  constexpr std::size_t kMaxPixels = std::size_t(1) << 27;
  if (std::size_t(h.width) * std::size_t(h.height) > kMaxPixels) {
    throw ImageError("image of " + std::to_string(h.width) + " x " + std::to_string(h.height) +
                     " pixels is larger than the 134 megapixels " + what + " may have");
  }
}

std::string detail::one_line(std::string message) {
  for (char& c : message)
    if (c == '\n' || c == '\r') c = ' ';
  message.erase(message.begin(),
                std::find_if(message.begin(), message.end(), [](char c) { return c != ' '; }));
  while (!message.empty() && message.back() == ' ') message.pop_back();
  return message.empty() ? "unknown error" : message;
}

namespace {

std::vector<unsigned char> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImageError("cannot open the file");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ImageError("cannot read the file");
  return bytes;
}

// Turns rows of stored values into tones, each colour multiplied by the tint first, held as
// codes into the image's distinct tones while there are at most 65536 of them (see ToneImage).
class ToneSink : public detail::ImageSink {
 public:
  ToneSink(ToneImage& image, ToneSource source, const mesh::Rgba& tint)
      : image_(image), source_(source), tint_(tint) {}

  void header(const ImageHeader& h) override {
    detail::check_header(h, "a texture");
    channels_ = h.channels;
    image_.width = h.width;
    image_.height = h.height;
    image_.tone.clear();
    image_.levels.clear();
    image_.code8.clear();
    image_.code16.assign(std::size_t(h.width) * h.height, 0);
    level_slots_.assign(1024, Slot{});
    memo_.assign(kMemo, Memo{});  // its codes index the levels just cleared
    coded_ = true;
  }

  void row(int y, const float* p) override {
    const std::size_t first = std::size_t(y) * image_.width;
    for (int x = 0; x < image_.width; ++x, p += channels_) {
      const Memo& m = memo_of(p);
      if (coded_ && m.code < 0) give_up_codes();
      if (coded_) {
        image_.code16[first + x] = static_cast<std::uint16_t>(m.code);
      } else {
        image_.tone[first + x] = m.tone;
      }
    }
  }

  // After the last row: a byte per pixel where 256 levels do.
  void finish() {
    level_slots_.clear();
    level_slots_.shrink_to_fit();
    if (!coded_ || image_.levels.size() > 256) return;
    image_.code8.assign(image_.code16.begin(), image_.code16.end());
    std::vector<std::uint16_t>().swap(image_.code16);
  }

 private:
  struct Memo {
    std::array<std::uint32_t, 4> key{};
    float tone = 0;
    std::int32_t code = -1;  // index into the levels; -1 once there are too many
    bool used = false;
  };
  struct Slot {  // the level map: a tone's bits -> its code
    std::uint32_t bits = 0;
    std::int32_t code = -1;
  };
  static constexpr std::size_t kMemo = 4096;
  static constexpr std::size_t kMaxLevels = 65536;

  // A pixel's tone, remembered by its stored values (bit for bit) in a small direct-mapped
  // table: textures repeat values (8-bit grey has 256), and the colour conversion (powers and
  // a cube root per pixel) was most of a texture's load. The same function of the same values:
  // the same tones.
  const Memo& memo_of(const float* p) {
    std::array<std::uint32_t, 4> key{};
    for (int i = 0; i < channels_; ++i) std::memcpy(&key[static_cast<std::size_t>(i)], p + i, sizeof(float));
    std::uint32_t h = 2166136261u;
    for (const std::uint32_t k : key) h = (h ^ k) * 16777619u;
    Memo& m = memo_[(h ^ (h >> 15)) & (kMemo - 1)];
    // (Compared word by word: std::array's == calls memcmp, a quarter of a grey texture's load.)
    if (m.used && m.key[0] == key[0] && m.key[1] == key[1] && m.key[2] == key[2] && m.key[3] == key[3]) return m;
    // Layouts: 1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA.
    mesh::Rgba c;
    if (channels_ <= 2) {
      c = {p[0], p[0], p[0], channels_ == 2 ? p[1] : 1.0};
    } else {
      c = {p[0], p[1], p[2], channels_ == 4 ? p[3] : 1.0};
    }
    for (int i = 0; i < 4; ++i) c[i] *= tint_[i];
    const float tone = static_cast<float>(tone_of_color(c, source_));
    m = {key, tone, coded_ ? code_of(tone) : -1, true};
    return m;
  }

  // The level of a tone (bit for bit), a new one if unseen; -1 past kMaxLevels. The map is open
  // addressing, kept at most half full (doubled as levels come: 8-bit grey needs 1024 slots).
  std::int32_t code_of(float tone) {
    std::uint32_t bits;
    std::memcpy(&bits, &tone, sizeof bits);
    std::size_t i = slot_of(bits);
    for (; level_slots_[i].code >= 0; i = (i + 1) & (level_slots_.size() - 1))
      if (level_slots_[i].bits == bits) return level_slots_[i].code;
    if (image_.levels.size() == kMaxLevels) return -1;
    const auto code = static_cast<std::int32_t>(image_.levels.size());
    image_.levels.push_back(tone);
    level_slots_[i] = {bits, code};
    if (2 * image_.levels.size() > level_slots_.size()) grow_level_slots();
    return code;
  }
  std::size_t slot_of(std::uint32_t bits) const {
    return static_cast<std::size_t>((bits * 2654435761u) >> 7) & (level_slots_.size() - 1);
  }
  void grow_level_slots() {
    std::vector<Slot> old(2 * level_slots_.size());
    old.swap(level_slots_);
    for (const Slot& slot : old) {
      if (slot.code < 0) continue;
      std::size_t i = slot_of(slot.bits);
      while (level_slots_[i].code >= 0) i = (i + 1) & (level_slots_.size() - 1);
      level_slots_[i] = slot;
    }
  }

  // Too many distinct tones: a float per pixel from here on (rows already done keep theirs).
  void give_up_codes() {
    image_.tone.resize(image_.code16.size());
    for (std::size_t k = 0; k < image_.code16.size(); ++k) image_.tone[k] = image_.levels[image_.code16[k]];
    std::vector<std::uint16_t>().swap(image_.code16);
    image_.levels.clear();
    level_slots_.clear();
    for (Memo& m : memo_) m.code = -1;
    coded_ = false;
  }

  std::vector<Memo> memo_;  // kMemo entries, made by header
  std::vector<Slot> level_slots_;
  bool coded_ = true;

  ToneImage& image_;
  ToneSource source_;
  mesh::Rgba tint_;
  int channels_ = 0;
};

}  // namespace

void detail::decode_image(const mesh::TextureRef& texture, ImageSink& sink) {
  const bool embedded = !texture.bytes.empty();
  std::vector<unsigned char> file;
  if (!embedded) file = read_file(texture.path);
  const std::vector<unsigned char>& data = embedded ? texture.bytes : file;
  const ImageBytes bytes{data.data(), data.size()};
  if (bytes.size == 0) throw ImageError("the file is empty");
  // The common formats are decoded here; the rest loads OpenImageIO (see image_decoders.h).
  // TGA comes last: it has no magic bytes, only its name (the synthetic one for embedded bytes,
  // the name OpenImageIO would pick its reader by) and a strict header check.
  const std::string name = embedded ? embedded_filename(texture) : texture.path;
  if (!detail::decode_png(bytes, sink) && !detail::decode_jpeg(bytes, sink) && !detail::decode_pnm(bytes, sink) &&
      !detail::decode_bmp(bytes, sink) && !detail::decode_tga(bytes, name, sink)) {
    if (embedded) {
      detail::decode_with_openimageio(name, bytes, sink);
    } else {
      file.clear();
      file.shrink_to_fit();
      detail::decode_with_openimageio(texture.path, {}, sink);
    }
  }
}

ToneImage load_tone_image(const mesh::TextureRef& texture, ToneSource source,
                          const mesh::Rgba& tint) {
  const bool embedded = !texture.bytes.empty();
  const std::string what =
      embedded || texture.path.empty() ? (texture.name.empty() ? "embedded image" : texture.name)
                                       : texture.path;
  auto fail = [&what](const std::string& reason) {
    throw InputError(what, "cannot read image: " + detail::one_line(reason));
  };
  if (!embedded && texture.path.empty()) fail("no file and no embedded data");
  if (!embedded) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(texture.path, ec)) fail("file not found");
  }
  ToneImage image;
  try {
    ToneSink sink(image, source, tint);
    detail::decode_image(texture, sink);
    sink.finish();
  } catch (const ImageError& e) {
    fail(e.what());
  } catch (const std::bad_alloc&) {
    fail("out of memory");
  }
  return image;
}

}  // namespace hatch3d::texture
