// SPDX-License-Identifier: GPL-3.0-or-later
// The OpenCV plugin: ArUco markers of the 4 x 4 dictionary (50 markers), found with sub-pixel
// corners, and drawn as cells for the calibration print.
#include <opencv2/aruco.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include <cstdio>
#include <exception>
#include <vector>

#include "internal/aruco_plugin_abi.h"

namespace {

constexpr int kDetectionSize = 1600;  // px: the larger side markers are found at

const cv::Ptr<cv::aruco::Dictionary>& dictionary() {
  static const cv::Ptr<cv::aruco::Dictionary> d = cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  return d;
}

void say(char* error, size_t size, const char* text) {
  if (error && size > 0) std::snprintf(error, size, "%s", text);
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int hatch3d_aruco_detect_v1(const unsigned char* grey, int width, int height,
                                                                              hatch3d_marker* markers, int capacity,
                                                                              char* error, size_t error_size) {
  try {
    const cv::Mat image(height, width, CV_8UC1, const_cast<unsigned char*>(grey));
    std::vector<int> ids;
    std::vector<std::vector<cv::Point2f>> corners, rejected;
    cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
    // Sub-pixel corners: each face's rectification rests on them.
    parameters->cornerRefinementMethod = cv::aruco::CORNER_REFINE_SUBPIX;
    // Printed markers are soft (layer lines, the tone's blur) and seen at up to 60 degrees:
    // thresholds over more window sizes, looser corners, each bit read from the middle 40 % of
    // its cell (the edges are blurred).
    parameters->adaptiveThreshWinSizeMin = 3;
    parameters->adaptiveThreshWinSizeMax = 53;
    parameters->adaptiveThreshWinSizeStep = 4;
    parameters->polygonalApproxAccuracyRate = 0.05;
    parameters->perspectiveRemovePixelPerCell = 8;
    parameters->perspectiveRemoveIgnoredMarginPerCell = 0.3;
    // The thresholds' windows are sized for markers of tens of pixels: a phone's photo, whose
    // markers span hundreds, is found at most 1600 pixels across and its corners refined in the
    // whole picture.
    const int largest = std::max(width, height);
    const double scale = largest > kDetectionSize ? static_cast<double>(kDetectionSize) / largest : 1.0;
    if (scale < 1) {
      cv::Mat small;
      cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
      cv::aruco::detectMarkers(small, dictionary(), corners, ids, parameters, rejected);
      const int window = std::max(3, static_cast<int>(std::lround(1.5 / scale)));
      for (auto& quad : corners) {
        for (auto& c : quad) c *= static_cast<float>(1 / scale);
        cv::cornerSubPix(image, quad, cv::Size(window, window), cv::Size(-1, -1),
                         cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
      }
    } else {
      cv::aruco::detectMarkers(image, dictionary(), corners, ids, parameters, rejected);
    }
    const int n = static_cast<int>(ids.size());
    for (int i = 0; i < n && i < capacity; ++i) {
      markers[i].id = ids[static_cast<size_t>(i)];
      for (int c = 0; c < 4; ++c) {
        markers[i].corners[2 * c] = corners[static_cast<size_t>(i)][static_cast<size_t>(c)].x;
        markers[i].corners[2 * c + 1] = corners[static_cast<size_t>(i)][static_cast<size_t>(c)].y;
      }
    }
    return n;
  } catch (const std::exception& e) {
    say(error, error_size, e.what());
  } catch (...) {
    say(error, error_size, "unknown OpenCV error");
  }
  return -1;
}

extern "C" __attribute__((visibility("default"))) int hatch3d_aruco_cells_v1(int id, unsigned char* cells, int capacity,
                                                                             char* error, size_t error_size) {
  try {
    const int side = dictionary()->markerSize + 2;
    if (id < 0 || id >= dictionary()->bytesList.rows) {
      say(error, error_size, "marker id out of the dictionary's range");
      return -1;
    }
    if (capacity < side * side) {
      say(error, error_size, "too little room for the marker's cells");
      return -1;
    }
    cv::Mat drawn;
    cv::aruco::drawMarker(dictionary(), id, side, drawn, 1);
    for (int r = 0; r < side; ++r)
      for (int c = 0; c < side; ++c) cells[r * side + c] = drawn.at<unsigned char>(r, c) > 127 ? 1 : 0;
    return side;
  } catch (const std::exception& e) {
    say(error, error_size, e.what());
  } catch (...) {
    say(error, error_size, "unknown OpenCV error");
  }
  return -1;
}
