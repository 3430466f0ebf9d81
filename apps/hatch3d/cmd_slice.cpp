// placeholder
#include "apps/hatch3d/commands.h"
namespace hatch3d::cli {
Command add_slice_command(CLI::App& app) { return {app.add_subcommand("slice", "(not yet)"), [] { return 2; }}; }
}  // namespace hatch3d::cli
