#!/usr/bin/env python3
"""Draws data/textures/tree.png, the billboard example's RGBA tree (64x128, 8-bit sRGB, straight
alpha 0 or 255): a brown trunk and a fir crown of three stacked triangles with a few transparent
gaps. Standard library only (PNG = signature + IHDR + zlib IDAT + IEND, RFC 2083)."""
import struct
import sys
import zlib

W, H = 64, 128


def pixel(x, y):
    """RGBA of pixel (x, y), y = 0 at the top of the image."""
    cx = x + 0.5 - W / 2
    yb = H - 1 - y  # rows from the bottom
    if abs(cx) < 4 and yb < 30:
        return (110, 70, 35, 255)  # trunk
    # three tiers: (bottom row, top row, half width at the bottom)
    for lo, hi, half in ((22, 74, 30), (56, 102, 24), (86, 126, 17)):
        if lo <= yb < hi:
            w = half * (hi - yb) / (hi - lo)
            if abs(cx) < w:
                # gaps: a few holes in the crown show the shadow's cut-outs
                if (yb // 7) % 3 == 1 and (int(cx + 64) // 5 + yb // 7) % 4 == 0 and abs(cx) < w - 3:
                    continue
                shade = 0.75 + 0.25 * ((yb - lo) / (hi - lo))
                return (int(40 * shade), int(140 * shade), int(50 * shade), 255)
    return (0, 0, 0, 0)


def chunk(tag, data):
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)


rows = b"".join(b"\0" + bytes(c for x in range(W) for c in pixel(x, y)) for y in range(H))
png = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 6, 0, 0, 0)) +
       chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))
open(sys.argv[1] if len(sys.argv) > 1 else "data/textures/tree.png", "wb").write(png)
