#!/usr/bin/env python3
"""Writes the importer seeds of this folder (atlas/, grid_sheet/, ora/): small, valid inputs of
each format, so the fuzzers start from files the importers accept. Run from this folder; the
outputs are committed. The PNGs are drawn here (a disc per view), no outside art."""
import json
import struct
import zipfile
import zlib

VIEWS = ["front", "front_right", "right", "rear_right", "rear", "rear_left", "left", "front_left"]


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width, height, pixel):
    raw = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(width)) for y in range(height))
    header = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def disc(size, shade):
    r = size / 2 - 0.5
    return lambda x, y: (shade, 255 - shade, 90, 255) if (x - r) ** 2 + (y - r) ** 2 <= r * r else (0, 0, 0, 0)


# A grid sheet of one part: 8 rows (views) of 2 square 8 px cells (frames 0 and 1).
cell = 8
sheet = lambda x, y: disc(cell, 30 * (y // cell))(x % cell, y % cell)
for columns in (0, 2):
    with open(f"grid_sheet/mouth_8x2_columns{columns}.bin", "wb") as out:
        out.write(bytes([columns]) + png(2 * cell, 8 * cell, sheet))

# JSON atlases (sheet 256x256, as fuzz_atlas.cpp supplies it): one frame per view of a 64x64
# canvas, trimmed to 12x10 at (20, 30), the odd views rotated, plus a joint mask; both layouts.
frames = []
for i, view in enumerate(VIEWS + ["front.joint-front_right"]):
    rotated = i % 2 == 1
    frames.append({"filename": f"mouth/{view}.png",
                   "frame": {"x": 14 * i, "y": 0, "w": 12, "h": 10},
                   "rotated": rotated, "trimmed": True,
                   "spriteSourceSize": {"x": 20, "y": 30, "w": 12, "h": 10},
                   "sourceSize": {"w": 64, "h": 64}})
meta = {"image": "sheet.png", "size": {"w": 256, "h": 256}}
with open("atlas/mouth_array.json", "w") as out:
    json.dump({"frames": frames, "meta": meta}, out, indent=1)
with open("atlas/mouth_object.json", "w") as out:
    json.dump({"frames": {f.pop("filename"): f for f in [dict(f) for f in frames]}, "meta": meta}, out, indent=1)

# OpenRaster: a group "mouth" with a layer per view (stored at its bounds, x/y offsets) and a
# joint mask; once stored, once deflated as Krita writes it.
layers, files = "", {}
for i, view in enumerate(VIEWS):
    files[f"data/{view}.png"] = png(10, 8, disc(8, 25 * i))
    layers += f'<layer name="{view}" src="data/{view}.png" x="{20 + i}" y="30"/>'
files["data/mask.png"] = png(10, 8, lambda x, y: (255, 255, 255, 255 if x < 5 else 0))
layers += '<layer name="front.joint-front_right" src="data/mask.png" x="20" y="30"/>'
stack = f'<?xml version="1.0"?><image w="64" h="64"><stack><stack name="mouth">{layers}</stack></stack></image>'
for name, method in (("stored", zipfile.ZIP_STORED), ("deflated", zipfile.ZIP_DEFLATED)):
    with zipfile.ZipFile(f"ora/mouth_{name}.ora", "w") as ora:
        ora.writestr(zipfile.ZipInfo("mimetype"), "image/openraster", compress_type=zipfile.ZIP_STORED)
        ora.writestr(zipfile.ZipInfo("stack.xml"), stack, compress_type=method)
        for path, data in files.items():
            ora.writestr(zipfile.ZipInfo(path), data, compress_type=method)
