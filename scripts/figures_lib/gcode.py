# SPDX-License-Identifier: GPL-3.0-or-later
"""Reads the beads of a hatch3d G-code file's layers back, in the mesh's frame, for the line
drawings (figure 4). A bead is a G1 move with X/Y motion that pushes filament; its
cross-section is the filament's area times dE over the length, and its width is eq. 5 inverted
(A = pi (h/2)^2 + h (w - h) for w >= h, A = pi (w/2)^2 below) with h the layer's Z step.
The machine transform is undone from the file's ;SETTING lines: the model's (0, 0) sits at the
bed's centre plus object_x/y (or at the origin when machine_origin_at_center), and with
apply_nozzle_offsets a tool's coordinates are shifted back by its nozzle offset.
"""

import math
import re

_WORD = re.compile(r"([A-Z])([-+]?[0-9]*\.?[0-9]+)")


def bead_width(area, height):
    if area >= math.pi * height * height / 4:
        return (area - math.pi * height * height / 4) / height + height
    return 2 * math.sqrt(max(0.0, area) / math.pi)


def read_layers(path):
    """{"settings": {...}, "layers": [{"index", "z", "height", "beads": [...]}]} where a bead is
    a dict with x0 y0 x1 y1 (model mm), width, tool, type (the ;TYPE: comment)."""
    settings = {}
    lines = open(path, encoding="utf-8", errors="replace").read().split("\n")
    for line in lines:
        if line.startswith(";SETTING "):
            key, _, value = line[9:].partition(" = ")
            settings[key.strip()] = value.strip()

    def number(key, default=0.0):
        try:
            return float(settings.get(key, default))
        except ValueError:
            return default

    centre = settings.get("machine_origin_at_center", "false") == "true"
    origin = (number("object_x") + (0 if centre else number("machine_width") / 2),
              number("object_y") + (0 if centre else number("machine_depth") / 2))
    shift = settings.get("apply_nozzle_offsets", "true") == "true"
    layers = []
    x = y = z = e = 0.0
    relative_e = False
    tool, kind = 0, ""
    layer = None
    last_z = 0.0
    for raw in lines:
        line = raw.strip()
        if line.startswith(";LAYER:"):
            layer = {"index": int(line[7:]), "z": None, "height": None, "beads": []}
            layers.append(layer)
            continue
        if line.startswith(";TYPE:"):
            kind = line[6:]
            continue
        code = line.split(";", 1)[0].strip()
        if not code:
            continue
        if code.startswith("T") and code[1:].isdigit():
            tool = int(code[1:])
            continue
        if code.startswith("M83"):
            relative_e = True
            continue
        if code.startswith("M82"):
            relative_e = False
            continue
        words = dict((k, float(v)) for k, v in _WORD.findall(code[code.find(" "):] if " " in code else ""))
        head = code.split()[0]
        if head == "G92":
            if "E" in words:
                e = words["E"]
            continue
        if head not in ("G0", "G1"):
            continue
        nx, ny, nz = words.get("X", x), words.get("Y", y), words.get("Z", z)
        de = 0.0
        if "E" in words:
            de = words["E"] if relative_e else words["E"] - e
            e = e + words["E"] if relative_e else words["E"]
        if nz != z:
            last_z, z = z, nz
            if layer is not None and layer["z"] is None:
                layer["z"] = z
                layer["height"] = z - last_z if z > last_z else z
        length = math.hypot(nx - x, ny - y)
        if head == "G1" and de > 0 and length > 0 and layer is not None:
            d = number("extruder%d.filament_diameter" % tool, 1.75)
            area = math.pi * d * d / 4 * de / length
            h = layer["height"] or number("layer_height", 0.1)
            ox = number("extruder%d.offset_x" % tool) if shift else 0.0
            oy = number("extruder%d.offset_y" % tool) if shift else 0.0
            layer["beads"].append({
                "x0": x - origin[0] + ox, "y0": y - origin[1] + oy,
                "x1": nx - origin[0] + ox, "y1": ny - origin[1] + oy,
                "width": bead_width(area, h), "tool": tool, "type": kind,
            })
        x, y = nx, ny
    return {"settings": settings, "layers": layers}
