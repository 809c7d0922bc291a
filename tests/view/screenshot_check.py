"""Checks that a screenshot of view.html shows the model, not a blank page.

Usage: python3 screenshot_check.py SHOT.png BAR_HEIGHT_PX

Decodes the PNG with the standard library only (8-bit RGB/RGBA, not interlaced), looks
at the canvas (everything above the player's control bar) and counts the pixels that
differ from the canvas's clear colour, and among them the wing-coloured ones (blue well
above red). Fails unless both are present: an empty canvas, an error message or a body
without wings all fail.
"""

import struct
import sys
import zlib

CLEAR = (244, 245, 247)


def decode_png(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise SystemExit(f"{path}: not a PNG")
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise SystemExit(f"{path}: unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        prev = line
    return width, height, channels, rows


def main():
    path, bar = sys.argv[1], int(sys.argv[2])
    width, height, channels, rows = decode_png(path)
    canvas_rows = rows[: max(0, height - bar)]
    total = drawn = wing = 0
    for line in canvas_rows:
        for x in range(width):
            r, g, b = line[x * channels : x * channels + 3]
            total += 1
            if max(abs(r - CLEAR[0]), abs(g - CLEAR[1]), abs(b - CLEAR[2])) > 12:
                drawn += 1
                if b > r + 40:
                    wing += 1
    print(f"{path}: {width}x{height}, canvas {total} pixels, {drawn} drawn ({100 * drawn / max(1, total):.1f}%), "
          f"{wing} wing-coloured ({100 * wing / max(1, total):.1f}%)")
    if total == 0 or drawn < 0.02 * total or wing < 0.01 * total:
        print("error: the viewer's frame is blank or shows no wing", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
