// SPDX-License-Identifier: GPL-3.0-or-later
// The profile and --set parsers: any bytes, as a profile file or as "key=value" overrides, must
// be taken or refused with InputError; whatever is taken must read back in its own type.
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "settings/settings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using hatch3d::settings::Settings;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Settings s;
  const std::string path = "/tmp/hatch3d_fuzz_" + std::to_string(getpid()) + ".json";
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
      s.load_profile(path);
    } catch (const hatch3d::InputError&) {
    }
    std::remove(path.c_str());
  }
  // The same bytes as --set lines.
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    try {
      s.apply_override(text.substr(start, end - start));
    } catch (const hatch3d::InputError&) {
    }
    start = end + 1;
  }
  // Everything set reads back in its canonical text, and typed reads of every key either
  // succeed or throw InputError (never crash).
  for (const auto& [key, value] : s.values()) {
    if (s.value_text(key) != value) std::abort();
    try {
      Settings t;
      t.set(key, value, "round trip");
      if (t.value_text(key) != value) std::abort();
    } catch (const hatch3d::InputError&) {
      std::abort();  // a canonical value must be accepted again
    }
  }
  return 0;
}
