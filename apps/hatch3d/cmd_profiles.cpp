// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d profiles [--json]: the shipped printer profiles, each with its firmware flavour, build
// volume, filament and what it is.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/hatch3d/commands.h"
#include "core/setting_table.h"
#include "pipeline/pipeline.h"

namespace hatch3d::cli {

Command add_profiles_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("profiles", "List the shipped printer profiles (give one to --profile by its name)");
  auto json = std::make_shared<bool>(false);
  sub->add_flag("--json", *json, "As JSON: each profile's name, printer, description, flavour, build volume and filament");
  return {sub, [sub, json]() -> int {
            if (!sub->parsed()) return 0;
            return run_reporting_errors_for("profiles", [&]() {
              const std::vector<pipeline::ProfileInfo> profiles = pipeline::shipped_profile_infos();
              const auto n = [](double v) { return settings::format_number(v); };
              if (*json) {
                nlohmann::ordered_json out = nlohmann::ordered_json::array();
                for (const auto& p : profiles)
                  out.push_back({{"profile", p.id}, {"printer", p.name}, {"description", p.description}, {"gcode_flavour", p.flavour},
                                 {"build_volume_mm", {p.width, p.depth, p.height}}, {"filament_diameter_mm", p.filament_diameter}});
                std::cout << out.dump(2) << "\n";
                return 0;
              }
              for (const auto& p : profiles) {
                std::cout << p.id << ": " << p.name << " (" << p.flavour << ", " << n(p.width) << " x " << n(p.depth) << " x "
                          << n(p.height) << " mm, " << n(p.filament_diameter) << " mm filament)\n";
                if (!p.description.empty()) std::cout << "    " << p.description << "\n";
              }
              std::cout << "Use one with --profile NAME (e.g. hatch3d slice MODEL --profile " << (profiles.empty() ? "NAME" : profiles.front().id)
                        << " -o OUT.gcode); a copy with your printer's values with --profile FILE.json.\n";
              return 0;
            });
          }};
}

}  // namespace hatch3d::cli
