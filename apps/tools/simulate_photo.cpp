// SPDX-License-Identifier: GPL-3.0-or-later
// hatch3d_simulate_photo IN.png OUT.png [--tilt-x DEG] [--tilt-y DEG] [--distance PX] [--scale S]
//                        [--gain G]
// A synthetic photo of a picture (preview --seen of a print, say): the picture laid on a plane,
// turned by --tilt-x and then --tilt-y degrees about its horizontal and vertical centre lines, and
// seen by a pinhole camera --distance pixels (of the picture) away, its focal length that distance
// (so the centre keeps its scale), the result scaled by --scale, its light multiplied by --gain
// (clipped at white, as a camera's sensor is). For the calibration round trip's photos and their
// failures (too small, overexposed); 8-bit sRGB grey out.
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include "core/colour.h"
#include "core/error.h"
#include "render/render.h"
#include "texture/texture.h"

namespace {

double option(int argc, char** argv, const std::string& name, double fallback) {
  for (int k = 3; k + 1 < argc; ++k)
    if (argv[k] == name) return std::atof(argv[k + 1]);
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace hatch3d;
  if (argc < 3) {
    std::cerr << "usage: hatch3d_simulate_photo IN.png OUT.png [--tilt-x DEG] [--tilt-y DEG] [--distance PX] [--scale S] [--gain G]\n";
    return 2;
  }
  try {
    const texture::Photo in = texture::load_photo(argv[1]);
    const double pi = 3.14159265358979323846;
    const double a = option(argc, argv, "--tilt-x", 0) * pi / 180, b = option(argc, argv, "--tilt-y", 0) * pi / 180;
    const double distance = option(argc, argv, "--distance", 4.0 * std::max(in.width, in.height));
    const double scale = option(argc, argv, "--scale", 1), gain = option(argc, argv, "--gain", 1);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(b, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())).toRotationMatrix();
    // Picture pixel (x, y) about its centre -> photo pixel: the plane point R (x, y, 0) seen from
    // (0, 0, -distance), focal length `distance`, then scaled and moved to the photo's centre.
    Eigen::Matrix3d h;
    h << distance * r(0, 0), distance * r(0, 1), 0, distance * r(1, 0), distance * r(1, 1), 0, r(2, 0), r(2, 1), distance;
    render::Image out;
    out.width = std::max(1, static_cast<int>(std::lround(in.width * scale)));
    out.height = std::max(1, static_cast<int>(std::lround(in.height * scale)));
    out.channels = 1;
    out.pixels.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height));
    Eigen::Matrix3d to_photo = Eigen::Matrix3d::Identity();
    to_photo << scale, 0, out.width / 2.0, 0, scale, out.height / 2.0, 0, 0, 1;
    Eigen::Matrix3d from_picture = Eigen::Matrix3d::Identity();
    from_picture << 1, 0, -in.width / 2.0, 0, 1, -in.height / 2.0, 0, 0, 1;
    const Eigen::Matrix3d back = (to_photo * h * from_picture).inverse();
    const auto luminance_at = [&](int i, int j) {
      i = std::clamp(i, 0, in.width - 1), j = std::clamp(j, 0, in.height - 1);
      return colour::luminance_of_lightness(in.lightness[static_cast<std::size_t>(j) * static_cast<std::size_t>(in.width) + static_cast<std::size_t>(i)]);
    };
    const double background = colour::luminance_of_lightness(0.3);
    for (int j = 0; j < out.height; ++j) {
      for (int i = 0; i < out.width; ++i) {
        const Eigen::Vector3d q = back * Eigen::Vector3d(i + 0.5, j + 0.5, 1);
        const double x = q[0] / q[2] - 0.5, y = q[1] / q[2] - 0.5;
        double y_lum = background;
        if (x >= -0.5 && y >= -0.5 && x <= in.width - 0.5 && y <= in.height - 0.5) {
          const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
          const double fx = x - x0, fy = y - y0;
          y_lum = (1 - fy) * ((1 - fx) * luminance_at(x0, y0) + fx * luminance_at(x0 + 1, y0)) +
                  fy * ((1 - fx) * luminance_at(x0, y0 + 1) + fx * luminance_at(x0 + 1, y0 + 1));
        }
        const double grey = colour::linear_to_srgb(std::clamp(gain * y_lum, 0.0, 1.0));
        out.pixels[static_cast<std::size_t>(j) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(std::lround(255 * grey));
      }
    }
    render::write_png(argv[2], out);
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
