// SPDX-License-Identifier: GPL-3.0-or-later
// Robustness studies (`hatch3d study`): every mesh of a corpus, under perturbations of its
// positions and several trial seeds, through the pipeline's stages in a child process each, with
// invariants checked after every stage. This library holds the parts that are plain functions:
// the case list, the perturbations, the invariants, the child processes, CSV, summary and plot.
//
// Input: meshes (mesh::TexturedMesh), stage outputs (slice::LayerStack, hatch::HatchedLayer,
// toolpath::LayerPlan). Output: plain values below; CSV, Markdown and PNG files. Deterministic:
// the same corpus, perturbations and seed give the same cases, seeds and (apart from the
// timing and memory columns) the same results.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/arithmetic.h"
#include "hatch/hatch.h"
#include "mesh/mesh.h"
#include "slice/slice.h"
#include "toolpath/toolpath.h"

namespace hatch3d::study {

enum class Perturbation { none, rotate, jitter, snap_to_planes, scale, duplicate_faces, flip_some_faces };
constexpr std::size_t kPerturbationCount = 7;
enum class Stage { load, slice, hatch, toolpath, gcode };
constexpr std::size_t kStageCount = 5;
enum class Result { ok, diagnostic, invariant_broken, crash, timeout, out_of_memory };
constexpr std::size_t kResultCount = 6;

// "none", "rotate", "jitter", "snap-to-planes", "scale", "duplicate-faces", "flip-some-faces".
const char* to_string(Perturbation p);
// "load", "slice", "hatch", "toolpath", "gcode".
const char* to_string(Stage s);
// "ok", "diagnostic", "invariant-broken", "crash", "timeout", "out-of-memory".
const char* to_string(Result r);
// The inverses; throw InputError(option, reason) for unknown names.
Perturbation parse_perturbation(const std::string& name, const std::string& option = "--perturb");
Stage parse_stage(const std::string& name, const std::string& option = "--stages");
Result parse_result(const std::string& name, const std::string& option = "result");

// One case: a mesh (its path relative to the corpus, '/'-separated), a perturbation, a trial,
// and the arithmetic that decides the slicing and hatching geometry (core/arithmetic.h).
struct Case {
  std::string mesh;
  Perturbation perturbation = Perturbation::none;
  int trial = 0;
  std::uint64_t seed = 0;  // case_seed(study seed, mesh, perturbation, trial): the same for both arithmetics
  Arithmetic arithmetic = Arithmetic::exact;
};

// The case's own seed: a hash of the study seed, the mesh's relative path, the perturbation and
// the trial (so a case's perturbation does not depend on which other cases run, nor on shards).
std::uint64_t case_seed(std::uint64_t study_seed, const std::string& mesh, Perturbation p, int trial);

// Orders cases by mesh, perturbation (in enum order), trial, arithmetic (exact first).
bool case_less(const Case& a, const Case& b);

// Every mesh file under `dir`, recursively, with an extension `hatch3d info` reads (OBJ, OFF
// and every extension assimp imports), as sorted relative '/'-separated paths. Throws InputError.
std::vector<std::string> corpus_meshes(const std::string& dir);

// Whether the loader reads files with this extension (with or without the dot, any case).
bool is_mesh_extension(const std::string& extension);

// The sorted cases of meshes x perturbations x trials 0..trials-1 x arithmetics (a case and its
// twin in the other arithmetic get the same perturbation: paired comparisons).
std::vector<Case> make_cases(const std::vector<std::string>& meshes, const std::vector<Perturbation>& perturbations,
                             int trials, std::uint64_t seed,
                             const std::vector<Arithmetic>& arithmetics = {Arithmetic::exact});

// Shard `index` (1-based) of `count`: the cases k with k mod count == index - 1.
std::vector<Case> shard(const std::vector<Case>& sorted_cases, std::size_t index, std::size_t count);

// ---------------------------------------------------------------------------------------------
// Perturbations of a loaded mesh's positions (and, for two of them, of its triangle list).

struct PerturbSettings {
  slice::SliceOptions slicing;            // where the planes are, for snap-to-planes
  double snap_distance_layers = 0.01;     // snap vertices within this many layer heights of a plane
  double jitter_mm = 1e-6;                // 1 nm
  int jitter_ulps = 4;                    // or up to this many units in the last place
  double face_fraction = 0.01;            // share of triangles duplicated or flipped
};

struct PerturbReport {
  std::size_t vertices_moved = 0;
  std::size_t triangles_added = 0;    // duplicate-faces
  std::size_t triangles_flipped = 0;  // flip-some-faces
  std::string what;                   // one line, e.g. "rotated 37.2 deg about (0.1, 0.7, 0.7)"
};

// The number of triangles duplicate-faces and flip-some-faces change out of `triangles`:
// round(fraction * triangles), at least 1 (0 for no triangles).
std::size_t faces_to_change(std::size_t triangles, double fraction);

// Applies `p` to `mesh` deterministically from `seed`. rotate: a random rotation (angle uniform,
// axis uniform on the sphere) about the bounding box's centre, then centred and put on the plate
// again; jitter: every coordinate of every vertex moved by 1..jitter_ulps ULPs or by up to
// jitter_mm, random sign; snap-to-planes: z within snap_distance_layers layer heights of a
// slicing plane (slice::layer_planes) set exactly to it; scale: by a factor 2^u, u uniform in
// [-1, 1], about the origin; duplicate-faces: copies of faces_to_change() distinct triangles
// appended (with their UVs, material, part); flip-some-faces: that many distinct triangles
// reversed. Per-triangle arrays stay in step; opposite_corner is cleared (reload the mesh).
PerturbReport perturb(mesh::TexturedMesh& mesh, Perturbation p, std::uint64_t seed, const PerturbSettings& settings);

// Writes the mesh as OBJ (+ MTL beside it, materials named m0, m1, ... with their Kd) with
// round-trip exact numbers (%.17g), UVs per corner and usemtl groups, for reloading through
// load_mesh's repair and validation. Throws InputError(path, reason).
void write_obj(const mesh::TexturedMesh& mesh, const std::string& path);

// ---------------------------------------------------------------------------------------------
// Invariants. Each returns the first broken one, or nothing.

struct Broken {
  std::string invariant;  // a short name, e.g. "loop-closed", "segments-cross"
  std::string message;    // one line: where and what
};

// Every position finite.
std::optional<Broken> check_mesh(const mesh::TexturedMesh& mesh);

// Relative tolerance of the volume check, on top of one layer's worth of the bounding box.
constexpr double kVolumeTolerance = 0.02;

// Slice: every loop closed (as many segments as points, at least 3 points, each segment's
// triangle holding both its end points' edges or vertices), every point finite, no two segments
// of a layer's loops crossing (exact orientation predicates; touching at a point is allowed,
// proper crossings and collinear overlaps are not), and, for a closed mesh without
// self-intersections, Σ layer area × layer thickness within kVolumeTolerance × volume +
// bbox x·y area × the thickest layer of the mesh's volume.
std::optional<Broken> check_slice(const slice::LayerStack& stack, const mesh::TexturedMesh& mesh);

// The largest |offset| the hatching may give: with hatch_blend sum, |C| + the vertical term's
// amplitude (a = A h / 2, or half the sag table's largest overhang) + k · h/2 · tan(max slope) for
// the diagonal term; with seen, |C| + half of seen_offset's search range.
double offset_bound(const hatch::HatchSettings& settings, double layer_height);

// Hatch: every point finite; each region's outer counter-clockwise, its holes clockwise, no two
// segments of a layer's rings crossing (exactly, as for slices), each hole inside its outer
// (exact point-in-polygon of a hole vertex off the outer's boundary); every offset within
// offset_bound.
std::optional<Broken> check_hatch(const std::vector<hatch::HatchedLayer>& layers, const hatch::HatchSettings& settings);

// Toolpath: every path point, width, speed, travel waypoint and the layer's z finite.
std::optional<Broken> check_toolpaths(const std::vector<toolpath::LayerPlan>& plans);

// G-code text as our own reader sees it: every number of every command finite (no "nan"/"inf"
// word), at least one extruding move. For when printrun's gcoder is not available.
std::optional<Broken> check_gcode_text(const std::string& path);

// G-code read back with printrun's gcoder (python3; `printrun_dir` holds the printrun package):
// no NaN/inf word, finite bounding box and filament, at least one layer that extrudes.
// `available` is false when python3 or printrun is missing (then use check_gcode_text).
struct GcoderCheck {
  bool available = false;
  std::optional<Broken> broken;
};
GcoderCheck check_gcode_with_gcoder(const std::string& path, const std::string& printrun_dir);

// The pairs of crossing segments among closed rings (for tests and the checks above): the first
// crossing found as (ring a, segment i, ring b, segment j), or nothing.
struct Crossing {
  std::size_t ring_a = 0, segment_a = 0, ring_b = 0, segment_b = 0;
};
std::optional<Crossing> find_crossing(const std::vector<std::vector<std::array<double, 2>>>& rings);

// ---------------------------------------------------------------------------------------------
// Child processes.

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::string stderr_path;        // the child's stderr goes here (stdout to /dev/null)
};

struct ChildLimits {
  double timeout_s = 60;         // wall clock, enforced by the parent with SIGKILL
  std::size_t memory_mb = 4096;  // RLIMIT_AS of the child; 0: none
  std::size_t jobs = 1;          // children at once
};

struct ChildOutcome {
  bool exited = false;  // exited normally with exit_code; else killed by `signal`
  int exit_code = 0;
  int signal = 0;
  bool timed_out = false;  // the parent killed it at the timeout
  double peak_rss_mb = 0;  // wait4's ru_maxrss
  double wall_s = 0;
};

// Runs the jobs, `limits.jobs` at a time, each under setrlimit CPU (timeout + 1 s) and AS limits
// and no core file, killing any that outlive the timeout. Returns one outcome per job, in order.
// `progress(done, total)` after each child ends. Throws InputError only if fork fails.
std::vector<ChildOutcome> run_children(const std::vector<ChildJob>& jobs, const ChildLimits& limits,
                                       const std::function<void(std::size_t, std::size_t)>& progress = {});

// ---------------------------------------------------------------------------------------------
// Results.

struct CaseResult {
  Case c;
  Result result = Result::ok;
  std::optional<Stage> stage;  // where the result was decided (the last stage for ok)
  std::string invariant;       // the first broken invariant, if any
  std::string message;         // one line
  std::array<double, kStageCount> stage_s{};  // wall seconds per stage; < 0: not run
  double peak_rss_mb = 0;
};

// The child's protocol: lines it appends to its result file as it goes.
//   start STAGE | done STAGE SECONDS | invariant STAGE NAME\tMESSAGE | diagnostic STAGE\tMESSAGE
//   | oom STAGE\tMESSAGE | internal STAGE\tMESSAGE
// (protocol text, outcome, stderr text) -> result. Exit codes: 0 ok, 2 diagnostic, 3 invariant
// broken, 4 out of memory, 5 internal error (an exception other than InputError: a crash).
CaseResult classify(const Case& c, const std::string& protocol, const ChildOutcome& outcome, const std::string& stderr_text);

// One line with no tab, newline or carriage return (for the protocol and the CSV).
std::string one_line(const std::string& text);

// The CSV: a header line and one row per case, sorted by case_less. Columns: mesh, perturbation,
// trial, arithmetic, seed, result, stage, invariant, message, then the ones that vary from run to run:
// load_s .. gcode_s, peak_rss_mb.
std::string csv_header();
std::string to_csv(const std::vector<CaseResult>& results);
// Parses what to_csv wrote. Throws InputError(path, reason) for another header or a bad row.
std::vector<CaseResult> read_csv(const std::string& text, const std::string& path);
// Joins results: sorted, refusing duplicate cases (InputError naming the case).
std::vector<CaseResult> merge_results(std::vector<std::vector<CaseResult>> parts, const std::vector<std::string>& paths);

// The Markdown summary: counts per result by perturbation and by stage, failures (non-ok) per
// thousand cases, and a list of the non-diagnostic failures; with cases in both arithmetics, a
// table of exact versus double side by side. Depends only on the deterministic columns.
std::string summary_markdown(const std::vector<CaseResult>& results, const std::string& title);

// A raster bar chart of non-ok results by perturbation and, below it, by the stage where they
// were decided (stacked by result, with a legend; an exact and a double bar side by side when
// the study ran both arithmetics), as an 8-bit RGB image: width, height, pixels.
struct Picture {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};
Picture bar_chart(const std::vector<CaseResult>& results);
// Writes it with the render stage's PNG writer (atomically). Throws InputError(path, reason).
void write_bar_chart(const std::vector<CaseResult>& results, const std::string& path);

}  // namespace hatch3d::study
