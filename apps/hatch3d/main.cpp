// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d: grey-tone textured prints on dual-extrusion FDM printers by 3D hatching.
// Exit codes: 0 success, 2 unusable input or settings (one line "error: PATH: reason").
#include <cstdio>
#include <exception>
#include <iostream>

#include "apps/hatch3d/commands.h"
#include "core/error.h"

namespace hatch3d::cli {

int run_reporting_errors_for(const std::string& path, const std::function<int()>& work) {
  try {
    return work();
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path, "out of memory");
  } catch (const std::exception& e) {
    throw InputError(path, std::string("internal error: ") + e.what());
  }
}

}  // namespace hatch3d::cli

int main(int argc, char** argv) {
  CLI::App app{"hatch3d: print textured 3D models in grey tones on a dual-nozzle FDM printer (3D hatching)"};
  app.name("hatch3d");
  app.set_version_flag("--version", "hatch3d 0.1.0");
  app.require_subcommand(1);
  const std::vector<hatch3d::cli::Command> commands = {hatch3d::cli::add_info_command(app),
                                                       hatch3d::cli::add_slice_outlines_command(app),
                                                       hatch3d::cli::add_hatch_outlines_command(app),
                                                       hatch3d::cli::add_slice_command(app),
                                                       hatch3d::cli::add_settings_command(app),
                                                       hatch3d::cli::add_profiles_command(app),
                                                       hatch3d::cli::add_preview_command(app),
                                                       hatch3d::cli::add_study_command(app),
                                                       hatch3d::cli::add_study_case_command(app),
                                                       hatch3d::cli::add_calibrate_command(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n";
    if (app.get_subcommands().empty()) std::cerr << "Run 'hatch3d --help' for the commands.\n";
    return 2;
  }
  try {
    for (const auto& command : commands) {
      if (command.app->parsed()) return command.run();
    }
    return 0;
  } catch (const hatch3d::InputError& e) {
    std::cerr << "error: " << e.path() << ": " << e.reason() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: internal error: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "error: internal error\n";
    return 2;
  }
}
