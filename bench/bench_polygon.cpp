// SPDX-License-Identifier: GPL-3.0-or-later
// Speed of the exact positive-winding resolution against Clipper 1's positive-fill union
// (`Execute(ctUnion, pftPositive)`) on the same input.
//
//   bench_polygon [--benchmark_...]
//
// Inputs (fixed seeds), like the displaced outlines of a layer:
//   circle/N   N vertices in four noisy rings: a circle r = 10 mm (60 % of N) with a clockwise
//              hole r = 5 mm (20 %), and beside it a ring r = 4 mm with a hole r = 2 mm (10 % each).
//              Every vertex is moved radially by up to ±1.5 vertex spacings (±0.08 mm at 2k
//              vertices, the paper's hatching amplitude) and along the ring by up to ±1.5
//              spacings, so neighbours swap order and the rings cross themselves in small loops
//              and figure-8s everywhere (about one crossing per 15 vertices at every N).
//   rings/1000 1000 disjoint noisy rings of 50 vertices (r = 0.3 mm on a 1 mm grid); every
//              fiftieth is shifted onto its neighbour, so 20 pairs overlap.
// BM_Ours times resolve_positive_winding on the rings; BM_Clipper times AddPaths + Execute on
// the same points scaled by 2^20 and rounded to integers beforehand (the conversion is not timed).
// BM_Ours times repeated calls, as a slicer makes one per layer: after the first, its per-thread
// working memory is warm (Clipper's allocations come from the warm heap too).
// After the runs a table prints both times and the ratio ours / Clipper per input (medians
// with --benchmark_repetitions=N).
#include <benchmark/benchmark.h>
#include <clipper.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "polygon/polygon.h"

namespace {

using hatch3d::polygon::Ring;
using hatch3d::polygon::Vec2;

Ring noisy_ring(double cx, double cy, double r, int n, bool clockwise, std::mt19937& random) {
  const double spacing = 2 * M_PI * r / n;
  std::uniform_real_distribution<double> along(-1.5, 1.5), radial(-1.5 * spacing, 1.5 * spacing);
  Ring ring;
  ring.points.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * (i + along(random)) / n * (clockwise ? -1 : 1);
    const double rr = r + radial(random);
    ring.points.push_back({cx + rr * std::cos(a), cy + rr * std::sin(a)});
    ring.ids.push_back(static_cast<std::uint32_t>(i));
  }
  return ring;
}

std::vector<Ring> circle_input(int n) {
  std::mt19937 random(12345 + n);
  return {noisy_ring(0, 0, 10, n * 6 / 10, false, random), noisy_ring(0, 0, 5, n * 2 / 10, true, random),
          noisy_ring(25, 0, 4, n / 10, false, random), noisy_ring(25, 0, 2, n / 10, true, random)};
}

std::vector<Ring> rings_input(int count) {
  std::mt19937 random(777);
  std::vector<Ring> rings;
  const int side = static_cast<int>(std::ceil(std::sqrt(count)));
  for (int k = 0; k < count; ++k) {
    double x = k % side, y = k / side;
    if (k % 50 == 49) x -= 0.5;  // onto its left neighbour: the two overlap
    std::uniform_real_distribution<double> radial(-0.02, 0.02);
    Ring ring;
    for (int i = 0; i < 50; ++i) {
      const double a = 2 * M_PI * i / 50, r = 0.3 + radial(random);
      ring.points.push_back({x + r * std::cos(a), y + r * std::sin(a)});
      ring.ids.push_back(static_cast<std::uint32_t>(i));
    }
    rings.push_back(std::move(ring));
  }
  return rings;
}

ClipperLib::Paths to_clipper(const std::vector<Ring>& rings) {
  const double scale = 1 << 20;
  ClipperLib::Paths paths;
  for (const Ring& r : rings) {
    ClipperLib::Path p;
    for (const Vec2& v : r.points) p.emplace_back(std::llround(v[0] * scale), std::llround(v[1] * scale));
    paths.push_back(std::move(p));
  }
  return paths;
}

std::size_t vertices(const std::vector<Ring>& rings) {
  std::size_t n = 0;
  for (const Ring& r : rings) n += r.points.size();
  return n;
}

void BM_Ours(benchmark::State& state, std::vector<Ring> rings) {
  hatch3d::polygon::ResolveStats stats;
  std::size_t out_rings = 0;
  for (auto _ : state) {
    const std::vector<Ring> out = hatch3d::polygon::resolve_positive_winding(rings, &stats);
    out_rings = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices"] = static_cast<double>(vertices(rings));
  state.counters["crossings"] = static_cast<double>(stats.crossings);
  state.counters["resolved_edges"] = static_cast<double>(stats.resolved_edges);
  state.counters["out_rings"] = static_cast<double>(out_rings);
}

void BM_Clipper(benchmark::State& state, std::vector<Ring> rings) {
  const ClipperLib::Paths paths = to_clipper(rings);
  std::size_t out_rings = 0;
  for (auto _ : state) {
    ClipperLib::Clipper c;
    c.AddPaths(paths, ClipperLib::ptSubject, true);
    ClipperLib::Paths result;
    c.Execute(ClipperLib::ctUnion, result, ClipperLib::pftPositive, ClipperLib::pftPositive);
    out_rings = result.size();
    benchmark::DoNotOptimize(result.data());
  }
  state.counters["vertices"] = static_cast<double>(vertices(rings));
  state.counters["out_rings"] = static_cast<double>(out_rings);
}

// Keeps each benchmark's real time per iteration for the ratio table: the median of the
// repetitions if there are several (--benchmark_repetitions), else the one run's mean.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds;
  std::map<std::string, bool> median;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      const std::string name = run.run_name.str();
      if (run.iterations <= 0) continue;
      const double s = run.real_accumulated_time / static_cast<double>(run.iterations);
      if (run.run_type == Run::RT_Aggregate && run.aggregate_name == "median") {
        seconds[name] = s;
        median[name] = true;
      } else if (run.run_type == Run::RT_Iteration && !median[name]) {
        seconds[name] = s;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::vector<std::pair<std::string, std::vector<Ring>>> inputs;
  for (const int n : {2000, 20000, 200000}) inputs.emplace_back("circle/" + std::to_string(n), circle_input(n));
  inputs.emplace_back("rings/1000", rings_input(1000));
  for (const auto& [name, rings] : inputs) {
    benchmark::RegisterBenchmark(("BM_Ours/" + name).c_str(), BM_Ours, rings)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("BM_Clipper/" + name).c_str(), BM_Clipper, rings)->Unit(benchmark::kMillisecond);
  }
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\n%-14s %12s %12s %8s\n", "input", "ours_ms", "clipper_ms", "ratio");
  for (const auto& [name, rings] : inputs) {
    const auto ours = reporter.seconds.find("BM_Ours/" + name), clip = reporter.seconds.find("BM_Clipper/" + name);
    if (ours == reporter.seconds.end() || clip == reporter.seconds.end()) continue;
    std::printf("%-14s %12.3f %12.3f %8.3f\n", name.c_str(), ours->second * 1e3, clip->second * 1e3,
                ours->second / clip->second);
  }
  benchmark::Shutdown();
  return 0;
}
