#!/usr/bin/env python3
"""Writes the hostile PNGs of this folder (docs/reliability.md §3, limits): small files whose
headers or data claim far more memory than they carry. Run from this folder; the outputs are
committed, so the tests need no Python."""
import struct
import zlib


def chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(width: int, height: int, idat: bytes, bit_depth: int = 8, colour: int = 6, interlace: int = 0) -> bytes:
    header = struct.pack(">IIBBBBB", width, height, bit_depth, colour, 0, 0, interlace)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", idat) + chunk(b"IEND", b"")


def rows(width: int, height: int, bytes_per_pixel: int = 4) -> bytes:
    return b"".join(b"\x00" + bytes([(x * 7 + y) % 256 for x in range(width * bytes_per_pixel)]) for y in range(height))


files = {
    # A 16x16 header whose IDAT inflates to 64 MiB of zeros (about 64 KB on disk).
    "bomb_16x16_inflates_64mib.png": png(16, 16, zlib.compress(b"\x00" * (64 << 20), 9)),
    # A valid 4x4 image whose header claims 20000x20000 (1.6 GB decoded).
    "claims_20000x20000.png": png(20000, 20000, zlib.compress(rows(4, 4))),
    # Within the side limit, 128 MiB decoded (exactly the limit), with a few bytes of data.
    "claims_8192x4096_tiny.png": png(8192, 4096, zlib.compress(b"\x00" * 4096, 9)),
    # 16-bit RGBA, interlaced, whose IDAT stops half-way.
    "truncated_idat_16bit_interlaced.png": png(64, 64, zlib.compress(rows(64, 64, 8), 9)[:700], 16, 6, 1),
}
for name, data in files.items():
    with open(name, "wb") as out:
        out.write(data)
    print(f"{len(data):8d} bytes  {name}")
