# SPDX-License-Identifier: GPL-3.0-or-later
"""8-bit RGB pictures in plain Python: PNG read and write (zlib and struct only), panels side
by side, rectangles and bitmap text. Deterministic: PNGs carry no time or text chunks, and the
same pixels always compress to the same bytes (zlib level 9, filter 0 on every row).
"""

import struct
import zlib

from . import font

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


class Image:
    """width x height RGB, 3 bytes per pixel, rows from the top."""

    def __init__(self, width, height, colour=(255, 255, 255)):
        self.width, self.height = int(width), int(height)
        self.pixels = bytearray(bytes(colour) * (self.width * self.height))

    # ---- pixels
    def get(self, x, y):
        i = 3 * (y * self.width + x)
        return tuple(self.pixels[i:i + 3])

    def fill_rect(self, x0, y0, x1, y1, colour):
        """Fills columns x0..x1-1 of rows y0..y1-1 (clipped)."""
        x0, x1 = max(0, int(x0)), min(self.width, int(x1))
        y0, y1 = max(0, int(y0)), min(self.height, int(y1))
        if x0 >= x1 or y0 >= y1:
            return
        run = bytes(colour) * (x1 - x0)
        for y in range(y0, y1):
            i = 3 * (y * self.width + x0)
            self.pixels[i:i + len(run)] = run

    def frame_rect(self, x0, y0, x1, y1, colour, thickness=1):
        t = thickness
        self.fill_rect(x0, y0, x1, y0 + t, colour)
        self.fill_rect(x0, y1 - t, x1, y1, colour)
        self.fill_rect(x0, y0, x0 + t, y1, colour)
        self.fill_rect(x1 - t, y0, x1, y1, colour)

    def blit(self, other, x, y):
        """Copies `other` with its top-left corner at (x, y) (clipped)."""
        for row in range(other.height):
            ty = y + row
            if ty < 0 or ty >= self.height:
                continue
            sx0 = max(0, -x)
            sx1 = min(other.width, self.width - x)
            if sx0 >= sx1:
                continue
            si = 3 * (row * other.width + sx0)
            di = 3 * (ty * self.width + x + sx0)
            self.pixels[di:di + 3 * (sx1 - sx0)] = other.pixels[si:si + 3 * (sx1 - sx0)]

    def blend_pixel(self, x, y, colour, alpha):
        if alpha <= 0 or x < 0 or y < 0 or x >= self.width or y >= self.height:
            return
        i = 3 * (y * self.width + x)
        p = self.pixels
        if alpha >= 1:
            p[i], p[i + 1], p[i + 2] = colour
            return
        for k in range(3):
            p[i + k] = int(p[i + k] + (colour[k] - p[i + k]) * alpha + 0.5)

    def text(self, x, y, text, scale=2, colour=(0, 0, 0), anchor="start"):
        """Bitmap text whose cap line is at row y; anchor start/middle/end at column x."""
        scale = max(1, int(scale))
        w = font.text_width(text, scale)
        if anchor == "middle":
            x -= w // 2
        elif anchor == "end":
            x -= w
        for k, ch in enumerate(text):
            g = font.glyph(ch)
            gx = x + k * font.CELL_W * scale
            for r, row in enumerate(g):
                for c, on in enumerate(row):
                    if on:
                        self.fill_rect(gx + c * scale, y + r * scale, gx + (c + 1) * scale, y + (r + 1) * scale, colour)
        return w

    def scaled(self, factor):
        """Nearest-neighbour enlargement by an integer factor (for tiny quick-mode panels)."""
        f = int(factor)
        if f <= 1:
            return self
        out = Image(self.width * f, self.height * f)
        for y in range(self.height):
            row = self.pixels[3 * y * self.width:3 * (y + 1) * self.width]
            wide = bytearray()
            for x in range(self.width):
                wide += row[3 * x:3 * x + 3] * f
            for k in range(f):
                i = 3 * ((y * f + k) * out.width)
                out.pixels[i:i + len(wide)] = wide
        return out

    # ---- files
    def png_bytes(self):
        raw = bytearray()
        stride = 3 * self.width
        for y in range(self.height):
            raw.append(0)
            raw += self.pixels[y * stride:(y + 1) * stride]
        ihdr = struct.pack(">IIBBBBB", self.width, self.height, 8, 2, 0, 0, 0)
        return (PNG_SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(bytes(raw), 9))
                + _chunk(b"IEND", b""))

    def save(self, path):
        write_bytes(path, self.png_bytes())


def write_bytes(path, data):
    """Writes through a temporary renamed over `path`."""
    import os
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def _chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def write_grey_png(path, width, height, rows):
    """An 8-bit grey PNG from `height` rows of `width` bytes (for generated textures)."""
    raw = b"".join(b"\x00" + bytes(r) for r in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    write_bytes(path, PNG_SIGNATURE + _chunk(b"IHDR", ihdr) + _chunk(b"IDAT", zlib.compress(raw, 9))
                + _chunk(b"IEND", b""))


def png_size(path):
    """(width, height) from the IHDR of a PNG, or None if the file is no PNG."""
    with open(path, "rb") as f:
        head = f.read(33)
    if len(head) < 33 or head[:8] != PNG_SIGNATURE or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def _paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def read_png(path, background=(255, 255, 255)):
    """Decodes a non-interlaced PNG of 8-bit grey, grey+alpha, RGB, RGBA or palette pixels (and
    16-bit ones, keeping the high byte) into an Image; alpha is composited over `background`."""
    data = open(path, "rb").read()
    if data[:8] != PNG_SIGNATURE:
        raise ValueError(path + ": not a PNG")
    pos, idat, palette, trns = 8, [], None, None
    width = height = depth = ctype = interlace = None
    while pos + 8 <= len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            palette = body
        elif kind == b"tRNS":
            trns = body
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if width is None or interlace:
        raise ValueError(path + ": unsupported PNG (missing IHDR or interlaced)")
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[ctype]
    if depth not in (8, 16) or (ctype == 3 and depth != 8):
        raise ValueError(path + ": unsupported PNG bit depth %d" % depth)
    bpp = channels * depth // 8
    stride = width * bpp
    raw = zlib.decompress(b"".join(idat))
    out = Image(width, height, background)
    prev = bytearray(stride)
    bg = background
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        if f == 1:
            for i in range(bpp, stride):
                line[i] = (line[i] + line[i - bpp]) & 255
        elif f == 2:
            line = bytearray((a + b) & 255 for a, b in zip(line, prev))
        elif f == 3:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + ((left + prev[i]) >> 1)) & 255
        elif f == 4:
            for i in range(stride):
                left = line[i - bpp] if i >= bpp else 0
                upleft = prev[i - bpp] if i >= bpp else 0
                line[i] = (line[i] + _paeth(left, prev[i], upleft)) & 255
        prev = line
        px = line if depth == 8 else line[0::2]
        row = bytearray(3 * width)
        if ctype == 2:
            row[:] = px
        elif ctype == 0:
            for x in range(width):
                row[3 * x:3 * x + 3] = bytes((px[x],)) * 3
        elif ctype == 3:
            for x in range(width):
                k = px[x]
                rgb = palette[3 * k:3 * k + 3]
                a = trns[k] if trns is not None and k < len(trns) else 255
                row[3 * x:3 * x + 3] = bytes(int(bg[c] + (rgb[c] - bg[c]) * a / 255 + 0.5) for c in range(3))
        else:
            n = channels
            for x in range(width):
                a = px[n * x + n - 1]
                if n == 2:
                    rgb = (px[n * x],) * 3
                else:
                    rgb = px[n * x:n * x + 3]
                row[3 * x:3 * x + 3] = bytes(int(bg[c] + (rgb[c] - bg[c]) * a / 255 + 0.5) for c in range(3))
        i = 3 * y * width
        out.pixels[i:i + 3 * width] = row
    return out


def side_by_side(panels, title=None, gap=16, margin=16, label_scale=2, background=(255, 255, 255)):
    """Panels (label, Image) in one row, tops aligned, each label above its panel, an optional
    title above all: a figure like the paper's (a) (b) (c)."""
    lh = font.text_height(label_scale)
    th = font.text_height(label_scale + 1) + 8 if title else 0
    columns = [max(p.width, font.text_width(lbl, label_scale)) for lbl, p in panels]
    width = 2 * margin + sum(columns) + gap * (len(panels) - 1)
    if title:
        width = max(width, 2 * margin + font.text_width(title, label_scale + 1))
    height = 2 * margin + th + lh + 6 + max(p.height for _, p in panels)
    out = Image(width, height, background)
    if title:
        out.text(margin, margin, title, label_scale + 1)
    x = margin
    for (lbl, p), column in zip(panels, columns):
        out.text(x, margin + th, lbl, label_scale)
        out.blit(p, x + (column - p.width) // 2, margin + th + lh + 6)
        x += column + gap
    return out
