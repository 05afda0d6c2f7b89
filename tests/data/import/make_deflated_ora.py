#!/usr/bin/env python3
"""Writes deflated.ora: an OpenRaster file laid out as Krita writes one (mimetype stored first,
the rest deflated), for the importer's test of the deflate path. Run from this folder; the
output is committed, so tests need no Python."""
import struct, zipfile, zlib

def png(width, height, pixel):
    rows = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width)) for y in range(height))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))

def box(x0, y0, x1, y1, colour):
    return lambda x, y: colour + (255,) if x0 <= x < x1 and y0 <= y < y1 else (0, 0, 0, 0)

layers = {
    "data/body_front.png": png(10, 12, box(2, 2, 8, 12, (200, 40, 40))),
    "data/body_front_right.png": png(10, 12, box(3, 2, 9, 12, (200, 40, 40))),
    "data/hat_front.png": png(6, 4, box(0, 0, 6, 3, (40, 40, 200))),
}
stack = """<?xml version="1.0" encoding="UTF-8"?>
<!DOCTYPE-free comment: none -->
<image w="16" h="20" version="0.0.1">
 <stack>
  <stack name="hat" x="0" y="0">
   <layer name="front" src="data/hat_front.png" x="5" y="1" opacity="1.0" visibility="visible"/>
  </stack>
  <stack name="body">
   <layer name="front" src="data/body_front.png" x="3" y="6"/>
   <layer name="front_right" src="data/body_front_right.png" x="3" y="6" visibility="hidden"/>
  </stack>
  <layer name="sketch &amp; notes" src="data/hat_front.png" x="0" y="0"/>
 </stack>
</image>
""".replace("<!DOCTYPE-free comment: none -->", "<!-- written by make_deflated_ora.py -->")
with zipfile.ZipFile("deflated.ora", "w") as z:
    z.writestr(zipfile.ZipInfo("mimetype", (2020, 1, 1, 0, 0, 0)), "image/openraster", zipfile.ZIP_STORED)
    z.writestr(zipfile.ZipInfo("stack.xml", (2020, 1, 1, 0, 0, 0)), stack, zipfile.ZIP_DEFLATED)
    for name, data in layers.items():
        z.writestr(zipfile.ZipInfo(name, (2020, 1, 1, 0, 0, 0)), data, zipfile.ZIP_DEFLATED)
