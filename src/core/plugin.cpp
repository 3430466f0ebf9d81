// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/plugin.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace hatch3d::core {

void* plugin_symbol(const std::string& file_name, const char* env_variable, const std::string& build_path,
                    const char* symbol, std::string& problem) {
  std::vector<std::string> paths;
  if (const char* env = env_variable ? std::getenv(env_variable) : nullptr; env && *env) paths.emplace_back(env);
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((exe.parent_path() / file_name).string());
    paths.push_back((exe.parent_path().parent_path() / "lib" / "hatch3d" / file_name).string());
  }
  if (!build_path.empty()) paths.push_back(build_path);
  problem.clear();
  for (const std::string& path : paths) {
    if (!std::filesystem::exists(path, ec)) continue;
    void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);  // kept for the process's life
    if (!handle) {
      const char* why = ::dlerror();
      problem = path + " does not load (" + (why ? why : "unknown reason") + ")";
      continue;
    }
    if (void* address = ::dlsym(handle, symbol)) return address;
    problem = path + " is not the hatch3d plugin it is named after (no " + symbol + ")";
  }
  if (problem.empty()) problem = file_name + " is not installed";
  return nullptr;
}

}  // namespace hatch3d::core
