// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d study: the robustness study over a corpus of meshes (issue 7). Every mesh, under each
// perturbation and trial seed, runs in a child process of its own (this binary's hidden
// `study-case` subcommand, exec'd under CPU and address-space limits, killed at a wall-clock
// timeout), so crashes, hangs and running out of memory are results, not the end of the study.
// The child checks invariants after every stage and appends its progress to a protocol file.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <tbb/global_control.h>

#include "apps/hatch3d/commands.h"
#include "apps/hatch3d/progress_bar.h"
#include "apps/hatch3d/settings_options.h"
#include "core/arithmetic.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "gcode/gcode.h"
#include "hatch/hatch.h"
#include "mesh/mesh.h"
#include "preview/outlines.h"
#include "slice/slice.h"
#include "study/study.h"
#include "texture/texture.h"
#include "toolpath/toolpath.h"

#ifndef HATCH3D_PRINTRUN_DIR
#define HATCH3D_PRINTRUN_DIR ""
#endif

namespace hatch3d::cli {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// "load,slice,hatch": each stage needs the ones before it, so the list must be a prefix of
// load, slice, hatch, toolpath, gcode. Returns the last stage.
study::Stage parse_stages(const std::string& text) {
  const auto names = split_list(text);
  if (names.empty()) throw InputError("--stages", "names no stage");
  for (std::size_t i = 0; i < names.size(); ++i) {
    const study::Stage s = study::parse_stage(names[i]);
    if (static_cast<std::size_t>(s) != i)
      throw InputError("--stages", "must list the stages in order from load (each needs the ones before it): load,slice,hatch,toolpath,gcode");
  }
  return static_cast<study::Stage>(names.size() - 1);
}

std::string stage_list(study::Stage last) {
  std::string s;
  for (std::size_t i = 0; i <= static_cast<std::size_t>(last); ++i) s += (i ? "," : "") + std::string(study::to_string(static_cast<study::Stage>(i)));
  return s;
}

// ---------------------------------------------------------------------------------------------
// The child: one case.

struct CaseOptions {
  std::string mesh;  // absolute path
  std::string name;  // relative to the corpus, for messages
  std::string perturbation = "none";
  int trial = 0;
  std::uint64_t seed = 0;
  std::string stages = "load,slice,hatch,toolpath,gcode";
  std::string arithmetic = "exact";
  std::string result;  // protocol file
  std::string work;    // a folder of its own for temporaries
  SettingsOptions settings;
  int threads = 1;
  bool crash_for_test = false;
  bool hang_for_test = false;
};

// Appends protocol lines with write(2), so what was written survives a crash.
class Protocol {
 public:
  explicit Protocol(const std::string& path) : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644)) {}
  ~Protocol() {
    if (fd_ >= 0) ::close(fd_);
  }
  void line(const std::string& text) {
    const std::string l = text + "\n";
    if (fd_ >= 0 && ::write(fd_, l.data(), l.size()) < 0) return;
  }

 private:
  int fd_;
};

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

// The perturbed mesh goes back through load_mesh (weld, repair, orient, validate) by way of an
// OBJ with round-trip exact numbers, loaded as is (mm, Z up, no centring or placing). Its
// materials come back named m0, m1, ...: they are mapped back to the original's, textures and all.
mesh::TexturedMesh reload(const mesh::TexturedMesh& perturbed, const std::string& obj) {
  study::write_obj(perturbed, obj);
  mesh::LoadOptions raw;
  raw.unit = mesh::Unit::mm;
  raw.up = mesh::UpAxis::z;
  raw.center = false;
  raw.place_on_plate = false;
  mesh::TexturedMesh m = mesh::load_mesh(obj, raw);
  std::vector<std::int32_t> to_original(m.materials.size(), -1);
  for (std::size_t i = 0; i < m.materials.size(); ++i) {
    const std::string& n = m.materials[i].name;
    if (n.size() > 1 && n[0] == 'm' && n.find_first_not_of("0123456789", 1) == std::string::npos) {
      const long k = std::stol(n.substr(1));
      if (k >= 0 && static_cast<std::size_t>(k) < perturbed.materials.size()) to_original[i] = static_cast<std::int32_t>(k);
    }
  }
  for (auto& t : m.triangle_material) t = t >= 0 && static_cast<std::size_t>(t) < to_original.size() ? to_original[t] : -1;
  m.materials = perturbed.materials;
  m.textures = perturbed.textures;
  m.source_path = perturbed.source_path;
  return m;
}

int run_case(const CaseOptions& o) {
  Protocol protocol(o.result);
  study::Stage stage = study::Stage::load;
  const std::string obj = (fs::path(o.work) / "perturbed.obj").string();
  const std::string gcode_path = (fs::path(o.work) / "case.gcode").string();
  // Messages name the case's files by the mesh's name: the CSV must not depend on temporary paths.
  auto clean = [&](const std::string& text) {
    const std::string t = replace_all(replace_all(text, obj, o.name + " (perturbed)"), gcode_path, o.name + " (G-code)");
    return study::one_line(replace_all(t, o.mesh, o.name));
  };
  auto start = [&](study::Stage s) {
    stage = s;
    protocol.line(std::string("start ") + study::to_string(s));
    return std::chrono::steady_clock::now();
  };
  auto done = [&](study::Stage s, std::chrono::steady_clock::time_point t0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "done %s %.6f", study::to_string(s),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    protocol.line(buf);
  };
  auto broken = [&](const std::optional<study::Broken>& b) {
    if (!b) return false;
    protocol.line(std::string("invariant ") + study::to_string(stage) + " " + b->invariant + "\t" + clean(b->message));
    return true;
  };
  try {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                      static_cast<std::size_t>(std::max(1, o.threads)));
    const study::Stage last = parse_stages(o.stages);
    const study::Perturbation perturbation = study::parse_perturbation(o.perturbation);
    pipeline::PrintSetup setup = print_setup(o.settings, MeshOptions{}, SliceCliOptions{}, false);
    // The slicer and the hatching (displacement corners, every resolution of their outlines, walls'
    // insets) follow the chosen arithmetic; the toolpath stage's own predicates stay exact.
    setup.slicing.arithmetic = setup.hatching.arithmetic = parse_arithmetic(o.arithmetic);
    auto t0 = start(study::Stage::load);
    if (o.crash_for_test) ::raise(SIGSEGV);
    if (o.hang_for_test)
      for (;;) ::pause();
    fs::create_directories(o.work);
    mesh::TexturedMesh m = mesh::load_mesh(o.mesh);
    if (perturbation != study::Perturbation::none) {
      study::PerturbSettings ps;
      ps.slicing = setup.slicing;
      study::perturb(m, perturbation, o.seed, ps);
      m = reload(m, obj);
    }
    if (broken(study::check_mesh(m))) return 3;
    done(study::Stage::load, t0);
    if (last == study::Stage::load) return 0;

    t0 = start(study::Stage::slice);
    const slice::LayerStack stack = slice::slice_mesh(m, setup.slicing);
    if (broken(study::check_slice(stack, m))) return 3;
    done(study::Stage::slice, t0);
    if (last == study::Stage::slice) return 0;

    // Hatching, toolpaths and G-code a window of layers at a time, as `hatch3d slice` does, so a
    // tall print needs the memory of a few windows, not of the whole hatched stack.
    t0 = start(study::Stage::hatch);
    // As `hatch3d slice` does before it hatches: a model larger than the machine is refused (a
    // metre-scale file read as millimetres has ~10,000 layers of metre-long outlines: minutes of
    // hatching for a print that cannot be made). The slice stage above still studies it.
    pipeline::check_model_fits(m, setup.printer, o.name);
    (void)pipeline::place_prime_tower(setup, m, o.name);
    const texture::ToneOptions tone = pipeline::tone_options(setup.settings);
    const texture::MeshTones tones = texture::prepare_tones(m, tone);
    const tone::ToneMap tone_map(pipeline::tone_settings(setup.settings, tone.source));
    const hatch::LightnessAt lightness = pipeline::white_share_on_outlines(m, tones, tone_map);
    for (std::size_t a = 0; a < stack.layers.size(); a += pipeline::kLayerWindow) {
      const std::size_t b = std::min(stack.layers.size(), a + pipeline::kLayerWindow);
      if (broken(study::check_hatch(hatch::hatch_layers(stack, lightness, setup.hatching, a, b), setup.hatching))) return 3;
    }
    done(study::Stage::hatch, t0);
    if (last == study::Stage::hatch) return 0;

    // The toolpath stage re-slices and re-hatches its windows (plan_layers, shared with `slice`):
    // its time includes theirs. Each layer's plan is checked, then written (gcode stage) or dropped.
    t0 = start(study::Stage::toolpath);
    const slice::Slicer slicer(m, setup.slicing);
    if (slicer.layer_count() == 0) throw InputError(o.name, "the mesh has no layers to print (is it flat?)");
    gcode::JobInfo job;
    job.sources = {{o.name, ""}};
    std::optional<gcode::GcodeWriter> writer;
    if (last == study::Stage::gcode) writer.emplace(gcode_path, setup.printer, job, slicer.layer_count());
    std::optional<study::Broken> plan_broken;
    slice::SliceReport report;
    struct Stop {};
    try {
      pipeline::plan_layers(m, tones, tone_map, slicer, setup,
                  [&](toolpath::LayerPlan&& plan) {
                    plan_broken = study::check_toolpaths({plan});
                    if (plan_broken) throw Stop{};
                    if (!writer) return;
                    try {
                      writer->add(std::move(plan));
                    } catch (const InputError&) {
                      stage = study::Stage::gcode;
                      throw;
                    }
                  },
                  {}, report, {});
    } catch (const Stop&) {
    }
    if (broken(plan_broken)) return 3;
    done(study::Stage::toolpath, t0);
    if (last == study::Stage::toolpath) return 0;

    t0 = start(study::Stage::gcode);
    writer->finish();
    writer.reset();
    const char* env = std::getenv("HATCH3D_PRINTRUN_PATH");
    const std::string printrun = env && *env ? env : HATCH3D_PRINTRUN_DIR;
    const study::GcoderCheck read = study::check_gcode_with_gcoder(gcode_path, printrun);
    std::optional<study::Broken> gcode_broken = read.broken;
    if (!read.available) {
      std::cerr << "warning: " << o.name << ": printrun's gcoder is not available (python3 and " << printrun
                << "); the G-code was read by hatch3d's own reader\n";
      gcode_broken = study::check_gcode_text(gcode_path);
    }
    fs::remove(gcode_path);
    if (broken(gcode_broken)) return 3;
    done(study::Stage::gcode, t0);
    return 0;
  } catch (const InputError& e) {
    protocol.line(std::string("diagnostic ") + study::to_string(stage) + "\t" + clean(e.path() + ": " + e.reason()));
    return 2;
  } catch (const std::bad_alloc&) {
    protocol.line(std::string("oom ") + study::to_string(stage) + "\tstd::bad_alloc");
    return 4;
  } catch (const std::exception& e) {
    protocol.line(std::string("internal ") + study::to_string(stage) + "\t" + clean(e.what()));
    return 5;
  }
}

// ---------------------------------------------------------------------------------------------
// The parent: the whole study, or a merge of CSVs.

struct StudyOptions {
  std::string corpus;
  std::string perturb = "none";
  int trials = 1;
  std::uint64_t seed = 1;
  std::string stages = "load,slice,hatch,toolpath,gcode";
  std::string arithmetic = "exact";
  std::string shard;  // "I/N"
  unsigned jobs = 0;  // 0: the cores
  double timeout_s = 120;
  std::size_t memory_mb = 4096;
  std::string output;
  std::vector<std::string> merge;
  SettingsOptions settings;
  bool quiet = false;
  std::string inject_for_test;  // crash | hang: every child does that (tests only)
};

std::string stem_of(const std::string& output) {
  const fs::path p(output);
  return p.extension() == ".csv" ? (p.parent_path() / p.stem()).string() : output;
}

std::string read_text(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, fs::exists(path, ec) ? "is not a regular file" : "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened for reading");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_outputs(const std::vector<study::CaseResult>& results, const std::string& output) {
  const std::string stem = stem_of(output);
  const std::string md = stem + ".md", png = stem + ".png";
  const std::string csv = study::to_csv(results);
  const std::string summary = study::summary_markdown(results, "hatch3d study");
  // The picture first (the likeliest to fail), the CSV last: a CSV on disk means all three are.
  study::write_bar_chart(results, png);
  write_file_atomically(md, [&](std::ostream& out) { out << summary; });
  write_file_atomically(output, [&](std::ostream& out) { out << csv; });
}

void say_counts(const std::vector<study::CaseResult>& results, const std::string& output) {
  std::array<std::size_t, study::kResultCount> n{};
  for (const auto& r : results) ++n[static_cast<std::size_t>(r.result)];
  std::cerr << output << ": " << results.size() << " cases";
  for (std::size_t r = 0; r < study::kResultCount; ++r)
    if (n[r]) std::cerr << ", " << study::to_string(static_cast<study::Result>(r)) << " " << n[r];
  std::cerr << " (summary " << stem_of(output) << ".md, chart " << stem_of(output) << ".png)\n";
}

int run_merge(const StudyOptions& o) {
  if (!o.corpus.empty()) throw InputError("--merge", "merges CSVs: --corpus is not used with it");
  std::vector<std::vector<study::CaseResult>> parts;
  for (const auto& path : o.merge) parts.push_back(study::read_csv(read_text(path), path));
  const auto results = study::merge_results(std::move(parts), o.merge);
  write_outputs(results, o.output);
  if (!o.quiet) say_counts(results, o.output);
  return 0;
}

std::string self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("/proc/self/exe", "cannot find the hatch3d binary to run the cases: " + ec.message());
  return p.string();
}

int run_study(const StudyOptions& o) {
  if (o.output.empty()) throw InputError("-o", "an output CSV file is required");
  const std::string stem = stem_of(o.output);
  for (const auto& path : {o.output, stem + ".md", stem + ".png"}) check_can_write(path);
  if (!o.merge.empty()) return run_merge(o);
  if (o.corpus.empty()) throw InputError("--corpus", "a corpus folder is required (or --merge CSV...)");
  std::vector<study::Perturbation> perturbations;
  for (const auto& name : split_list(o.perturb)) perturbations.push_back(study::parse_perturbation(name));
  if (perturbations.empty()) throw InputError("--perturb", "names no perturbation");
  if (o.trials < 1 || o.trials > 1000000) throw InputError("--trials", "must lie in [1, 1000000]");
  const study::Stage last = parse_stages(o.stages);
  std::vector<Arithmetic> arithmetics;
  for (const auto& name : split_list(o.arithmetic)) {
    const Arithmetic a = parse_arithmetic(name);
    if (std::find(arithmetics.begin(), arithmetics.end(), a) == arithmetics.end()) arithmetics.push_back(a);
  }
  if (arithmetics.empty()) throw InputError("--arithmetic", "names no arithmetic (exact, double or exact,double)");
  std::size_t shard_index = 1, shard_count = 1;
  if (!o.shard.empty()) {
    unsigned long i = 0, n = 0;
    char tail = 0;
    if (std::sscanf(o.shard.c_str(), "%lu/%lu%c", &i, &n, &tail) != 2 || n < 1 || i < 1 || i > n)
      throw InputError("--shard", "must be I/N with 1 <= I <= N, e.g. 2/8");
    shard_index = i, shard_count = n;
  }
  if (!(o.timeout_s > 0) || o.timeout_s > 1e6) throw InputError("--timeout", "must lie in (0, 1e6] seconds");
  if (o.memory_mb != 0 && o.memory_mb < 64) throw InputError("--memory", "must be 0 (no limit) or at least 64 MB");
  if (o.inject_for_test != "" && o.inject_for_test != "crash" && o.inject_for_test != "hang")
    throw InputError("--inject-for-test", "must be crash or hang");
  (void)print_setup(o.settings, MeshOptions{}, SliceCliOptions{}, false);  // bad profiles and settings fail here, not in every child

  const std::vector<std::string> meshes = study::corpus_meshes(o.corpus);
  if (meshes.empty()) throw InputError(o.corpus, "holds no mesh file (of any extension hatch3d info reads)");
  const auto cases =
      study::shard(study::make_cases(meshes, perturbations, o.trials, o.seed, arithmetics), shard_index, shard_count);
  const fs::path corpus = fs::absolute(o.corpus);
  const std::string exe = self_executable();

  std::string pattern = (fs::temp_directory_path() / "hatch3d-study-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) throw InputError(fs::temp_directory_path().string(), "cannot make a temporary folder");
  const fs::path work = pattern;
  struct Cleanup {
    fs::path dir;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{work};

  std::vector<study::ChildJob> jobs;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const study::Case& c = cases[k];
    const fs::path dir = work / std::to_string(k);
    fs::create_directories(dir);
    study::ChildJob job;
    job.argv = {exe,
                "study-case",
                "--mesh",
                (corpus / c.mesh).string(),
                "--name",
                c.mesh,
                "--perturb",
                study::to_string(c.perturbation),
                "--trial",
                std::to_string(c.trial),
                "--seed",
                std::to_string(c.seed),
                "--arithmetic",
                to_string(c.arithmetic),
                "--stages",
                stage_list(last),
                "--result",
                (dir / "protocol").string(),
                "--work",
                (dir / "tmp").string()};
    if (!o.settings.profile.empty()) job.argv.insert(job.argv.end(), {"--profile", o.settings.profile});
    for (const auto& s : o.settings.overrides) job.argv.insert(job.argv.end(), {"--set", s});
    if (o.inject_for_test == "crash") job.argv.push_back("--crash-for-test");
    if (o.inject_for_test == "hang") job.argv.push_back("--hang-for-test");
    job.stderr_path = (dir / "stderr").string();
    jobs.push_back(std::move(job));
  }
  study::ChildLimits limits;
  limits.timeout_s = o.timeout_s;
  limits.memory_mb = o.memory_mb;
  limits.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::vector<study::ChildOutcome> outcomes;
  {
    ProgressBar bar(o.quiet);
    const ProgressCallback draw = bar.callback();
    std::string label;
    outcomes = study::run_children(jobs, limits, [&](std::size_t done, std::size_t total) {
      if (!draw) return;
      label = "study: " + std::to_string(done) + "/" + std::to_string(total) + " cases";
      draw(label.c_str(), static_cast<double>(done) / static_cast<double>(total));
    });
  }
  std::vector<study::CaseResult> results;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const fs::path dir = work / std::to_string(k);
    std::string protocol, errors;
    try {
      protocol = read_text((dir / "protocol").string());
    } catch (const InputError&) {
    }
    try {
      errors = read_text((dir / "stderr").string());
    } catch (const InputError&) {
    }
    results.push_back(study::classify(cases[k], protocol, outcomes[k], errors));
  }
  write_outputs(results, o.output);
  if (!o.quiet) say_counts(results, o.output);
  return 0;
}

}  // namespace

Command add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* sub = app.add_subcommand(
      "study",
      "Robustness study over a corpus of meshes: every mesh x perturbation x trial in a child process of its own, with "
      "invariants checked after each stage; writes a CSV, a Markdown summary (STEM.md) and a bar chart (STEM.png)");
  sub->add_option("--corpus", o->corpus,
                  "Folder of meshes, searched recursively for every extension `hatch3d info` reads (OBJ, OFF and "
                  "whatever assimp imports)");
  sub->add_option("--perturb", o->perturb,
                  "Comma-separated perturbations of each loaded mesh: none, rotate (random rotation about a random "
                  "axis), jitter (every coordinate moved by a few ULPs or up to 1 nm), snap-to-planes (z within 1 % of "
                  "a layer of a slicing plane put exactly on it), scale (random factor 0.5..2), duplicate-faces (copies "
                  "of ~1 % of the triangles), flip-some-faces (~1 % reversed); the perturbed mesh is reloaded through "
                  "the loader's repair and validation (default: none)");
  sub->add_option("--trials", o->trials, "Trials (seeds) per mesh and perturbation (default: 1)");
  sub->add_option("--seed", o->seed,
                  "Study seed; each case's own seed is a hash of it, the mesh's path in the corpus, the perturbation "
                  "and the trial (default: 1)");
  sub->add_option("--stages", o->stages,
                  "Stages to run, in order from load: load,slice,hatch,toolpath,gcode (default: all five)");
  sub->add_option("--arithmetic", o->arithmetic,
                  "exact, double or exact,double: which arithmetic decides the slicing and hatching geometry. double "
                  "is the floating-point baseline (each triangle sliced on its own with a 1e-9 mm tolerance, "
                  "segments joined by their ends' proximity, orientations and intersections in double with that "
                  "tolerance); with both, every case runs twice and the summary compares them (default: exact)");
  sub->add_option("--shard", o->shard,
                  "Run only shard I of N (I/N, 1-based): case k of the sorted case list goes to shard k mod N + 1");
  sub->add_option("--jobs,-j", o->jobs, "Child processes at once (default: the number of cores)");
  sub->add_option("--timeout", o->timeout_s,
                  "Wall-clock seconds per case before the child is killed (result: timeout); its CPU limit is this + 1 "
                  "s (default: 120)");
  sub->add_option("--memory", o->memory_mb,
                  "Address-space limit per child in MB (result: out-of-memory when exceeded); 0: none (default: 4096)");
  sub->add_option("-o,--output", o->output,
                  "Output CSV (one row per case: mesh, perturbation, trial, arithmetic, seed, result, stage, invariant, message, "
                  "seconds per stage, peak RSS in MB); STEM.md and STEM.png are written beside it")
      ->required();
  sub->add_option("--merge", o->merge,
                  "Instead of running: join these study CSVs (same header; sorted; duplicate cases refused) into -o")
      ->expected(1, -1);
  add_settings_options(*sub, o->settings);
  sub->add_flag("-q,--quiet", o->quiet, "No progress bar and no closing line on stderr");
  sub->add_option("--inject-for-test", o->inject_for_test, "Tests only: every child crashes or hangs")->group("");
  return {sub, [o]() -> int {
            return run_reporting_errors_for(o->output, [&]() { return run_study(*o); });
          }};
}

Command add_study_case_command(CLI::App& app) {
  auto o = std::make_shared<CaseOptions>();
  CLI::App* sub = app.add_subcommand("study-case", "Internal: one case of hatch3d study (run by it in a child process)");
  sub->group("");  // hidden
  sub->add_option("--mesh", o->mesh, "Mesh file")->required();
  sub->add_option("--name", o->name, "The mesh's name in messages");
  sub->add_option("--perturb", o->perturbation, "Perturbation");
  sub->add_option("--trial", o->trial, "Trial");
  sub->add_option("--seed", o->seed, "The case's seed");
  sub->add_option("--stages", o->stages, "Stages, in order from load");
  sub->add_option("--arithmetic", o->arithmetic, "exact or double");
  sub->add_option("--result", o->result, "Protocol file (appended to)")->required();
  sub->add_option("--work", o->work, "Folder for temporaries")->required();
  sub->add_option("--threads", o->threads, "Worker threads (default 1)");
  add_settings_options(*sub, o->settings);
  sub->add_flag("--crash-for-test", o->crash_for_test, "Raise SIGSEGV (tests of the study's crash handling)");
  sub->add_flag("--hang-for-test", o->hang_for_test, "Sleep forever (tests of the study's timeout)");
  return {sub, [o]() -> int {
            if (o->name.empty()) o->name = o->mesh;
            return run_case(*o);
          }};
}

}  // namespace hatch3d::cli
