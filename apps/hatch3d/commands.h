// SPDX-License-Identifier: GPL-3.0-or-later
// The subcommands of the hatch3d CLI. Each registers its options on the app and returns the
// action to run after parsing; actions return the process exit code.
#pragma once
#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace hatch3d::cli {

struct Command {
  CLI::App* app = nullptr;   // the subcommand, to know whether it was given
  std::function<int()> run;  // runs after parsing; returns the exit code
};

// Runs a command's work; failures other than InputError become InputError(path, reason), so
// every error reaches the user as one line naming the file it concerns.
int run_reporting_errors_for(const std::string& path, const std::function<int()>& work);

Command add_info_command(CLI::App& app);
Command add_slice_outlines_command(CLI::App& app);
Command add_hatch_outlines_command(CLI::App& app);
Command add_slice_command(CLI::App& app);
Command add_settings_command(CLI::App& app);
Command add_profiles_command(CLI::App& app);
Command add_preview_command(CLI::App& app);
Command add_study_command(CLI::App& app);
Command add_study_case_command(CLI::App& app);
Command add_calibrate_command(CLI::App& app);  // hidden: one case of a study, in a child

}  // namespace hatch3d::cli
