// SPDX-License-Identifier: GPL-3.0-or-later
// Slicing speed: slice_mesh at 0.1 mm layers on one mesh, loaded once before any timing.
//
//   bench_slice [--mesh=PATH | --mesh PATH] [--benchmark_...]
//
// The mesh is --mesh, else $HATCH3D_BENCH_MESH, else data/samples/sphere/sphere.obj in the
// source tree; it is loaded with the self-intersection test off. Benchmarks:
//   BM_Slice                    TBB's default parallelism (all the CPUs the process may use)
//   BM_SliceThreads/threads:N   tbb::global_control caps the parallelism at N (1 and all)
// Times are wall clock (UseRealTime); cpu_time is the whole process's (all threads). Freeing
// the result is not timed; after it, malloc_trim(0) returns the freed heap to the kernel, so
// every iteration pays first-touch page faults as a one-shot `hatch3d` process does (glibc
// otherwise keeps small meshes' memory but unmaps big ones, and keeps worker threads' arenas
// but trims the main one, which made 1-thread and large-mesh runs look slower than they
// compute). GLIBC_TUNABLES=glibc.malloc.trim_threshold=4000000000:glibc.malloc.mmap_threshold=
// 4000000000 (and this trim removed) shows the warm-heap time. Counters: triangles_per_second (a rate over wall time), layers,
// loops, points, and the mean seconds of slice_mesh's own steps (step_*).
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "mesh/mesh.h"
#include "slice/slice.h"

namespace {

using hatch3d::mesh::TexturedMesh;
using hatch3d::slice::LayerStack;
using hatch3d::slice::SliceOptions;

std::unique_ptr<TexturedMesh> g_mesh;

SliceOptions bench_options() {
  SliceOptions o;
  o.first_layer_height = 0.1;
  o.layer_height = 0.1;
  return o;
}

void run_slice(benchmark::State& state) {
  const TexturedMesh& mesh = *g_mesh;
  const SliceOptions options = bench_options();
  std::vector<std::pair<std::string, double>> steps;
  std::size_t layers = 0, loops = 0, points = 0;
  for (auto _ : state) {
    LayerStack stack = hatch3d::slice::slice_mesh(mesh, options);
    benchmark::DoNotOptimize(stack.layers.data());
    state.PauseTiming();
    layers = stack.report.layers;
    loops = stack.report.loops;
    points = stack.report.points;
    if (steps.empty()) steps.assign(stack.report.timings_s.size(), {});
    for (std::size_t i = 0; i < stack.report.timings_s.size() && i < steps.size(); ++i) {
      steps[i].first = stack.report.timings_s[i].first;
      steps[i].second += stack.report.timings_s[i].second;
    }
    { LayerStack gone = std::move(stack); }  // freeing is not slicing
    malloc_trim(0);  // every call starts on memory the kernel must fault in, as in a fresh process
    state.ResumeTiming();
  }
  state.counters["triangles_per_second"] = benchmark::Counter(
      static_cast<double>(mesh.triangle_count()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["triangles"] = static_cast<double>(mesh.triangle_count());
  state.counters["layers"] = static_cast<double>(layers);
  state.counters["loops"] = static_cast<double>(loops);
  state.counters["points"] = static_cast<double>(points);
  for (const auto& [name, seconds] : steps) {
    std::string key = "step_" + name;
    for (char& ch : key) ch = ch == ' ' ? '_' : ch;
    state.counters[key] = benchmark::Counter(seconds, benchmark::Counter::kAvgIterations);
  }
}

void BM_Slice(benchmark::State& state) { run_slice(state); }

void BM_SliceThreads(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(state.range(0)));
  run_slice(state);
}

// --mesh=PATH or --mesh PATH, removed from argv so that Google Benchmark does not see it.
std::string take_mesh_flag(int& argc, char** argv) {
  std::string path;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--mesh=", 7) == 0) {
      path = argv[i] + 7;
    } else if (std::strcmp(argv[i], "--mesh") == 0 && i + 1 < argc) {
      path = argv[++i];
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return path;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = take_mesh_flag(argc, argv);
  if (path.empty()) {
    const char* env = std::getenv("HATCH3D_BENCH_MESH");
    path = env && *env ? env : HATCH3D_SOURCE_DIR "/data/samples/sphere/sphere.obj";
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  try {
    hatch3d::mesh::LoadOptions load;
    load.check_self_intersections = false;
    g_mesh = std::make_unique<TexturedMesh>(hatch3d::mesh::load_mesh(path, load));
  } catch (const hatch3d::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";  // "PATH: reason"
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << path << ": " << e.what() << "\n";
    return 2;
  }
  const int all = tbb::info::default_concurrency();
  benchmark::AddCustomContext("mesh", path);
  benchmark::AddCustomContext("mesh_triangles", std::to_string(g_mesh->triangle_count()));
  benchmark::AddCustomContext("tbb_default_concurrency", std::to_string(all));

  benchmark::RegisterBenchmark("BM_Slice", BM_Slice)
      ->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
  auto* threads = benchmark::RegisterBenchmark("BM_SliceThreads", BM_SliceThreads)
      ->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->MeasureProcessCPUTime();
  if (all > 1) threads->Arg(all);

  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  g_mesh.reset();
  return 0;
}
