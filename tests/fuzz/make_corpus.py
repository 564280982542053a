#!/usr/bin/env python3
"""Writes the seed corpus of the fuzz targets (tests/fuzz/corpus/<target>/): small valid
files of each format and a few truncated or malformed ones. Standard library only.
image/tiny.{jpg,tiff,webp,exr,hdr,ras} are not made here: cv::imwrite wrote them once from an
8x8 gradient (JPEG quality 50; EXR and HDR as floats)."""
import json
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def write(target, name, data):
    folder = os.path.join(HERE, "corpus", target)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


# --- safetensors: 8-byte little-endian header length, JSON header, data -----------------
DTYPE = {"F64": ("<d", 8), "F32": ("<f", 4), "F16": ("<e", 2), "I64": ("<q", 8),
         "I32": ("<i", 4), "U8": ("<B", 1)}


def safetensors(tensors, metadata=None):
    """tensors: (name, dtype, shape, values) in file order; BF16 values are raw uint16."""
    header, data = {}, b""
    for name, dtype, shape, values in tensors:
        fmt = "<H" if dtype == "BF16" else DTYPE[dtype][0]
        raw = b"".join(struct.pack(fmt, v) for v in values)
        header[name] = {"dtype": dtype, "shape": shape,
                        "data_offsets": [len(data), len(data) + len(raw)]}
        data += raw
    if metadata:
        header["__metadata__"] = metadata
    text = json.dumps(header, separators=(",", ":")).encode()
    return struct.pack("<Q", len(text)) + text + data


def safetensors_seeds():
    meta = {"format": "pt", "model": "banet-2d", "max_disp": "192", "num_disp": "48"}
    write("safetensors", "f32.safetensors",
          safetensors([("w", "F32", [2, 3], [0.5, -1, 2, 3, 4, 1e-3])], meta))
    write("safetensors", "dtypes.safetensors", safetensors([
        ("a", "F16", [2], [1.0, -2.5]), ("b", "BF16", [2], [0x3f80, 0xc000]),
        ("c", "F64", [1], [3.25]), ("d", "I32", [1, 1], [7]), ("e", "U8", [3], [1, 2, 3]),
        ("module.x.num_batches_tracked", "I64", [], [10]), ("z", "F32", [0], [])]))
    # Real BANet-2D keys: a BatchNorm of the right shape, one mis-shaped and one NaN, the
    # authors' `module.` prefix and block3 stages numbered 0/1.
    bn = "fnet.bn1."
    write("safetensors", "banet_keys.safetensors", safetensors(
        [(bn + p, "F32", [32], [1.0] * 32) for p in ("weight", "bias", "running_mean")] +
        [(bn + "running_var", "F32", [32], [float("nan")] + [1.0] * 31),
         ("module.fnet.conv_stem.weight", "F16", [2, 3], [0.0] * 6),
         ("fnet.block3.0.0.conv_pw.weight", "F16", [1], [1.0])], meta))
    write("safetensors", "duplicate_keys.safetensors", safetensors(
        [("fnet.x.weight", "F32", [1], [1.0]), ("module.fnet.x.weight", "F32", [1], [2.0])]))
    good = safetensors([("w", "F32", [2], [1.0, 2.0])])
    write("safetensors", "truncated_data.safetensors", good[:-3])
    write("safetensors", "truncated_header.safetensors", good[:12])
    write("safetensors", "short.safetensors", b"\x10\x00\x00")
    write("safetensors", "empty_header.safetensors", struct.pack("<Q", 2) + b"{}")
    write("safetensors", "huge_length.safetensors", struct.pack("<Q", 1 << 62) + b"{}")
    overlap = json.dumps({"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, 4]},
                          "b": {"dtype": "F32", "shape": [1], "data_offsets": [2, 6]}})
    write("safetensors", "overlap.safetensors",
          struct.pack("<Q", len(overlap)) + overlap.encode() + bytes(8))


# --- PFM: "Pf" (grey) or "PF" (colour), size, scale (< 0: little-endian), bottom row first
def pfm(magic, width, height, scale, values):
    order = "<" if scale < 0 else ">"
    header = f"{magic}\n{width} {height}\n{scale}\n".encode()
    return header + struct.pack(f"{order}{len(values)}f", *values)


def pfm_seeds():
    grey = [0.0, 1.5, -2.0, 3.0, float("inf"), float("nan")]
    colour = [i / 4 for i in range(2 * 2 * 3)]
    write("pfm", "grey_le.pfm", pfm("Pf", 3, 2, -1.0, grey))
    write("pfm", "grey_be.pfm", pfm("Pf", 3, 2, 1.0, grey))
    write("pfm", "colour_le.pfm", pfm("PF", 2, 2, -1.0, colour))
    write("pfm", "colour_be.pfm", pfm("PF", 2, 2, 1.0, colour))
    write("pfm", "grey_1x1.pfm", pfm("Pf", 1, 1, -0.5, [7.0]))
    write("pfm", "truncated.pfm", pfm("Pf", 3, 2, -1.0, grey)[:-5])
    write("pfm", "zero_scale.pfm", pfm("Pf", 1, 1, 0.0, [1.0]))
    write("pfm", "header_only.pfm", b"Pf\n4 4\n-1.0\n")


# --- pictures OpenCV reads -------------------------------------------------------------
def png(width, height, colour_type, depth, rows, palette=None):
    def chunk(kind, body):
        return (struct.pack(">I", len(body)) + kind + body +
                struct.pack(">I", zlib.crc32(kind + body)))
    ihdr = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    raw = b"".join(b"\x00" + r for r in rows)  # filter type 0 per row
    plte = chunk(b"PLTE", palette) if palette else b""
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + plte +
            chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def bmp(width, height, pixels):
    """24-bit BMP; pixels: bottom row first, BGR triples; rows padded to 4 bytes."""
    row = width * 3
    pad = (4 - row % 4) % 4
    body = b"".join(pixels[y * row:(y + 1) * row] + bytes(pad) for y in range(height))
    info = struct.pack("<IiiHHIIiiII", 40, width, height, 1, 24, 0, len(body), 2835, 2835, 0, 0)
    return b"BM" + struct.pack("<IHHI", 14 + 40 + len(body), 0, 0, 54) + info + body


def image_seeds():
    rgb = bytes(range(0, 2 * 3 * 2 * 10, 10))
    write("image", "rgb.png", png(2, 2, 2, 8, [rgb[:6], rgb[6:]]))
    write("image", "grey.png", png(3, 1, 0, 8, [b"\x00\x80\xff"]))
    write("image", "rgb16.png", png(1, 2, 2, 16, [bytes(range(6)), bytes(range(6, 12))]))
    write("image", "palette.png", png(2, 1, 3, 8, [b"\x00\x01"], b"\xff\x00\x00\x00\x00\xff"))
    write("image", "truncated.png", png(2, 2, 2, 8, [rgb[:6], rgb[6:]])[:40])
    write("image", "rgb.ppm", b"P6\n2 2\n255\n" + rgb)
    write("image", "grey16.pgm", b"P5\n2 1\n65535\n\x01\x00\xff\xff")
    write("image", "ascii.pgm", b"P2\n2 2\n15\n0 5\n10 15\n")
    write("image", "rgb.bmp", bmp(2, 2, rgb))
    write("image", "grey.pfm", pfm("Pf", 2, 1, -1.0, [0.25, 0.75]))


# --- kernel cache: magic, u32 key length, key, u64 size, binary, u64 FNV-1a 64 ---------------
def fnv1a64(data):
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return h


def cache_file(key, binary, checksum=None):
    checksum = fnv1a64(binary) if checksum is None else checksum
    return (b"BANETCL1" + struct.pack("<I", len(key)) + key + struct.pack("<Q", len(binary)) +
            binary + struct.pack("<Q", checksum))


def cache_seeds():
    key = b"banet 0.0.0\nplatform Fuzz | OpenCL 3.0\ndevice d | v | OpenCL 3.0\ndriver 0"
    good = cache_file(key, bytes([1, 2, 3, 250, 0, 7]))
    write("binary_cache", "valid.clbin", good)
    write("binary_cache", "valid_big.clbin", cache_file(b"k", bytes(range(256)) * 4))
    write("binary_cache", "bad_checksum.clbin", cache_file(key, b"\x01\x02", checksum=5))
    write("binary_cache", "truncated_binary.clbin", good[:-9])
    write("binary_cache", "truncated_key.clbin", good[:20])
    write("binary_cache", "magic_only.clbin", b"BANETCL1")
    write("binary_cache", "empty_binary.clbin", cache_file(key, b""))
    write("binary_cache", "huge_key.clbin", b"BANETCL1" + struct.pack("<I", 0xFFFFFFFF) + key)


if __name__ == "__main__":
    safetensors_seeds()
    pfm_seeds()
    image_seeds()
    cache_seeds()
