// SPDX-License-Identifier: GPL-3.0-or-later
// A raster bar chart of non-ok results by perturbation and by stage, stacked by result, one bar
// per arithmetic when the study ran both, with a legend in the render stage's 3 x 5 pixel font,
// written with its PNG writer.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "render/render.h"
#include "study/study.h"

namespace hatch3d::study {
namespace {

constexpr int kScale = 2;  // of the render stage's 3 x 5 font

using Rgb = std::array<std::uint8_t, 3>;
// Colours of the non-ok results, diagnostic .. out-of-memory.
constexpr Rgb kColours[kResultCount] = {{0, 0, 0}, {150, 150, 150}, {230, 159, 0}, {213, 94, 0}, {0, 114, 178}, {204, 121, 167}};

struct Canvas {
  render::Image p;
  void fill(int x0, int y0, int x1, int y1, const Rgb& c) { render::fill_rect(p, x0, y0, x1, y1, c); }
  void text(int x, int y, const std::string& s, const Rgb& c) { render::draw_text(p, x, y, s, kScale, c); }
};

int text_width(const std::string& s) { return render::text_width(s, kScale); }

using Counts = std::array<std::size_t, kResultCount>;

// One group of bars on the x axis: a perturbation or a stage, one bar per arithmetic present.
struct Group {
  std::string name;
  std::vector<std::pair<std::string, Counts>> bars;  // (label under the bar, counts)
};

std::size_t failures(const Counts& c) {
  std::size_t n = 0;
  for (std::size_t r = 1; r < kResultCount; ++r) n += c[r];
  return n;
}

constexpr int kLeft = 70, kRight = 190, kBarWidth = 44, kBarGap = 8, kGroupPad = 24, kPlotHeight = 240;

int group_width(const Group& g) {
  const int bars = static_cast<int>(g.bars.size());
  return std::max(text_width(g.name) + 16, 2 * kGroupPad + bars * kBarWidth + (bars - 1) * kBarGap);
}

// A panel: title, scale, the groups' stacked bars (non-ok results), labels. Returns its height.
int draw_panel(Canvas& c, int top, const std::string& title, const std::vector<Group>& groups) {
  const Rgb ink{0, 0, 0}, grid{220, 220, 220};
  std::size_t highest = 0;
  for (const Group& g : groups)
    for (const auto& bar : g.bars) highest = std::max(highest, failures(bar.second));
  c.text(kLeft, top, title, ink);
  const int plot_top = top + 30, y0 = plot_top + kPlotHeight;
  // A scale with about five steps of 1, 2 or 5 times a power of ten.
  const double top_value = std::max<double>(1, double(highest));
  const double raw_step = top_value / 5, power = std::pow(10.0, std::floor(std::log10(raw_step)));
  double step = power;
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw_step) {
      step = std::max(1.0, m * power);
      break;
    }
  const double axis_max = std::ceil(top_value / step) * step;
  auto y_of = [&](double v) { return y0 - static_cast<int>(std::lround(v / axis_max * kPlotHeight)); };
  for (double v = 0; v <= axis_max + 0.5 * step; v += step) {
    c.fill(kLeft, y_of(v), c.p.width - kRight, y_of(v) + 1, grid);
    const std::string label = std::to_string(static_cast<long long>(std::llround(v)));
    c.text(kLeft - 8 - text_width(label), y_of(v) - 5, label, ink);
  }
  int x = kLeft;
  for (const Group& g : groups) {
    const int width = group_width(g);
    const int bars = static_cast<int>(g.bars.size());
    int bar_x0 = x + (width - (bars * kBarWidth + (bars - 1) * kBarGap)) / 2;
    for (const auto& [label, counts] : g.bars) {
      const int bar_x1 = bar_x0 + kBarWidth;
      double base = 0;
      for (std::size_t r = 1; r < kResultCount; ++r) {
        if (counts[r] == 0) continue;
        c.fill(bar_x0, y_of(base + double(counts[r])), bar_x1, y_of(base), kColours[r]);
        base += double(counts[r]);
      }
      const std::string total = std::to_string(static_cast<long long>(base));
      c.text((bar_x0 + bar_x1 - text_width(total)) / 2, y_of(base) - 14, total, ink);
      if (!label.empty()) c.text((bar_x0 + bar_x1 - text_width(label)) / 2, y0 + 8, label, ink);
      bar_x0 = bar_x1 + kBarGap;
    }
    c.text(x + (width - text_width(g.name)) / 2, y0 + (g.bars.size() > 1 ? 24 : 12), g.name, ink);
    x += width;
  }
  c.fill(kLeft, plot_top, kLeft + 1, y0 + 1, ink);
  c.fill(kLeft, y0, c.p.width - kRight, y0 + 1, ink);
  return y0 + 44 - top;
}

}  // namespace

Picture bar_chart(const std::vector<CaseResult>& results) {
  // Per arithmetic: counts by perturbation, and by the stage where the result was decided.
  std::array<std::array<Counts, kPerturbationCount>, 2> by_perturbation{};
  std::array<std::array<Counts, kStageCount>, 2> by_stage{};
  std::array<bool, 2> arithmetic_present{};
  std::array<bool, kPerturbationCount> perturbation_present{};
  std::array<bool, kStageCount> stage_present{};
  for (const auto& r : results) {
    const std::size_t a = static_cast<std::size_t>(r.c.arithmetic), p = static_cast<std::size_t>(r.c.perturbation);
    const std::size_t res = static_cast<std::size_t>(r.result);
    arithmetic_present[a] = perturbation_present[p] = true;
    ++by_perturbation[a][p][res];
    if (r.stage) {
      stage_present[static_cast<std::size_t>(*r.stage)] = true;
      ++by_stage[a][static_cast<std::size_t>(*r.stage)][res];
    }
  }
  const bool both = arithmetic_present[0] && arithmetic_present[1];
  auto bars_of = [&](auto counts_of) {
    std::vector<std::pair<std::string, Counts>> bars;
    for (std::size_t a = 0; a < 2; ++a)
      if (arithmetic_present[a]) bars.emplace_back(both ? to_string(static_cast<Arithmetic>(a)) : "", counts_of(a));
    return bars;
  };
  std::vector<Group> perturbations, stages;
  for (std::size_t p = 0; p < kPerturbationCount; ++p)
    if (perturbation_present[p])
      perturbations.push_back({to_string(static_cast<Perturbation>(p)), bars_of([&](std::size_t a) { return by_perturbation[a][p]; })});
  for (std::size_t s = 0; s < kStageCount; ++s)
    if (stage_present[s])
      stages.push_back({to_string(static_cast<Stage>(s)), bars_of([&](std::size_t a) { return by_stage[a][s]; })});
  int width = 0;
  for (const auto* groups : {&perturbations, &stages}) {
    int w = 0;
    for (const Group& g : *groups) w += group_width(g);
    width = std::max(width, w);
  }
  Canvas c;
  c.p.width = kLeft + std::max(width, 200) + kRight;
  c.p.height = 2 * (30 + kPlotHeight + 44) + 40;
  c.p.pixels.assign(std::size_t(c.p.width) * std::size_t(c.p.height) * 3, 255);
  const std::string cases = " (" + std::to_string(results.size()) + " cases" +
                            (both ? ", exact and double arithmetic" : arithmetic_present[1] ? ", double arithmetic" : "") + ")";
  int top = 15;
  top += draw_panel(c, top, "non-ok results by perturbation" + cases, perturbations) + 10;
  draw_panel(c, top, "non-ok results by stage", stages);
  const Rgb ink{0, 0, 0};
  int ly = 45;
  for (std::size_t r = 1; r < kResultCount; ++r) {
    c.fill(c.p.width - kRight + 20, ly, c.p.width - kRight + 34, ly + 10, kColours[r]);
    c.text(c.p.width - kRight + 40, ly, to_string(static_cast<Result>(r)), ink);
    ly += 20;
  }
  return Picture{c.p.width, c.p.height, std::move(c.p.pixels)};
}

void write_bar_chart(const std::vector<CaseResult>& results, const std::string& path) {
  const Picture p = bar_chart(results);
  render::Image image;
  image.width = p.width;
  image.height = p.height;
  image.channels = 3;
  image.pixels = p.rgb;
  render::write_png(path, image);
}

}  // namespace hatch3d::study
