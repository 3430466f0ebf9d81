// SPDX-License-Identifier: GPL-3.0-or-later
// The subcommands of the hatch3d CLI. Each registers its options on the app and returns the
// action to run after parsing; actions return the process exit code.
#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace hatch3d::cli {

struct Command {
  CLI::App* app = nullptr;   // the subcommand, to know whether it was given
  std::function<int()> run;  // runs after parsing; returns the exit code
};

Command add_info_command(CLI::App& app);
Command add_slice_outlines_command(CLI::App& app);

}  // namespace hatch3d::cli
