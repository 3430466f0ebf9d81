// SPDX-License-Identifier: GPL-3.0-or-later
// The wiring `slice` and `preview` share: the settings of every stage, and the loop that slices,
// hatches and plans the layers a window at a time, handing each layer's plan on in order.
#pragma once
#include <cstddef>
#include <functional>
#include <string>

#include "apps/hatch3d/mesh_options.h"
#include "apps/hatch3d/slice_options.h"
#include "apps/hatch3d/stage_settings.h"
#include "core/progress.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "mesh/mesh.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace hatch3d::cli {

struct PrintSetup {
  settings::Settings settings;
  slice::SliceOptions slicing;
  hatch::HatchSettings hatching;
  gcode::Machine printer;
  toolpath::ToolpathSettings planning;
  bool hatched = true;
};

// The defaults, the profile, the overrides, the mesh's tone options and --no-hatching, read into
// each stage's settings. Throws InputError naming the setting.
PrintSetup print_setup(const SettingsOptions& options, const MeshOptions& mesh_options, const SliceCliOptions& slicing,
                       bool no_hatching);

// A model larger than the machine is refused before the long part (the exact check of every bead
// against the build volume, nozzle offsets and all, comes when the G-code is written). Throws
// InputError(path, reason).
void check_model_fits(const mesh::TexturedMesh& mesh, const gcode::Machine& printer, const std::string& path);

struct PlanTotals {
  std::size_t hatched_skin_segments = 0;
  std::size_t clamped_segments = 0;
};

using PlanSink = std::function<void(toolpath::LayerPlan&&)>;

// The white share wanted at a point of an outline segment, and at a skin point seen straight
// above or below: the texture's tone through the tone model.
hatch::LightnessAt white_share_on_outlines(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones,
                                           const tone::ToneMap& tone_map);

// Slices, hatches and plans every layer of `slicer` and gives each plan to `sink`, in order; with
// `plain_sink`, also the same print without hatching (for the report's estimate). Layers are
// independent once sliced, except that a layer's skins look at its neighbours: a window of 32
// layers at a time (each stage parallel over the window), with its neighbours as context, keeps
// the memory of a few windows however tall the print. Slice diagnostics go to `report`.
PlanTotals plan_layers(const mesh::TexturedMesh& mesh, const texture::MeshTones& tones, const tone::ToneMap& tone_map,
                       const slice::Slicer& slicer, const PrintSetup& setup, const PlanSink& sink, const PlanSink& plain_sink,
                       slice::SliceReport& report, const ProgressCallback& progress);

}  // namespace hatch3d::cli
