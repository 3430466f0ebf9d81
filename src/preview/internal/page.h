// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to src/preview: what every layer picture and page shares (number formatting, the
// picture's frame rule, the <svg> opening with background and label, the slider page, folder
// and file writing), so that outlines.html and hatched.html look and behave alike.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "preview/outlines.h"

namespace hatch3d::preview::page {

// Coordinates with 3 decimals (1 µm: far below a nozzle), "-0.000" written as "0.000" so that
// the same picture is always the same bytes.
void put_mm(std::string& out, double v);
// Widths and dash lengths: 4 significant digits.
void put_width(std::string& out, double v);
// Point p as "x,-y" (SVG's y points down), preceded by a space unless it is the first.
void put_xy(std::string& out, const std::array<double, 2>& p, bool first);

std::string escape_html(const std::string& text);

// The frame around a bounding box: a margin of 3 % of its longer side plus 0.5 mm; an empty box
// (x0 > x1) gives a unit frame around the origin.
Frame frame_around(double x0, double y0, double x1, double y1);

// The opening of a layer picture: <svg> with its view box in mm (+y up, the longest side 800 px),
// <title>, a mid-blue background (black and white both stand out on it, and no grey can be
// mistaken for it) and the label in the top left corner. The caller closes it with </svg>.
std::string svg_begin(const Frame& frame, const std::string& label);

// One layer of a slider page.
struct PageLayer {
  std::size_t index = 0;  // the layer's index in its stack (page.html#N shows it)
  std::string label;      // shown beside the slider
  std::string svg;        // the picture
};

// What a page adds to the common one: CSS rules, controls in the header after the slider's label,
// script run after the slider's.
struct PageExtras {
  std::string style, header, script;
};

// A self-contained page (nothing fetched, works from file://): `kind` and `title` in its title,
// a slider picking one of `layers`, the layer in the address.
std::string layer_page(const std::string& kind, const std::string& title, const std::vector<PageLayer>& layers,
                       const PageExtras& extras = {});

// Creates `dir` if missing. Throws InputError(dir, reason) when a file is in the way or the
// folder cannot be made.
void prepare_folder(const std::string& dir);

// `text` as the whole content of `path`, written atomically.
void write_text(const std::string& path, const std::string& text);

}  // namespace hatch3d::preview::page
