# SPDX-License-Identifier: GPL-3.0-or-later
"""SVG line drawings of the figures (written with fixed decimals, so the same input gives the
same bytes), kept to the subset raster.py draws: rect, line, polygon, polyline, circle, text.
"""

import math

from .image import write_bytes

BLACK = "#333333"  # the black filament as hatch3d preview draws it
WHITE = "#f0f0eb"  # the white filament
BACKGROUND = "#8f9eb3"  # the preview's blue grey


def _n(v):
    s = "%.2f" % v
    return "0.00" if s == "-0.00" else s


def _esc(text):
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


class Svg:
    def __init__(self, width, height, title):
        self.width, self.height, self.title = width, height, title
        self.items = []

    def rect(self, x, y, w, h, fill, stroke="none", sw=1.0):
        self.items.append('<rect x="%s" y="%s" width="%s" height="%s" fill="%s" stroke="%s" stroke-width="%s"/>'
                          % (_n(x), _n(y), _n(w), _n(h), fill, stroke, _n(sw)))

    def line(self, x0, y0, x1, y1, stroke, sw=1.0, dash=None):
        extra = ' stroke-dasharray="%s"' % dash if dash else ""
        self.items.append('<line x1="%s" y1="%s" x2="%s" y2="%s" stroke="%s" stroke-width="%s"%s/>'
                          % (_n(x0), _n(y0), _n(x1), _n(y1), stroke, _n(sw), extra))

    def polygon(self, points, fill, stroke="none", sw=1.0):
        pts = " ".join("%s,%s" % (_n(x), _n(y)) for x, y in points)
        self.items.append('<polygon points="%s" fill="%s" stroke="%s" stroke-width="%s"/>' % (pts, fill, stroke, _n(sw)))

    def text(self, x, y, text, size=14, anchor="start", fill="#000000"):
        self.items.append('<text x="%s" y="%s" font-family="sans-serif" font-size="%s" text-anchor="%s" fill="%s">%s</text>'
                          % (_n(x), _n(y), _n(size), anchor, fill, _esc(text)))

    def write(self, path):
        doc = ['<?xml version="1.0" encoding="UTF-8"?>',
               '<svg xmlns="http://www.w3.org/2000/svg" width="%s" height="%s" viewBox="0 0 %s %s">'
               % (_n(self.width), _n(self.height), _n(self.width), _n(self.height)),
               "<title>%s</title>" % _esc(self.title),
               '<rect x="0" y="0" width="%s" height="%s" fill="#ffffff"/>' % (_n(self.width), _n(self.height))]
        doc += self.items + ["</svg>", ""]
        write_bytes(path, "\n".join(doc).encode())


def _strip(b, sx, sy):
    """The plan of a bead as a rectangle (its ends square), in picture coordinates."""
    x0, y0, x1, y1 = sx(b["x0"]), sy(b["y0"]), sx(b["x1"]), sy(b["y1"])
    d = math.hypot(x1 - x0, y1 - y0)
    if d == 0:
        return None
    k = abs(sx(b["width"]) - sx(0)) / 2
    nx, ny = -(y1 - y0) / d * k, (x1 - x0) / d * k
    return [(x0 + nx, y0 + ny), (x1 + nx, y1 + ny), (x1 - nx, y1 - ny), (x0 - nx, y0 - ny)]


def stadium(cx, base, w, h, scale, steps=10):
    """Eq. 5's cross-section of a bead of width w and height h whose bottom is at `base`
    (picture coordinates, y down, `scale` px per mm): a rectangle with semicircular sides for
    w >= h, a circle of diameter w resting on the layer below otherwise."""
    pts = []
    if w >= h:
        r = h / 2
        cy = base - r * scale
        for side, centre in ((1, cx + (w / 2 - r) * scale), (-1, cx - (w / 2 - r) * scale)):
            for k in range(steps + 1):
                a = -math.pi / 2 + side * 0 + math.pi * k / steps
                a = a if side == 1 else a + math.pi
                pts.append((centre + r * scale * math.cos(a), cy + r * scale * math.sin(a)))
    else:
        r = w / 2
        cy = base - r * scale
        for k in range(2 * steps):
            a = 2 * math.pi * k / (2 * steps)
            pts.append((cx + r * scale * math.cos(a), cy + r * scale * math.sin(a)))
    return pts


def _crossings(beads, xc):
    """Where beads cross the plane x = xc: (y, width, tool)."""
    out = []
    for b in beads:
        lo, hi = min(b["x0"], b["x1"]), max(b["x0"], b["x1"])
        if not lo <= xc < hi or b["x1"] == b["x0"]:
            continue
        t = (xc - b["x0"]) / (b["x1"] - b["x0"])
        out.append((b["y0"] + t * (b["y1"] - b["y0"]), b["width"], b["tool"]))
    out.sort()
    return out


def horizontal_hatching(path, top_layer, below_layer, slab, black_tool, line_distance, cuts, lightness_at, title):
    """Figure 4 (b) and (c): the top layer's beads in plan (black hatching lines of varying
    width, their nozzle paths dashed, over the white layer below) and cross-sections at the
    cuts (each a window of the lines there, as eq. 5 stadiums over the layer below), each with
    w measured from the G-code beside eq. 4's (1 - L) d. Layers are gcode.read_layers' dicts."""
    top, below = top_layer["beads"], below_layer["beads"]
    ht, hb = top_layer["height"], below_layer["height"]
    sx_mm, sy_mm = slab
    plan = 640.0
    scale = plan / max(sx_mm, sy_mm)
    margin = 40.0
    zoom = 90.0  # px per mm in the cross-sections
    window = 4.2  # mm of each cross-section
    sec_h = 120.0
    width = 2 * margin + max(plan, len(cuts) * (window * zoom + margin) - margin)
    height = 2 * margin + 20 + sy_mm * scale + 60 + sec_h
    svg = Svg(width, height, title)
    x_left = margin
    y_top = margin + 20

    def sx(x):
        return x_left + (x + sx_mm / 2) * scale

    def sy(y):
        return y_top + (sy_mm / 2 - y) * scale

    svg.text(margin, margin, "(b) top layer in plan: hatching lines (black) over the white layer below; "
             "dashed: the nozzle's path", 14)
    svg.rect(sx(-sx_mm / 2), sy(sy_mm / 2), sx_mm * scale, sy_mm * scale, BACKGROUND)
    for b in below:
        p = _strip(b, sx, sy)
        if p:
            svg.polygon(p, BLACK if b["tool"] == black_tool else WHITE)
    for b in top:
        p = _strip(b, sx, sy)
        if p:
            svg.polygon(p, BLACK if b["tool"] == black_tool else WHITE)
    for b in top:
        if b["type"] == "SKIN":
            svg.line(sx(b["x0"]), sy(b["y0"]), sx(b["x1"]), sy(b["y1"]), "#e8891c", 0.8, "4,3")
    # Cuts and their cross-sections.
    y_sec = y_top + sy_mm * scale + 60
    measured = []
    for k, xc in enumerate(cuts):
        label = "c%d" % (k + 1)
        svg.line(sx(xc), sy(sy_mm / 2) - 8, sx(xc), sy(-sy_mm / 2) + 8, "#d02020", 1.5, "6,4")
        svg.text(sx(xc), sy(sy_mm / 2) - 12, label, 14, "middle", "#d02020")
        top_x = _crossings(top, xc)
        below_x = _crossings(below, xc)
        skin = [c for c in top_x if c[2] == black_tool]
        if not skin:
            continue
        ymid = skin[len(skin) // 2][0]
        x0 = margin + k * (window * zoom + margin)
        base = y_sec + 60
        L = lightness_at(xc)
        svg.text(x0, y_sec, "(c) cross-section %s at x = %.1f mm, L = %.2f" % (label, xc, L), 14)

        def px(y):
            return x0 + (y - (ymid - window / 2)) * zoom

        for y, w, tool in below_x:  # the layer below on the baseline
            if abs(y - ymid) <= window / 2 + w:
                svg.polygon(stadium(px(y), base, w, hb, zoom), BLACK if tool == black_tool else WHITE, "#555555", 0.8)
        for y, w, tool in top_x:  # the top layer on it
            if abs(y - ymid) <= window / 2 + w:
                svg.polygon(stadium(px(y), base - hb * zoom, w, ht, zoom), BLACK if tool == black_tool else WHITE,
                            "#000000", 0.8)
        # The window's edges cut clean with white.
        svg.rect(x0 - margin, base - ht * zoom - hb * zoom - 20, margin, (ht + hb) * zoom + 30, "#ffffff")
        svg.rect(x0 + window * zoom, base - ht * zoom - hb * zoom - 20, margin, (ht + hb) * zoom + 30, "#ffffff")
        widths = sorted(c[1] for c in skin)
        w = widths[len(widths) // 2]
        expected = (1 - L) * line_distance
        measured.append({"cut": label, "x_mm": xc, "lightness": L, "width_mm": w, "expected_mm": expected,
                         "lines": len(widths), "min_mm": widths[0], "max_mm": widths[-1]})
        svg.text(x0, base + 24, "w = %.2f mm: median of %d lines (G-code E)" % (w, len(widths)), 13)
        svg.text(x0, base + 42, "eq. 4 on a black layer: (1 - L) d = %.2f mm" % expected, 13)
        svg.text(x0, base + 60, "d = %.2f mm, h = %.2f mm; A = pi (h/2)^2 + h (w - h)" % (line_distance, ht), 13)
    svg.write(path)
    return measured
