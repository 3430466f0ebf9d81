#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Reads a G-code file with printrun's gcoder and follows each tool's heater as the file's
firmware flavour sets it, printing what the flavour tests check, as one JSON object.

usage: gcode_tools.py FILE FLAVOUR PRINTRUN_DIR
FLAVOUR: marlin | griffin | klipper | reprapfirmware.
 marlin, griffin, klipper: M104/M109 [T<n>] S<t> set tool n's (else the active tool's) target.
 reprapfirmware: M568 P<n> [S<active>] [R<standby>] [A<0 off|1 standby|2 active>]; T<n> makes n
   active and the tool before it standby; a tool's target is its active, standby or no
   temperature by its state. M104/M109 are not this flavour's and are counted as foreign.
Out: the lowest target of each tool while it extrudes, what the old tool is set to at each change
(before the new one extrudes), the T commands, the command words seen, and unfilled braces.
"""
import json
import logging
import math
import re
import sys


def words(raw):
    s = raw.split(';', 1)[0].strip()
    return s.split() if s else []


def param(ws, letter):
    for w in ws[1:]:
        if w[0].upper() == letter:
            try:
                return float(w[1:])
            except ValueError:
                return None
    return None


def main():
    path, flavour, printrun = sys.argv[1], sys.argv[2], sys.argv[3]
    sys.path.insert(0, printrun)
    logging.disable(logging.WARNING)
    from printrun import gcoder
    with open(path, errors='replace') as f:
        raw = f.read().splitlines()
    g = gcoder.GCode(raw)

    target, active, standby, state = {}, {}, {}, {}
    tool = 0
    lowest = {}
    at_change = []  # [old tool, the target it is set to at the change, before the new tool extrudes]
    pending_old = None
    t_commands = 0
    seen = {}
    braces = sum(1 for ln in raw if '{' in ln.split(';', 1)[0] or '}' in ln.split(';', 1)[0])
    last_e = {}

    def current(t):
        if flavour == 'reprapfirmware':
            return {2: active.get(t, 0.0), 1: standby.get(t, 0.0)}.get(state.get(t, 0), 0.0)
        return target.get(t, 0.0)

    # gcoder's lines follow the file's order: commands and moves alike.
    for line in g.lines:
        ws = words(line.raw)
        if not ws:
            continue
        c = ws[0].upper()
        seen[c] = seen.get(c, 0) + 1
        if re.fullmatch(r'T\d+', c):
            t_commands += 1
            new = int(c[1:])
            if flavour == 'reprapfirmware':
                if new != tool and state.get(tool, 0) == 2:
                    state[tool] = 1
                state[new] = 2
            if new != tool:
                pending_old = tool
                if flavour == 'reprapfirmware':  # the firmware puts the old tool to standby
                    at_change.append([tool, current(tool)])
                    pending_old = None
            tool = new
            continue
        if c in ('M104', 'M109') and flavour != 'reprapfirmware':
            t = param(ws, 'T')
            s = param(ws, 'S')
            if s is not None:
                which = int(t) if t is not None else tool
                target[which] = s
                if pending_old is not None and which == pending_old:
                    at_change.append([pending_old, s])
                    pending_old = None
            continue
        if c == 'M568' and flavour == 'reprapfirmware':
            p = param(ws, 'P')
            t = int(p) if p is not None else tool
            if param(ws, 'S') is not None:
                active[t] = param(ws, 'S')
            if param(ws, 'R') is not None:
                standby[t] = param(ws, 'R')
            a = param(ws, 'A')
            if a is not None:
                state[t] = int(a)
            continue
        if not line.is_move:
            if line.command == 'G92' and line.e is not None:
                last_e[tool] = line.e
            continue
        de = None
        if line.e is not None:
            de = line.e if line.relative_e else line.e - last_e.get(tool, 0.0)
            if not line.relative_e:
                last_e[tool] = line.e
        if de is not None and de > 0 and (line.x is not None or line.y is not None):
            lowest[tool] = min(lowest.get(tool, math.inf), current(tool))
            if pending_old is not None:  # the old tool was left as it was
                at_change.append([pending_old, current(pending_old)])
                pending_old = None

    print(json.dumps({'lowest_target_extruding': {str(k): v for k, v in lowest.items()},
                      'old_tool_target_at_change': at_change, 't_commands': t_commands,
                      'commands': seen, 'unfilled_braces': braces,
                      'bbox': [g.xmin, g.xmax, g.ymin, g.ymax, g.zmin, g.zmax]}))


if __name__ == '__main__':
    main()
