// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the calibrate stage: the printed ArUco markers' size, the same on both calibration
// prints (and what a photo must resolve of them).
#pragma once

namespace hatch3d::calibrate::detail {

// 6 x 6 cells of 0.7 mm (the 4 x 4 bits and the black border): 3.5 black-and-white layer pairs
// a cell at 0.1 mm layers. A marker block is 8 cells wide: a white margin of one cell each side.
constexpr double kMarkerCell = 0.7;  // mm
constexpr int kMarkerCells = 6;
constexpr double kMarkerSide = kMarkerCells * kMarkerCell;          // 4.2 mm
constexpr double kMarkerBlock = (kMarkerCells + 2) * kMarkerCell;  // 5.6 mm

}  // namespace hatch3d::calibrate::detail
