#!/usr/bin/env python3
"""Draws assets/icon.png, the window icon: a ramp merging into a two-lane road, the ego (blue)
on the ramp, a vehicle (vermillion) in the target lane. 64x64 RGBA, 4x4 supersampled.
Plain Python (zlib, struct): no imaging library. Usage: scripts/make-icon.py [OUT.png]"""
import math
import struct
import sys
import zlib

SIZE = 64
SUB = 4  # samples per pixel and axis

GRASS = (196, 214, 178)   # the GUI's bird's-eye view
ASPHALT = (95, 95, 100)
MARK = (250, 250, 250)
BLUE = (0, 114, 178)      # palette "blue": the DMDP ego
VERMILLION = (213, 94, 0)  # palette "vermillion"
DARK = (40, 40, 40)


def rounded_square(x, y, lo=1.0, hi=63.0, r=12.0):
    cx = min(max(x, lo + r), hi - r)
    cy = min(max(y, lo + r), hi - r)
    return (x - cx) ** 2 + (y - cy) ** 2 <= r * r


def in_polygon(x, y, pts):
    inside = False
    for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            inside = not inside
    return inside


def car(cx, cy, length, width, angle_deg):
    a = math.radians(angle_deg)
    ux, uy = math.cos(a), math.sin(a)
    vx, vy = -uy, ux
    hl, hw = length / 2, width / 2
    return [(cx + sx * hl * ux + sy * hw * vx, cy + sx * hl * uy + sy * hw * vy)
            for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]


ROAD_TOP, ROAD_BOTTOM = 13.0, 37.0
RAMP = [(1.0, 47.0), (34.0, ROAD_BOTTOM), (56.0, ROAD_BOTTOM), (1.0, 61.0)]
EGO = car(18.0, 47.5, 13.0, 7.0, -21.0)
OTHER = car(50.0, 31.0, 13.0, 7.0, 0.0)
LEAD = car(20.0, 19.0, 13.0, 7.0, 0.0)


def colour_at(x, y):
    if not rounded_square(x, y):
        return None
    if in_polygon(x, y, EGO):
        return BLUE
    if in_polygon(x, y, OTHER):
        return VERMILLION
    if in_polygon(x, y, LEAD):
        return DARK
    on_road = ROAD_TOP <= y <= ROAD_BOTTOM
    if on_road:
        if abs(y - ROAD_TOP - 1.2) < 0.9 or (abs(y - ROAD_BOTTOM + 1.2) < 0.9 and x < 30.0):
            return MARK
        if abs(y - (ROAD_TOP + ROAD_BOTTOM) / 2) < 0.9 and (x % 12.0) < 7.0:
            return MARK
        return ASPHALT
    if in_polygon(x, y, RAMP):
        return ASPHALT
    return GRASS


def pixel(px, py):
    r = g = b = a = 0
    for sy in range(SUB):
        for sx in range(SUB):
            c = colour_at(px + (sx + 0.5) / SUB, py + (sy + 0.5) / SUB)
            if c is not None:
                r, g, b, a = r + c[0], g + c[1], b + c[2], a + 1
    if a == 0:
        return (0, 0, 0, 0)
    return (round(r / a), round(g / a), round(b / a), round(255 * a / (SUB * SUB)))


def png(width, height, rows):
    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))
    raw = b"".join(b"\x00" + bytes(v for p in row for v in p) for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "assets/icon.png"
    rows = [[pixel(x, y) for x in range(SIZE)] for y in range(SIZE)]
    with open(out, "wb") as f:
        f.write(png(SIZE, SIZE, rows))
    print(f"make-icon: wrote {out} ({SIZE}x{SIZE})")


if __name__ == "__main__":
    main()
