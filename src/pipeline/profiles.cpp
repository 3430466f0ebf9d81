// SPDX-License-Identifier: GPL-3.0-or-later
// Printer profiles: the shipped ones by name, others by path; read on top of the defaults.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "pipeline/pipeline.h"

#ifndef HATCH3D_DATA_DIR
#error "HATCH3D_DATA_DIR (the repository's data/ folder) must be defined by the build"
#endif

namespace hatch3d::pipeline {

std::vector<std::string> shipped_profiles() {
  std::vector<std::string> names;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(std::string(HATCH3D_DATA_DIR) + "/profiles", ec), end; !ec && it != end;
       it.increment(ec)) {
    if (it->path().extension() == ".json") names.push_back(it->path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<ProfileInfo> shipped_profile_infos() {
  std::vector<ProfileInfo> out;
  for (const std::string& id : shipped_profiles()) {
    const std::string path = profile_path(id);
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw InputError(path, "not a JSON profile");
    const settings::Settings s = read_settings(id, {});
    ProfileInfo info;
    info.id = id;
    info.name = j.value("name", id);
    info.description = j.value("description", "");
    info.flavour = s.text("gcode_flavour");
    info.width = s.number("machine_width");
    info.depth = s.number("machine_depth");
    info.height = s.number("machine_height");
    info.filament_diameter = s.number("extruder0.filament_diameter");
    out.push_back(info);
  }
  return out;
}

std::string profile_path(const std::string& profile) {
  const bool is_path = profile.find('/') != std::string::npos ||
                       (profile.size() >= 5 && profile.compare(profile.size() - 5, 5, ".json") == 0);
  if (is_path) return profile;
  const std::string path = std::string(HATCH3D_DATA_DIR) + "/profiles/" + profile + ".json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::string names;
    for (const auto& n : shipped_profiles()) names += (names.empty() ? "" : ", ") + n;
    throw InputError(profile, "no shipped profile of that name (there are: " + names +
                                  "; give a path to use another file)");
  }
  return path;
}

settings::Settings read_settings(const std::string& profile, const std::vector<std::string>& overrides) {
  settings::Settings s;
  if (!profile.empty()) {
    const std::string path = profile_path(profile);
    s.load_profile(path);
    // A file a profile names is found beside the profile, as its author wrote it; the full path
    // goes on (into the G-code too, for preview).
    const std::string calibration = s.text("calibration");
    if (!calibration.empty() && std::filesystem::path(calibration).is_relative()) {
      s.set("calibration", (std::filesystem::path(path).parent_path() / calibration).string(), s.origin("calibration"));
    }
  }
  for (const auto& assignment : overrides) s.apply_override(assignment);
  return s;
}

}  // namespace hatch3d::pipeline
