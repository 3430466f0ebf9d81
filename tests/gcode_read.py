#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Reads a G-code file with printrun's gcoder (an independent parser, GPLv3; Debian
printrun-common) and prints what the tests check, as one JSON object.

usage: gcode_read.py FILE [PRINTRUN_DIR]
PRINTRUN_DIR (or $PRINTRUN_PATH) holds the `printrun` package. Exit code 3 if it is missing.

From gcoder: bounding box of extruding moves, filament per tool, layer count. Counted here
from the same parsed lines: T commands, M104/M109, G92 E0, M82/M83, ;LAYER: comments, the
distinct Z of extruding moves in order with the tools that extruded there, E per mm of each
extruding move, NaN/inf words, the header's ;KEY:VALUE lines and ;TIME_ELAPSED values.
"""
import json
import logging
import math
import os
import re
import sys


def main():
    path = sys.argv[1]
    printrun = sys.argv[2] if len(sys.argv) > 2 else os.environ.get('PRINTRUN_PATH', '')
    if printrun:
        sys.path.insert(0, printrun)
    logging.disable(logging.WARNING)  # "memory-efficient implementation unavailable": expected
    try:
        from printrun import gcoder
    except ImportError as e:
        print(f'gcode_read.py: cannot import printrun.gcoder from {printrun!r}: {e}', file=sys.stderr)
        sys.exit(3)

    with open(path, errors='replace') as f:
        raw = f.read().splitlines()
    g = gcoder.GCode(raw)

    counts = {'T': {}, 'M104': 0, 'M109': 0, 'M104_T': 0, 'M109_T': 0, 'G92_E0': 0, 'M82': 0, 'M83': 0,
              'M106': 0, 'M107': 0, 'comment_LAYER': 0, 'comment_TYPE': 0}
    header = {}
    in_header = True
    time_elapsed = []
    nan_words = 0
    for ln in raw:
        if ln.startswith(';'):
            if in_header and ':' in ln:
                k, v = ln[1:].split(':', 1)
                header.setdefault(k, v)
            if ln.startswith(';LAYER:'):
                counts['comment_LAYER'] += 1
            elif ln.startswith(';TYPE:'):
                counts['comment_TYPE'] += 1
            elif ln.startswith(';TIME_ELAPSED:'):
                time_elapsed.append(float(ln.split(':', 1)[1]))
            continue
        s = ln.split(';', 1)[0].strip()
        if not s:
            continue
        in_header = False
        w = s.split()
        nan_words += sum(1 for x in w if re.search(r'nan|inf', x, re.I))
        c = w[0].upper()
        if re.fullmatch(r'T\d+', c):
            counts['T'][c] = counts['T'].get(c, 0) + 1
        elif c in ('M104', 'M109'):
            counts[c] += 1
            if any(x.upper().startswith('T') for x in w[1:]):
                counts[c + '_T'] += 1
        elif c == 'G92' and any(re.fullmatch(r'E0(\.0*)?', x.upper()) for x in w[1:]):
            counts['G92_E0'] += 1
        elif c in ('M82', 'M83', 'M106', 'M107'):
            counts[c] += 1

    # Per extruding XY move, from gcoder's parsed lines: E moved and distance travelled.
    last_e = {}
    px = py = None
    z_runs = []  # [z, [tools]] for each run of extrusions at one height
    e_per_mm = {}
    xy_mm = {}
    for line in g.lines:
        if not line.command:
            continue
        tool = line.current_tool or 0
        if line.command == 'G92' and line.e is not None:
            last_e[tool] = line.e
        if not line.is_move:
            continue
        de = None
        if line.e is not None:
            de = line.e if line.relative_e else line.e - last_e.get(tool, 0.0)
            last_e[tool] = line.e if not line.relative_e else last_e.get(tool, 0.0)
        moved_xy = (line.x is not None or line.y is not None) and px is not None
        if de is not None and de > 0 and moved_xy:
            d = math.hypot(line.current_x - px, line.current_y - py)
            if d > 0:
                r = e_per_mm.setdefault(str(tool), [math.inf, -math.inf])
                r[0], r[1] = min(r[0], de / d), max(r[1], de / d)
                xy_mm[str(tool)] = xy_mm.get(str(tool), 0.0) + d
            if not z_runs or z_runs[-1][0] != line.current_z:
                z_runs.append([line.current_z, []])
            if tool not in z_runs[-1][1]:
                z_runs[-1][1].append(tool)
        px, py = line.current_x, line.current_y

    res = {
        'file': path, 'lines': len(raw),
        'bbox_x': [g.xmin, g.xmax], 'bbox_y': [g.ymin, g.ymax],
        'filament_mm': g.filament_length, 'filament_mm_per_tool': list(g.filament_length_multi),
        'layers': g.layers_count,
        'extrusion_z': [r[0] for r in z_runs], 'extrusion_tools': [r[1] for r in z_runs],
        'e_per_mm': e_per_mm, 'extruded_xy_mm': xy_mm,
        'nan_words': nan_words, 'header': header, 'time_elapsed': time_elapsed,
        'counts': counts,
    }
    print(json.dumps(res))


if __name__ == '__main__':
    main()
