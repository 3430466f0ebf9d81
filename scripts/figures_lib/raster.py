# SPDX-License-Identifier: GPL-3.0-or-later
"""Rasterises the subset of SVG that the figures write, in plain Python, so that every SVG
figure also gets a PNG without rsvg-convert, Cairo or PIL (none of which scripts/setup installs)
and the PNG is the same on every machine.

Supported: <svg> with width/height and viewBox (no transform), <g> (presentation attributes
inherited), <rect>, <line>, <polyline>, <polygon>, <circle>, <path> with M/L/H/V/Z (absolute
or relative), <text> (drawn with the bitmap font of font.py; anchor start/middle/end), <title>
and <desc> (ignored). Attributes: fill, stroke, stroke-width, stroke-dasharray, stroke-linecap,
fill-opacity, stroke-opacity, opacity, fill-rule, font-size, text-anchor (others, such as
stroke-linejoin, are ignored: joins are always round). Colours: #rgb, #rrggbb, "none" and a few
names. Other elements, transforms, curves and colours raise ValueError rather than draw wrongly.

Fills are exact-area coverage along each of 4 sub-scanlines per pixel row (nonzero or even-odd),
strokes are filled outlines (one rectangle per segment, round joins; round/square/butt caps),
so overlapping pieces of one stroke do not darken each other.
"""

import math
import re
import xml.etree.ElementTree as ET

from . import font
from .image import Image

SUBROWS = 4
_NAMED = {"black": (0, 0, 0), "white": (255, 255, 255), "red": (255, 0, 0), "green": (0, 128, 0),
          "blue": (0, 0, 255), "grey": (128, 128, 128), "gray": (128, 128, 128), "orange": (255, 165, 0),
          "yellow": (255, 255, 0)}
_INHERITED = ("fill", "stroke", "stroke-width", "stroke-dasharray", "stroke-linecap", "fill-opacity",
              "stroke-opacity", "fill-rule", "font-size", "text-anchor", "font-family")


def parse_colour(text):
    text = (text or "").strip()
    if text in ("", "none", "transparent"):
        return None
    if text.startswith("#"):
        h = text[1:]
        if len(h) == 3:
            h = "".join(c * 2 for c in h)
        if len(h) != 6:
            raise ValueError("colour " + text)
        return tuple(int(h[i:i + 2], 16) for i in (0, 2, 4))
    if text in _NAMED:
        return _NAMED[text]
    raise ValueError("colour " + text)


def _numbers(text):
    return [float(v) for v in re.findall(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", text or "")]


def _signed_area(points):
    a = 0.0
    n = len(points)
    for i in range(n):
        x0, y0 = points[i]
        x1, y1 = points[(i + 1) % n]
        a += x0 * y1 - x1 * y0
    return a / 2


def _positive(points):
    return points if _signed_area(points) >= 0 else points[::-1]


def _circle_points(cx, cy, r, scale):
    n = max(12, min(96, int(2 * math.pi * r * scale / 2)))
    return [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n)]


class Canvas:
    def __init__(self, width, height, background=(255, 255, 255)):
        self.image = Image(width, height, background)

    def fill(self, rings, colour, alpha=1.0, evenodd=False):
        """Fills the region of `rings` (lists of (x, y) in pixels) under the nonzero or even-odd
        rule with `colour` at opacity `alpha`, anti-aliased."""
        if colour is None or alpha <= 0:
            return
        edges = []
        ymin, ymax = float("inf"), float("-inf")
        for ring in rings:
            n = len(ring)
            if n < 3:
                continue
            for i in range(n):
                x0, y0 = ring[i]
                x1, y1 = ring[(i + 1) % n]
                if y0 == y1:
                    continue
                direction = 1 if y1 > y0 else -1
                if y0 > y1:
                    x0, y0, x1, y1 = x1, y1, x0, y0
                edges.append((y0, y1, x0, (x1 - x0) / (y1 - y0), direction))
                ymin, ymax = min(ymin, y0), max(ymax, y1)
        if not edges:
            return
        img = self.image
        w, h = img.width, img.height
        row0 = max(0, int(math.floor(ymin)))
        row1 = min(h, int(math.ceil(ymax)))
        if row0 >= row1:
            return
        edges.sort()
        xmin = max(0, int(math.floor(min(min(e[2], e[2] + (e[1] - e[0]) * e[3]) for e in edges))))
        xmax = min(w, int(math.ceil(max(max(e[2], e[2] + (e[1] - e[0]) * e[3]) for e in edges))) + 1)
        if xmin >= xmax:
            return
        run = bytes(colour) * (xmax - xmin)
        active = []
        k = 0
        for row in range(row0, row1):
            spans = []
            for s in range(SUBROWS):
                y = row + (s + 0.5) / SUBROWS
                while k < len(edges) and edges[k][0] <= y:
                    active.append(edges[k])
                    k += 1
                active = [e for e in active if e[1] > y]
                xs = sorted((e[2] + (y - e[0]) * e[3], e[4]) for e in active if e[0] <= y)
                winding = 0
                start = None
                for x, d in xs:
                    before = winding
                    winding += d
                    inside_before = (before % 2 == 1) if evenodd else before != 0
                    inside_after = (winding % 2 == 1) if evenodd else winding != 0
                    if not inside_before and inside_after:
                        start = x
                    elif inside_before and not inside_after and start is not None:
                        spans.append((max(float(xmin), start), min(float(xmax), x)))
                        start = None
            if spans:
                self._blend_row(row, spans, xmin, xmax, colour, alpha, run)

    def _blend_row(self, row, spans, xmin, xmax, colour, alpha, run):
        """Coverage of the row's sub-scanline spans, exact along x, blended into the picture."""
        n = xmax - xmin
        part = [0.0] * (n + 1)  # coverage at the span ends
        diff = [0] * (n + 1)    # whole pixels, as a difference array
        for x0, x1 in spans:
            if x1 <= x0:
                continue
            i0, i1 = int(x0), int(x1)
            if i0 == i1:
                part[i0 - xmin] += x1 - x0
                continue
            part[i0 - xmin] += i0 + 1 - x0
            diff[i0 + 1 - xmin] += 1
            diff[i1 - xmin] -= 1
            if i1 < xmax:
                part[i1 - xmin] += x1 - i1
        img = self.image
        base = 3 * row * img.width
        whole = 0
        i = 0
        full = SUBROWS
        while i < n:
            whole += diff[i]
            c = whole + part[i]
            if c >= full - 1e-9 and alpha >= 1:
                # A run of fully covered pixels: one slice assignment.
                j = i + 1
                w2 = whole
                while j < n:
                    w2 += diff[j]
                    if w2 + part[j] < full - 1e-9:
                        break
                    j += 1
                img.pixels[base + 3 * (xmin + i):base + 3 * (xmin + j)] = run[:3 * (j - i)]
                for t in range(i + 1, j):
                    whole += diff[t]
                i = j
                continue
            if c > 0:
                img.blend_pixel(xmin + i, row, colour, min(1.0, c / full) * alpha)
            i += 1

    def text(self, x, y, text, size, colour, anchor):
        scale = max(1, int(round(size / 10.0)))
        self.image.text(int(round(x)), int(round(y - 7 * scale)), text, scale, colour, anchor)


def _dash(points, pattern, closed):
    """Splits a polyline into its dashes (lists of points)."""
    if closed:
        points = points + [points[0]]
    if not pattern or sum(pattern) <= 0:
        return [points]
    if len(pattern) % 2:
        pattern = pattern * 2
    pieces, current = [], [points[0]]
    k, left, on = 0, pattern[0], True
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        seg = math.hypot(x1 - x0, y1 - y0)
        t = 0.0
        while seg - t > left:
            t += left
            p = (x0 + (x1 - x0) * t / seg, y0 + (y1 - y0) * t / seg)
            if on:
                current.append(p)
                pieces.append(current)
            current = [p]
            on = not on
            k = (k + 1) % len(pattern)
            left = pattern[k]
        left -= seg - t
        current.append((x1, y1))
    if on and len(current) > 1:
        pieces.append(current)
    return pieces


def _stroke_rings(points, width, cap, closed, scale):
    """The outline of a stroke as positive rings: a rectangle per segment, a disc per joint
    (and per end for round caps)."""
    r = width / 2
    rings = []
    n = len(points)
    segs = list(zip(points, points[1:])) + ([(points[-1], points[0])] if closed and n > 2 else [])
    for (x0, y0), (x1, y1) in segs:
        d = math.hypot(x1 - x0, y1 - y0)
        if d == 0:
            continue
        ux, uy = (x1 - x0) / d, (y1 - y0) / d
        nx, ny = -uy * r, ux * r
        if cap == "square":
            x0, y0, x1, y1 = x0 - ux * r, y0 - uy * r, x1 + ux * r, y1 + uy * r
        rings.append(_positive([(x0 + nx, y0 + ny), (x1 + nx, y1 + ny), (x1 - nx, y1 - ny), (x0 - nx, y0 - ny)]))
    joints = points if closed else points[1:-1]
    if cap == "round" and not closed:
        joints = points
    for x, y in joints:
        rings.append(_positive(_circle_points(x, y, r, scale)))
    if not rings and cap == "round" and points:
        rings.append(_positive(_circle_points(points[0][0], points[0][1], r, scale)))
    return rings


def _path_rings(d):
    rings, current = [], []
    tokens = re.findall(r"[MmLlHhVvZz]|[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?", d)
    if re.search(r"[AaCcQqSsTt]", d):
        raise ValueError("path commands beyond M/L/H/V/Z")
    cmd, i, x, y = None, 0, 0.0, 0.0
    closed_flags = []
    while i < len(tokens):
        t = tokens[i]
        if t.isalpha():
            cmd = t
            i += 1
            if cmd in "Zz":
                if current:
                    rings.append(current)
                    closed_flags.append(True)
                    x, y = current[0]
                current = []
            continue
        if cmd in "Mm":
            dx, dy = float(tokens[i]), float(tokens[i + 1])
            i += 2
            if current:
                rings.append(current)
                closed_flags.append(False)
            x, y = (x + dx, y + dy) if cmd == "m" else (dx, dy)
            current = [(x, y)]
            cmd = "l" if cmd == "m" else "L"
        elif cmd in "Ll":
            dx, dy = float(tokens[i]), float(tokens[i + 1])
            i += 2
            x, y = (x + dx, y + dy) if cmd == "l" else (dx, dy)
            current.append((x, y))
        elif cmd in "Hh":
            v = float(tokens[i])
            i += 1
            x = x + v if cmd == "h" else v
            current.append((x, y))
        elif cmd in "Vv":
            v = float(tokens[i])
            i += 1
            y = y + v if cmd == "v" else v
            current.append((x, y))
        else:
            raise ValueError("path data " + d[:40])
    if current:
        rings.append(current)
        closed_flags.append(False)
    return rings, closed_flags


def render_svg(svg_path, png_path, scale=1.0, background=(255, 255, 255)):
    """Writes the PNG of an SVG of the supported subset at `scale` pixels per SVG unit."""
    tree = ET.parse(svg_path)
    root = tree.getroot()
    tag = root.tag.split("}")[-1]
    if tag != "svg":
        raise ValueError(svg_path + ": no <svg> root")
    vb = _numbers(root.get("viewBox"))
    if len(vb) == 4:
        ox, oy, vw, vh = vb
    else:
        ox, oy = 0.0, 0.0
        vw, vh = _numbers(root.get("width"))[0], _numbers(root.get("height"))[0]
    width, height = max(1, int(round(vw * scale))), max(1, int(round(vh * scale)))
    canvas = Canvas(width, height, background)

    def tx(x, y):
        return ((x - ox) * scale, (y - oy) * scale)

    def walk(node, style):
        tag = node.tag.split("}")[-1]
        if "transform" in node.attrib:
            raise ValueError(svg_path + ": transform attributes are not supported")
        st = dict(style)
        for key in _INHERITED:
            if key in node.attrib:
                st[key] = node.attrib[key]
        opacity = float(node.get("opacity", "1"))
        fill = parse_colour(st.get("fill", "#000000"))
        stroke = parse_colour(st.get("stroke", "none"))
        sw = float(st.get("stroke-width", "1")) * scale
        fa = float(st.get("fill-opacity", "1")) * opacity
        sa = float(st.get("stroke-opacity", "1")) * opacity
        evenodd = st.get("fill-rule", "nonzero") == "evenodd"
        dash = [v * scale for v in _numbers(st.get("stroke-dasharray", ""))] if st.get(
            "stroke-dasharray", "none") != "none" else []
        cap = st.get("stroke-linecap", "butt")
        shapes = []  # (points, closed)
        if tag in ("svg", "g"):
            for child in node:
                walk(child, st)
            return
        if tag in ("title", "desc", "metadata", "defs"):
            return
        if tag == "rect":
            x, y = float(node.get("x", 0)), float(node.get("y", 0))
            w, h = float(node.get("width")), float(node.get("height"))
            shapes.append(([tx(x, y), tx(x + w, y), tx(x + w, y + h), tx(x, y + h)], True))
        elif tag == "line":
            shapes.append(([tx(float(node.get("x1", 0)), float(node.get("y1", 0))),
                            tx(float(node.get("x2", 0)), float(node.get("y2", 0)))], False))
            fill = None
        elif tag in ("polyline", "polygon"):
            v = _numbers(node.get("points"))
            pts = [tx(v[i], v[i + 1]) for i in range(0, len(v) - 1, 2)]
            shapes.append((pts, tag == "polygon"))
            if tag == "polyline" and "fill" not in node.attrib:
                fill = fill  # SVG fills polylines too; the figures always say fill="none"
        elif tag == "circle":
            cx, cy, r = float(node.get("cx", 0)), float(node.get("cy", 0)), float(node.get("r"))
            c = tx(cx, cy)
            shapes.append((_circle_points(c[0], c[1], r * scale, 1.0), True))
        elif tag == "path":
            rings, flags = _path_rings(node.get("d", ""))
            for ring, closed in zip(rings, flags):
                shapes.append(([tx(x, y) for x, y in ring], closed))
        elif tag == "text":
            content = "".join(node.itertext())
            size = float(st.get("font-size", "16")) * scale
            x, y = tx(float(node.get("x", 0)), float(node.get("y", 0)))
            colour = parse_colour(st.get("fill", "#000000"))
            if colour is not None:
                canvas.text(x, y, content, size, colour, st.get("text-anchor", "start"))
            return
        else:
            raise ValueError(svg_path + ": element <%s> is not supported" % tag)
        if fill is not None:
            rings = [p for p, closed in shapes if len(p) >= 3]
            canvas.fill(rings, fill, fa, evenodd)
        if stroke is not None and sw > 0:
            rings = []
            for pts, closed in shapes:
                for piece in _dash(list(pts), dash, closed) if dash else [list(pts)]:
                    rings += _stroke_rings(piece, sw, cap, closed and not dash, 1.0)
            canvas.fill(rings, stroke, sa)

    walk(root, {})
    canvas.image.save(png_path)
    return width, height
