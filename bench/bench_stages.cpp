// SPDX-License-Identifier: GPL-3.0-or-later
// Per-stage speed of the print pipeline on one mesh: load, slice, offset, resolve, hatch
// (offset + resolve + nesting, the hatch stage as the pipeline calls it), toolpath and emit.
// Every stage is timed on inputs the stages before it produced once, before any timing.
//
//   bench_stages [--mesh=PATH] [--scale=F] [--set key=value]... [--no-hatching] [--benchmark_...]
//
// The mesh is --mesh, else $HATCH3D_BENCH_MESH, else data/samples/sphere/sphere.obj in the
// source tree; --scale (else $HATCH3D_BENCH_SCALE, default 1) is the loader's extra factor
// (unit: the loader's automatic one). It is loaded as `hatch3d slice` loads it: self-
// intersection test off, tones prepared from its textures. The settings are `hatch3d slice
// --profile ultimaker3 --set layer_height=0.1 --set first_layer_height=0.2 --set wall_count=2
// --set infill_density=10 --set skirt_loops=1` (scripts/bench-pipeline's), then each --set
// (e.g. --set layer_height=0.05); --no-hatching as `hatch3d slice --no-hatching`. The settings
// are read by the pipeline library (pipeline::print_setup), as `hatch3d slice` reads them.
//
// Benchmarks (each at threads:1 and threads:N, N = TBB's default concurrency; the cap is a
// tbb::global_control, as in bench_slice):
//   BM_Load      mesh::load_mesh + texture::prepare_tones of the file (the pipeline's `load`)
//   BM_Slice     slice::slice_mesh of the whole stack (the pipeline slices the same layers a
//                window of kLayerWindow at a time through slice::Slicer)
//   BM_Offset    hatch::displace_loop of every loop of every layer with the hatch offsets
//                (eq. 1-3 from the texture and the normals), in parallel over layers as
//                hatch_layers does: the hatch stage's displacement
//   BM_Resolve   polygon::resolve_positive_winding of each layer's displaced loops (prepared
//                by BM_Offset's code once), in parallel over layers: what hatch_layers feeds it
//   BM_Hatch     hatch::hatch_layers of the whole stack: offset + resolve + nesting the rings
//                into regions, in one call (nesting is the difference to BM_Offset + BM_Resolve)
//   BM_Toolpath  toolpath::plan_toolpaths of the whole hatched stack (walls, skins with their
//                insets, infill, tower, skirt, travel; the skin probe is built before timing)
//   BM_ToolpathWindowed  the same plans as the pipeline makes them: plan_toolpaths on windows of
//                kLayerWindow layers, each call given its window plus skin_context_layers() on each side
//                (pipeline::plan_layers; the windows' copies of the
//                hatched layers are made before timing)
//   BM_Emit      gcode::GcodeWriter: every layer plan added, then finish(), to a file in $TMPDIR
//                (or /tmp), removed after each iteration; copying the plans is not timed
// Times are wall clock (UseRealTime); cpu_time is the whole process's. After each iteration the
// outputs are freed (not timed) and malloc_trim(0) returns the heap to the kernel, so every
// iteration pays first-touch page faults as a one-shot `hatch3d` process does (see bench_slice).
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "mesh/mesh.h"
#include "pipeline/pipeline.h"
#include "polygon/polygon.h"
#include "settings/settings.h"
#include "slice/slice.h"
#include "texture/texture.h"
#include "tone/tone.h"
#include "toolpath/toolpath.h"

namespace {

namespace hatch = hatch3d::hatch;
namespace slice = hatch3d::slice;
namespace mesh = hatch3d::mesh;
namespace texture = hatch3d::texture;
namespace toolpath = hatch3d::toolpath;
namespace gcode = hatch3d::gcode;
namespace polygon = hatch3d::polygon;

struct Setup {
  std::string path;
  mesh::LoadOptions load;
  texture::ToneOptions tone;
  hatch3d::tone::ToneSettings toning;
  slice::SliceOptions slicing;
  hatch::HatchSettings hatching;  // as the pipeline hatches (plain outlines with --no-hatching)
  gcode::Machine printer;
  toolpath::ToolpathSettings planning;
  bool hatched = true;
};

// Inputs prepared once, each stage's from the stages before it.
struct Prepared {
  mesh::TexturedMesh mesh;
  texture::MeshTones tones;
  std::unique_ptr<hatch3d::tone::ToneMap> tone_map;
  hatch::LightnessAt lightness;
  slice::LayerStack stack;
  std::vector<std::vector<hatch::DisplacedLoop>> displaced;  // per layer
  std::vector<hatch::HatchedLayer> hatched;
  std::unique_ptr<texture::VerticalProbe> probe;
  toolpath::SkinLightness skin;
  std::vector<toolpath::LayerPlan> plans;
};

Setup g_setup;
std::unique_ptr<Prepared> g;

void fresh_heap() { malloc_trim(0); }

// The hatch stage's per-loop offset (hatch_layers' own lambda).
std::vector<hatch::DisplacedLoop> displace_layer(const slice::Layer& layer, const hatch::LightnessAt& lightness,
                                                 const hatch::HatchSettings& settings, hatch::DisplaceStats& stats) {
  const hatch::Colour colour = hatch::layer_colour(layer.index, settings);
  const double height = layer.z_top - layer.z_bottom;
  std::vector<hatch::DisplacedLoop> out;
  out.reserve(layer.loops.size());
  for (const slice::Loop& loop : layer.loops) {
    const hatch::OffsetAt offset = [&](std::size_t i, double t) {
      const slice::OutlineSegment& s = loop.segments[i];
      if (s.triangle == slice::kNone) return settings.static_offset_mm;
      return hatch::hatch_offset(lightness(s, t), height, s.normal, colour, settings);
    };
    out.push_back(hatch::displace_loop(loop, offset, settings, stats));
  }
  return out;
}

std::vector<std::vector<hatch::DisplacedLoop>> displace_all(const slice::LayerStack& stack,
                                                            const hatch::LightnessAt& lightness,
                                                            const hatch::HatchSettings& settings,
                                                            std::size_t& samples) {
  std::vector<std::vector<hatch::DisplacedLoop>> out(stack.layers.size());
  std::vector<hatch::DisplaceStats> stats(stack.layers.size());
  tbb::parallel_for(std::size_t{0}, stack.layers.size(),
                    [&](std::size_t k) { out[k] = displace_layer(stack.layers[k], lightness, settings, stats[k]); });
  samples = 0;
  for (const auto& s : stats) samples += s.samples;
  return out;
}

// What hatch_layers hands the polygon stage: the displaced loops of 3 or more points as rings.
std::vector<polygon::Ring> rings_of(const std::vector<hatch::DisplacedLoop>& loops) {
  std::vector<polygon::Ring> rings;
  for (const hatch::DisplacedLoop& loop : loops) {
    if (loop.points.size() < 3) continue;
    polygon::Ring ring;
    ring.points = loop.points;
    ring.ids = loop.segment;
    rings.push_back(std::move(ring));
  }
  return rings;
}

void set_threads_counter(benchmark::State& state) { state.counters["threads_cap"] = static_cast<double>(state.range(0)); }

using Stage = void (*)(benchmark::State&);

void BM_Load(benchmark::State& state) {
  double mesh_s = 0, tones_s = 0;
  std::size_t faces = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    mesh::TexturedMesh m = mesh::load_mesh(g_setup.path, g_setup.load);
    const auto t1 = std::chrono::steady_clock::now();
    texture::MeshTones tones = texture::prepare_tones(m, g_setup.tone);
    const auto t2 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tones.origin.data());
    state.PauseTiming();
    mesh_s += std::chrono::duration<double>(t1 - t0).count();
    tones_s += std::chrono::duration<double>(t2 - t1).count();
    faces = m.triangle_count();
    { mesh::TexturedMesh gone = std::move(m); texture::MeshTones gone_tones = std::move(tones); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["triangles"] = static_cast<double>(faces);
  state.counters["step_load_mesh"] = benchmark::Counter(mesh_s, benchmark::Counter::kAvgIterations);
  state.counters["step_prepare_tones"] = benchmark::Counter(tones_s, benchmark::Counter::kAvgIterations);
}

void BM_Slice(benchmark::State& state) {
  std::size_t layers = 0, loops = 0, points = 0;
  for (auto _ : state) {
    slice::LayerStack stack = slice::slice_mesh(g->mesh, g_setup.slicing);
    benchmark::DoNotOptimize(stack.layers.data());
    state.PauseTiming();
    layers = stack.report.layers;
    loops = stack.report.loops;
    points = stack.report.points;
    { slice::LayerStack gone = std::move(stack); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["layers"] = static_cast<double>(layers);
  state.counters["loops"] = static_cast<double>(loops);
  state.counters["points"] = static_cast<double>(points);
  state.counters["triangles_per_second"] = benchmark::Counter(static_cast<double>(g->mesh.triangle_count()),
                                                              benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Offset(benchmark::State& state) {
  std::size_t samples = 0;
  for (auto _ : state) {
    auto displaced = displace_all(g->stack, g->lightness, g_setup.hatching, samples);
    benchmark::DoNotOptimize(displaced.data());
    state.PauseTiming();
    { auto gone = std::move(displaced); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["samples"] = static_cast<double>(samples);
}

void BM_Resolve(benchmark::State& state) {
  const std::size_t n = g->displaced.size();
  std::size_t in_points = 0;
  for (const auto& layer : g->displaced)
    for (const auto& loop : layer) in_points += loop.points.size();
  std::size_t out_rings = 0, crossings = 0;
  for (auto _ : state) {
    state.PauseTiming();  // the copy into polygon::Ring is hatch_layers' too, but it is not resolving
    std::vector<std::vector<polygon::Ring>> input(n);
    for (std::size_t k = 0; k < n; ++k) input[k] = rings_of(g->displaced[k]);
    std::vector<std::vector<polygon::Ring>> output(n);
    std::vector<polygon::ResolveStats> stats(n);
    state.ResumeTiming();
    tbb::parallel_for(std::size_t{0}, n,
                      [&](std::size_t k) { output[k] = polygon::resolve_positive_winding(input[k], &stats[k]); });
    benchmark::DoNotOptimize(output.data());
    state.PauseTiming();
    out_rings = crossings = 0;
    for (std::size_t k = 0; k < n; ++k) {
      out_rings += output[k].size();
      crossings += stats[k].crossings;
    }
    { auto gone = std::move(output); auto gone_in = std::move(input); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["input_points"] = static_cast<double>(in_points);
  state.counters["resolved_rings"] = static_cast<double>(out_rings);
  state.counters["crossings"] = static_cast<double>(crossings);
}

void BM_Hatch(benchmark::State& state) {
  std::size_t regions = 0;
  for (auto _ : state) {
    auto layers = hatch::hatch_layers(g->stack, g->lightness, g_setup.hatching);
    benchmark::DoNotOptimize(layers.data());
    state.PauseTiming();
    regions = 0;
    for (const auto& l : layers) regions += l.regions.size();
    { auto gone = std::move(layers); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["regions"] = static_cast<double>(regions);
}

void BM_Toolpath(benchmark::State& state) {
  toolpath::ToolpathSettings quiet = g_setup.planning;
  quiet.progress = nullptr;
  std::size_t paths = 0, skin_segments = 0;
  for (auto _ : state) {
    auto plans = toolpath::plan_toolpaths(g->hatched, g->skin, quiet);
    benchmark::DoNotOptimize(plans.data());
    state.PauseTiming();
    paths = skin_segments = 0;
    for (const auto& p : plans) {
      paths += p.paths.size();
      skin_segments += p.stats.hatched_skin_segments;
    }
    { auto gone = std::move(plans); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["paths"] = static_cast<double>(paths);
  state.counters["hatched_skin_segments"] = static_cast<double>(skin_segments);
}

// pipeline::plan_layers's windows: layers [a, b) planned from the hatched layers [lo, hi) around them.
struct Window {
  std::vector<hatch::HatchedLayer> layers;  // [lo, hi)
  std::size_t begin = 0, end = 0;            // a - lo, b - lo
};

std::vector<Window> pipeline_windows(const std::vector<hatch::HatchedLayer>& all, const toolpath::ToolpathSettings& planning) {
  const std::size_t n = all.size();
  double thinnest = 1e300;
  for (const auto& l : all) thinnest = std::min(thinnest, l.z_top - l.z_bottom);
  const std::size_t context = n == 0 ? 0 : toolpath::skin_context_layers(planning, thinnest);
  const std::size_t window = hatch3d::pipeline::layer_window(context);
  std::vector<Window> out;
  for (std::size_t a = 0; a < n; a += window) {
    const std::size_t b = std::min(n, a + window);
    const std::size_t lo = a > context ? a - context : 0, hi = std::min(n, b + context);
    Window w;
    w.layers.assign(all.begin() + static_cast<std::ptrdiff_t>(lo), all.begin() + static_cast<std::ptrdiff_t>(hi));
    w.begin = a - lo;
    w.end = b - lo;
    out.push_back(std::move(w));
  }
  return out;
}

void BM_ToolpathWindowed(benchmark::State& state) {
  toolpath::ToolpathSettings quiet = g_setup.planning;
  quiet.progress = nullptr;
  const std::vector<Window> windows = pipeline_windows(g->hatched, quiet);
  std::size_t paths = 0, plans_made = 0;
  for (auto _ : state) {
    std::vector<std::vector<toolpath::LayerPlan>> plans;
    plans.reserve(windows.size());
    for (const Window& w : windows) plans.push_back(toolpath::plan_toolpaths(w.layers, g->skin, quiet, w.begin, w.end));
    benchmark::DoNotOptimize(plans.data());
    state.PauseTiming();
    paths = plans_made = 0;
    for (const auto& v : plans)
      for (const auto& p : v) {
        paths += p.paths.size();
        ++plans_made;
      }
    { auto gone = std::move(plans); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["paths"] = static_cast<double>(paths);
  state.counters["plans"] = static_cast<double>(plans_made);
  state.counters["windows"] = static_cast<double>(windows.size());
}

std::string temp_gcode_path() {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/bench_stages-" + std::to_string(getpid()) + ".gcode";
}

void BM_Emit(benchmark::State& state) {
  const std::string path = temp_gcode_path();
  gcode::JobInfo job;
  job.sources = {{g_setup.path, ""}};
  std::size_t lines = 0, bytes = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<toolpath::LayerPlan> plans = g->plans;  // copies: add() takes its plan by value
    state.ResumeTiming();
    gcode::GcodeWriter writer(path, g_setup.printer, job, plans.size());
    for (auto& plan : plans) writer.add(std::move(plan));
    const gcode::EmitSummary summary = writer.finish();
    state.PauseTiming();
    lines = summary.lines;
    if (FILE* f = std::fopen(path.c_str(), "rb")) {
      std::fseek(f, 0, SEEK_END);
      bytes = static_cast<std::size_t>(std::ftell(f));
      std::fclose(f);
    }
    std::remove(path.c_str());
    { auto gone = std::move(plans); }
    fresh_heap();
    state.ResumeTiming();
  }
  state.counters["gcode_lines"] = static_cast<double>(lines);
  state.counters["gcode_bytes"] = static_cast<double>(bytes);
}

template <Stage stage>
void capped(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  set_threads_counter(state);
  stage(state);
}

// --name=VALUE or --name VALUE (repeatable), removed from argv so that Google Benchmark does not see it.
std::vector<std::string> take_flag(int& argc, char** argv, const char* name, bool has_value = true) {
  std::vector<std::string> values;
  const std::string eq = std::string(name) + "=";
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (has_value && std::strncmp(argv[i], eq.c_str(), eq.size()) == 0) {
      values.emplace_back(argv[i] + eq.size());
    } else if (std::strcmp(argv[i], name) == 0 && (!has_value || i + 1 < argc)) {
      values.emplace_back(has_value ? argv[++i] : "");
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return values;
}

void prepare() {
  const auto t0 = std::chrono::steady_clock::now();
  g = std::make_unique<Prepared>();
  g->mesh = mesh::load_mesh(g_setup.path, g_setup.load);
  g->tones = texture::prepare_tones(g->mesh, g_setup.tone);
  // The white share as the pipeline asks it of the tones.
  g->tone_map = std::make_unique<hatch3d::tone::ToneMap>(g_setup.toning);
  g->lightness = hatch3d::pipeline::white_share_on_outlines(g->mesh, g->tones, *g->tone_map);
  g->stack = slice::slice_mesh(g->mesh, g_setup.slicing);
  std::size_t samples = 0;
  g->displaced = displace_all(g->stack, g->lightness, g_setup.hatching, samples);
  g->hatched = hatch::hatch_layers(g->stack, g->lightness, g_setup.hatching);
  g->probe = std::make_unique<texture::VerticalProbe>(g->mesh);
  const texture::VerticalProbe* probe = g->probe.get();
  const Prepared* p = g.get();
  g->skin = [probe, p](double x, double y, double z, bool upward) -> std::optional<double> {
    const texture::SurfaceHit hit = probe->first_hit(x, y, z, upward);
    if (hit.triangle == texture::kNoTriangle) return std::nullopt;
    return texture::tone_at(p->tones, p->mesh, hit.triangle, hit.barycentric);
  };
  toolpath::ToolpathSettings quiet = g_setup.planning;
  quiet.progress = nullptr;
  g->plans = toolpath::plan_toolpaths(g->hatched, g->skin, quiet);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << "bench_stages: " << g_setup.path << ": " << g->mesh.triangle_count() << " triangles, "
            << g->stack.layers.size() << " layers, " << g->stack.report.loops << " loops, " << samples
            << " offset samples, " << g->plans.size() << " plans; inputs prepared in " << s << " s\n";
  fresh_heap();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> meshes = take_flag(argc, argv, "--mesh");
  std::vector<std::string> scales = take_flag(argc, argv, "--scale");
  std::vector<std::string> sets = take_flag(argc, argv, "--set");
  const bool no_hatching = !take_flag(argc, argv, "--no-hatching", false).empty();
  std::string path = meshes.empty() ? "" : meshes.back();
  if (path.empty()) {
    const char* env = std::getenv("HATCH3D_BENCH_MESH");
    path = env && *env ? env : HATCH3D_SOURCE_DIR "/data/samples/sphere/sphere.obj";
  }
  std::string scale = scales.empty() ? "" : scales.back();
  if (scale.empty()) {
    const char* env = std::getenv("HATCH3D_BENCH_SCALE");
    scale = env && *env ? env : "1";
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  try {
    std::vector<std::string> overrides = {"layer_height=0.1", "first_layer_height=0.2", "wall_count=2",
                                          "infill_density=10", "skirt_loops=1"};
    for (const auto& s : sets) overrides.push_back(s);
    hatch3d::settings::Settings settings = hatch3d::pipeline::read_settings("ultimaker3", overrides);
    if (no_hatching) settings.set("hatching", "false", "--no-hatching");
    const hatch3d::pipeline::PrintSetup setup = hatch3d::pipeline::print_setup(std::move(settings));
    g_setup.path = path;
    g_setup.load.check_self_intersections = false;  // as `hatch3d slice` loads
    g_setup.load.scale = std::stod(scale);
    g_setup.tone = hatch3d::pipeline::tone_options(setup.settings);
    g_setup.toning = hatch3d::pipeline::tone_settings(setup.settings, g_setup.tone.source);
    g_setup.slicing = setup.slicing;
    g_setup.hatching = setup.hatching;  // without hatching when --no-hatching, as plan_layers has it
    g_setup.printer = setup.printer;
    g_setup.planning = setup.planning;
    g_setup.hatched = setup.hatched;
    prepare();
  } catch (const hatch3d::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << path << ": " << e.what() << "\n";
    return 2;
  }
  const int all = tbb::info::default_concurrency();
  benchmark::AddCustomContext("mesh", path);
  benchmark::AddCustomContext("mesh_scale", scale);
  benchmark::AddCustomContext("mesh_triangles", std::to_string(g->mesh.triangle_count()));
  benchmark::AddCustomContext("layers", std::to_string(g->stack.layers.size()));
  benchmark::AddCustomContext("hatching", g_setup.hatched ? "on" : "off");
  benchmark::AddCustomContext("tbb_default_concurrency", std::to_string(all));

  const std::pair<const char*, void (*)(benchmark::State&)> stages[] = {
      {"BM_Load", capped<BM_Load>},         {"BM_Slice", capped<BM_Slice>},
      {"BM_Offset", capped<BM_Offset>},     {"BM_Resolve", capped<BM_Resolve>},
      {"BM_Hatch", capped<BM_Hatch>},       {"BM_Toolpath", capped<BM_Toolpath>},
      {"BM_ToolpathWindowed", capped<BM_ToolpathWindowed>}, {"BM_Emit", capped<BM_Emit>},
  };
  for (const auto& [name, fn] : stages) {
    auto* b = benchmark::RegisterBenchmark(name, fn)->ArgName("threads")->Arg(1);
    if (all > 1) b->Arg(all);
    b->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
  }

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g.reset();
  return 0;
}
