// SPDX-License-Identifier: GPL-3.0-or-later
// Input: a target render and a print render of one camera, the eye's kernel, max_slope.
// Output: both renders as seen from the viewing distance (luminance blurred, then L*/100; white
// share blurred), the pixels both cover, the surface class of each, and the tone metrics of
// each over the view and per class.
//
// The eye's optics blur light: it is the luminance that is averaged, and only what the eye then
// sees becomes lightness. Blurring L* instead would make a fine pattern of the two filaments
// look like the mean of their L*, far darker than it is.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/colour.h"
#include "internal/blur_several.h"
#include "render/render.h"

namespace hatch3d::render {
namespace {

// Two passes (means first), so that a nearly uniform field does not lose its variance to
// cancellation.
ToneStats stats(const std::vector<float>& t, const std::vector<float>& p, const std::vector<std::size_t>& pixels) {
  ToneStats s;
  s.pixels = pixels.size();
  if (pixels.empty()) return s;
  double st = 0, sp = 0, sad = 0;
  for (const std::size_t i : pixels) st += t[i], sp += p[i], sad += std::abs(double(p[i]) - double(t[i]));
  const double n = static_cast<double>(pixels.size());
  const double mt = st / n, mp = sp / n;
  double vt = 0, vp = 0, c = 0;
  for (const std::size_t i : pixels) {
    const double dt = t[i] - mt, dp = p[i] - mp;
    vt += dt * dt, vp += dp * dp, c += dt * dp;
  }
  s.mae = sad / n;
  s.target_mean = mt;
  s.print_mean = mp;
  // A field that does not vary (a uniform grey, a plain print) has no correlation to speak of.
  constexpr double kFlat = 1e-10;
  if (vt / n > kFlat && vp / n > kFlat) s.correlation = std::clamp(c / std::sqrt(vt * vp), -1.0, 1.0);
  return s;
}

ToneMetrics metrics(const std::vector<float>& t, const std::vector<float>& p, const std::vector<std::size_t> (&by)[4],
                    const std::vector<std::size_t>& all) {
  ToneMetrics m;
  m.all = stats(t, p, all);
  m.vertical = stats(t, p, by[static_cast<int>(SurfaceClass::vertical)]);
  m.diagonal = stats(t, p, by[static_cast<int>(SurfaceClass::diagonal)]);
  m.horizontal = stats(t, p, by[static_cast<int>(SurfaceClass::horizontal)]);
  return m;
}

}  // namespace

Comparison compare_renders(const Render& target, const Render& print, const BlurKernel& kernel, double max_slope_deg,
                           const tone::Calibration* calibration) {
  if (target.width != print.width || target.height != print.height || target.luminance.size() != print.luminance.size() ||
      target.white_share.size() != print.white_share.size() || target.luminance.size() != target.white_share.size()) {
    throw std::invalid_argument("compare_renders: the renders differ in size");
  }
  Comparison c;
  c.width = target.width, c.height = target.height;
  auto seen = detail::blur_several({{&target.luminance, &target.coverage},
                                    {&print.luminance, &print.coverage},
                                    {&target.white_share, &target.coverage},
                                    {&print.white_share, &print.coverage}},
                                   c.width, c.height, kernel);
  for (auto* y : {&seen[0], &seen[1]})
    for (float& v : *y) v = static_cast<float>(colour::lightness_of_luminance(v));
  c.target_seen = std::move(seen[0]);
  c.print_seen = std::move(seen[1]);
  c.target_share_seen = std::move(seen[2]);
  c.print_share_seen = std::move(seen[3]);
  const std::size_t n = target.luminance.size();
  if (calibration && calibration->has_curves()) {
    // The calibrated printer: what its curves say the share seen prints on that surface (the
    // mesh's, where the target covers the pixel), in place of Murray-Davies.
    for (std::size_t i = 0; i < n; ++i) {
      if (!print.covered(i)) continue;
      const auto& f = target.covered(i) ? target.normal[i] : print.normal[i];
      c.print_seen[i] = static_cast<float>(
          tone::calibrated_lightness(*calibration, c.print_share_seen[i], tone::surface_of_normal({f[0], f[1], f[2]})));
    }
  }
  c.compared.assign(n, 0);
  c.surface.assign(n, SurfaceClass::none);
  std::vector<std::size_t> all, by[4];
  for (std::size_t i = 0; i < n; ++i) {
    if (target.covered(i)) c.surface[i] = surface_class(target.normal[i], max_slope_deg), ++c.target_pixels;
    if (print.covered(i)) ++c.print_pixels;
    if (!target.covered(i) || !print.covered(i)) continue;
    c.compared[i] = 1;
    all.push_back(i);
    by[static_cast<int>(c.surface[i])].push_back(i);
  }
  c.lightness = metrics(c.target_seen, c.print_seen, by, all);
  c.coverage = metrics(c.target_share_seen, c.print_share_seen, by, all);
  return c;
}

}  // namespace hatch3d::render
