// SPDX-License-Identifier: GPL-3.0-or-later
// Runs the hatch3d binary as a user would, capturing its exit code, stdout and stderr.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace hatch3d::test {

struct CliRun {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "Suite_Name" of the running test, one path component: parametrised tests' names hold '/'
// ("Slices/CliPreviewGcode.Each.../CanMarlin"), which would name folders that do not exist.
inline std::string test_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = std::string(info->test_suite_name()) + "_" + info->name();
  for (char& c : name)
    if (c == '/') c = '_';
  return name;
}

// The folder this build's tests write into: one per build (named after the binary's path), so
// two checkouts or a mutation run testing at the same time do not share files.
inline std::string temp_root() {
  static const std::string root = [] {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                      ("hatch3d-tests-" + std::to_string(std::hash<std::string>{}(HATCH3D_CLI) % 1000000007));
    std::filesystem::create_directories(dir);
    return dir.string() + "/";
  }();
  return root;
}

// `args` are appended to the binary's path as a shell command line.
inline CliRun run_cli(const std::string& args) {
  // ctest runs tests in parallel: name the capture files after the test and the call.
  static int call = 0;
  const std::string stem = temp_root() + "cli_" + test_name() + "_" + std::to_string(call++);
  const std::string out = stem + ".out", err = stem + ".err";
  const std::string command = std::string(HATCH3D_CLI) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline std::string quoted(const std::string& s) { return "'" + s + "'"; }

// A fresh output folder named after the test (it does not exist yet: the command creates it).
inline std::string out_dir(const std::string& suffix = "") {
  const std::filesystem::path dir = std::filesystem::path(temp_root()) / ("hatch3d_" + test_name() + suffix);
  std::filesystem::remove_all(dir);
  return dir.string();
}

// How often `what` occurs in `text`.
inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace hatch3d::test
