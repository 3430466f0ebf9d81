// SPDX-License-Identifier: GPL-3.0-or-later
// The ArUco markers, through the OpenCV plugin (internal/aruco_plugin_abi.h).
#include <string>
#include <vector>

#include "calibrate/calibrate.h"
#include "core/error.h"
#include "core/plugin.h"
#include "internal/aruco_plugin_abi.h"

namespace hatch3d::calibrate {
namespace {

template <typename Fn>
Fn plugin_function(const char* symbol, const std::string& where) {
#ifdef HATCH3D_ARUCO_PLUGIN_PATH
  const std::string build_path = HATCH3D_ARUCO_PLUGIN_PATH;
#else
  const std::string build_path;
#endif
  std::string problem;
  void* address = core::plugin_symbol("hatch3d_aruco.so", "HATCH3D_ARUCO_PLUGIN", build_path, symbol, problem);
  if (!address) throw InputError(where, "the calibration markers need OpenCV, but " + problem);
  return reinterpret_cast<Fn>(address);
}

}  // namespace

std::vector<DetectedMarker> find_markers(const std::vector<std::uint8_t>& grey, int width, int height, const std::string& where) {
  static const auto detect = plugin_function<hatch3d_aruco_detect_fn>(HATCH3D_ARUCO_DETECT_SYMBOL, where);
  std::vector<hatch3d_marker> found(256);
  char error[512] = "";
  const int n = detect(grey.data(), width, height, found.data(), static_cast<int>(found.size()), error, sizeof error);
  if (n < 0) throw InputError(where, std::string("finding the markers failed: ") + error);
  std::vector<DetectedMarker> out;
  for (int i = 0; i < n && i < static_cast<int>(found.size()); ++i) {
    DetectedMarker m;
    m.id = found[static_cast<std::size_t>(i)].id;
    for (std::size_t c = 0; c < 4; ++c)
      m.corners[c] = {found[static_cast<std::size_t>(i)].corners[2 * c], found[static_cast<std::size_t>(i)].corners[2 * c + 1]};
    out.push_back(m);
  }
  return out;
}

MarkerCells marker_cells(int id) {
  static const auto cells = plugin_function<hatch3d_aruco_cells_fn>(HATCH3D_ARUCO_CELLS_SYMBOL, "calibration markers");
  MarkerCells out;
  out.cells.resize(64);
  char error[256] = "";
  out.side = cells(id, out.cells.data(), static_cast<int>(out.cells.size()), error, sizeof error);
  if (out.side < 0) throw InputError("marker " + std::to_string(id), error);
  out.cells.resize(static_cast<std::size_t>(out.side * out.side));
  return out;
}

}  // namespace hatch3d::calibrate
