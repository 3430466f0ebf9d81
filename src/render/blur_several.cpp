// SPDX-License-Identifier: GPL-3.0-or-later
// Input: buffers of values with their weights (coverage), the picture size and a kernel.
// Output: each buffer's normalised convolution sum k w v / sum k w.
//
// By FFT: v w and w packed as the real and imaginary parts of one array (the kernel is point
// symmetric, so its transform is real and keeps them apart), padded so that the circular
// convolution cannot wrap back into the picture. The kernel is cut at the picture's diagonal:
// no two pixels lie farther apart, so nothing beyond could contribute. Its transform is made
// once for all buffers.
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include "internal/blur_several.h"
#include "internal/fft.h"

namespace hatch3d::render::detail {

std::vector<std::vector<float>> blur_several(const std::vector<BlurInput>& inputs, int width, int height,
                                             const BlurKernel& kernel) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (width <= 0 || height <= 0) throw std::invalid_argument("blur: empty picture");
  for (const BlurInput& in : inputs)
    if (in.values->size() != n || in.weights->size() != n) throw std::invalid_argument("blur: sizes differ");
  const int side = 2 * kernel.radius_px + 1;
  if (kernel.weights.size() != static_cast<std::size_t>(side) * static_cast<std::size_t>(side))
    throw std::invalid_argument("blur: kernel size");
  const int r = std::min(kernel.radius_px, static_cast<int>(std::ceil(std::hypot(width, height))));
  const std::size_t nx = next_power_of_two(static_cast<std::size_t>(width + r));
  const std::size_t ny = next_power_of_two(static_cast<std::size_t>(height + r));
  // The kernel's transform, once for all inputs.
  std::vector<std::complex<double>> k(nx * ny);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const double w = kernel.weights[static_cast<std::size_t>(dy + kernel.radius_px) * static_cast<std::size_t>(side) +
                                      static_cast<std::size_t>(dx + kernel.radius_px)];
      const std::size_t ix = static_cast<std::size_t>((dx + static_cast<long>(nx)) % static_cast<long>(nx));
      const std::size_t iy = static_cast<std::size_t>((dy + static_cast<long>(ny)) % static_cast<long>(ny));
      k[iy * nx + ix] = w;
    }
  }
  fft2(k, nx, ny, false);
  std::vector<std::vector<float>> outputs;
  std::vector<std::complex<double>> data(nx * ny);
  for (const BlurInput& in : inputs) {
    std::fill(data.begin(), data.end(), std::complex<double>());
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
        const double w = std::clamp(static_cast<double>((*in.weights)[i]), 0.0, 1.0);
        data[static_cast<std::size_t>(y) * nx + static_cast<std::size_t>(x)] = {w * (*in.values)[i], w};
      }
    }
    fft2(data, nx, ny, false);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] *= k[i].real();
    fft2(data, nx, ny, true);
    const double scale = 1.0 / static_cast<double>(nx * ny);
    std::vector<float> out(n, 0.0f);
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::complex<double> c = data[static_cast<std::size_t>(y) * nx + static_cast<std::size_t>(x)] * scale;
        // A weight this small is rounding noise of the transform, not coverage.
        if (c.imag() > 1e-9)
          out[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)] =
              static_cast<float>(c.real() / c.imag());
      }
    }
    outputs.push_back(std::move(out));
  }
  return outputs;
}

}  // namespace hatch3d::render::detail
