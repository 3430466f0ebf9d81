// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/render: an in-place radix-2 complex FFT and its 2-D form, for the eye model's
// blur (a kernel some 400 pixels wide: direct convolution would take minutes). Plain double
// arithmetic in a fixed order, so results are the same on every run.
#pragma once
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <utility>
#include <vector>

namespace hatch3d::render::detail {

inline std::size_t next_power_of_two(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

// n a power of two; `inverse` without the 1/n factor.
inline void fft(std::complex<double>* data, std::size_t n, std::size_t stride, bool inverse) {
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(data[i * stride], data[j * stride]);
  }
  const double pi = 3.14159265358979323846;
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = 2 * pi / static_cast<double>(len) * (inverse ? 1 : -1);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1, 0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        std::complex<double>& a = data[(i + k) * stride];
        std::complex<double>& b = data[(i + k + len / 2) * stride];
        const std::complex<double> t = b * w;
        b = a - t;
        a += t;
        // Twiddles from the exact angle every 16 steps: the running product drifts otherwise.
        w = (k + 1) % 16 == 0 ? std::polar(1.0, angle * static_cast<double>(k + 1)) : w * step;
      }
    }
  }
}

// Row-major nx x ny, both powers of two. The columns are done as rows of the transpose: strided
// access would miss the cache on every butterfly.
inline void fft2(std::vector<std::complex<double>>& data, std::size_t nx, std::size_t ny, bool inverse) {
  // Rows are independent: in parallel, each the same arithmetic whatever the thread.
  tbb::parallel_for(std::size_t(0), ny, [&](std::size_t y) { fft(&data[y * nx], nx, 1, inverse); });
  std::vector<std::complex<double>> t(data.size());
  constexpr std::size_t kBlock = 32;
  const auto transpose = [](const std::vector<std::complex<double>>& from, std::vector<std::complex<double>>& to,
                            std::size_t w, std::size_t h) {  // from is h rows of w
    for (std::size_t y0 = 0; y0 < h; y0 += kBlock)
      for (std::size_t x0 = 0; x0 < w; x0 += kBlock)
        for (std::size_t y = y0; y < std::min(h, y0 + kBlock); ++y)
          for (std::size_t x = x0; x < std::min(w, x0 + kBlock); ++x) to[x * h + y] = from[y * w + x];
  };
  transpose(data, t, nx, ny);
  tbb::parallel_for(std::size_t(0), nx, [&](std::size_t x) { fft(&t[x * ny], ny, 1, inverse); });
  transpose(t, data, ny, nx);
}

}  // namespace hatch3d::render::detail
