#!/usr/bin/python3
"""Writes the tiny map fixtures of tests/test_maps.cpp (made by us for pathdeform, not upstream).

Plain Python (zlib, struct), no imaging library. Run from anywhere; it writes next to itself.
The fixtures are committed; rerun only to change them.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
BAD = os.path.join(HERE, "bad")

# The 4 x 3 test pattern, image row 0 at the top (see test_maps.cpp for the expected cells).
TINY = [
    [0, 255, 204, 128],
    [89, 90, 205, 206],
    [255, 255, 0, 100],
]
# Raw-mode values, 8 x 1.
RAW = [[0, 19, 20, 64, 65, 100, 101, 255]]


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def pgm_p5(rows, maxval=255, comment=b"# made by us for pathdeform tests\n"):
    h, w = len(rows), len(rows[0])
    head = b"P5\n" + comment + b"%d %d\n%d\n" % (w, h, maxval)
    if maxval < 256:
        return head + bytes(v for r in rows for v in r)
    return head + b"".join(struct.pack(">H", v) for r in rows for v in r)


def chunk(kind, payload):
    return (struct.pack(">I", len(payload)) + kind + payload +
            struct.pack(">I", zlib.crc32(kind + payload) & 0xFFFFFFFF))


def text_chunk():
    return chunk(b"tEXt", b"Comment\0made by us for pathdeform tests")


def png(pixels, colour_type, depth=8, palette=None, trns=None, interlace=False):
    """pixels: rows of tuples of channel samples (or palette indices)."""
    h, w = len(pixels), len(pixels[0])
    fmt = ">H" if depth == 16 else ">B"

    def scanlines(rows):
        out = b""
        for r in rows:
            out += b"\0" + b"".join(struct.pack(fmt, s) for px in r for s in px)
        return out

    if interlace:  # Adam7: (x0, y0, dx, dy) per pass
        raw = b""
        for x0, y0, dx, dy in [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4),
                               (0, 2, 2, 4), (1, 0, 2, 2), (0, 1, 1, 2)]:
            sub = [[pixels[y][x] for x in range(x0, w, dx)] for y in range(y0, h, dy)]
            sub = [r for r in sub if r]
            raw += scanlines(sub)
    else:
        raw = scanlines(pixels)
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour_type, 0, 0, 1 if interlace else 0)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + text_chunk()
    if palette is not None:
        data += chunk(b"PLTE", b"".join(bytes(c) for c in palette))
    if trns is not None:
        data += chunk(b"tRNS", trns)
    return data + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def spread(v):
    """An RGB colour whose channel mean is v, with unequal channels."""
    d = min(v, 255 - v, 30)
    return (v + d, v, v - d)


def yaml(image, extra="", mode=None, negate="0", occ="0.65", free="0.196",
         origin="[1.0, 2.0, 0.0]", resolution="0.5"):
    text = "# made by us for pathdeform tests (tests/data/maps/make_fixtures.py)\n"
    text += "image: %s\nresolution: %s\norigin: %s\nnegate: %s\n" % (image, resolution, origin,
                                                                   negate)
    text += "occupied_thresh: %s\nfree_thresh: %s\n" % (occ, free)
    if mode:
        text += "mode: %s\n" % mode
    return (text + extra).encode()


def main():
    os.makedirs(BAD, exist_ok=True)
    # --- good images: one pattern in every encoding ----------------------------------------
    write(os.path.join(HERE, "tiny.pgm"), pgm_p5(TINY))
    p2 = b"P2\n# made by us for pathdeform tests\n4 # width\n3 # height\n255\n"
    p2 += b"\n".join(b" ".join(b"%d" % v for v in r) + b" # a row" for r in TINY) + b"\n"
    write(os.path.join(HERE, "tiny_p2.pgm"), p2)
    write(os.path.join(HERE, "tiny16.pgm"), pgm_p5([[v * 257 for v in r] for r in TINY], 65535))
    write(os.path.join(HERE, "tiny_grey.png"), png([[(v,) for v in r] for r in TINY], 0))
    write(os.path.join(HERE, "tiny_grey16.png"),
          png([[(v * 257,) for v in r] for r in TINY], 0, depth=16))
    write(os.path.join(HERE, "tiny_interlaced.png"),
          png([[(v,) for v in r] for r in TINY], 0, interlace=True))
    write(os.path.join(HERE, "tiny_ga.png"), png([[(v, 255) for v in r] for r in TINY], 4))
    write(os.path.join(HERE, "tiny_rgb.png"), png([[spread(v) for v in r] for r in TINY], 2))
    write(os.path.join(HERE, "tiny_rgba.png"),
          png([[spread(v) + (255,) for v in r] for r in TINY], 6))
    values = sorted({v for r in TINY for v in r})
    write(os.path.join(HERE, "tiny_palette.png"),
          png([[(values.index(v),) for v in r] for r in TINY], 3,
              palette=[spread(v) for v in values]))
    # Alpha: the black top-left pixel and the 128 top-right pixel are fully transparent.
    alpha = [[0, 255, 255, 0], [255] * 4, [255] * 4]
    write(os.path.join(HERE, "tiny_transparent.png"),
          png([[spread(v) + (a,) for v, a in zip(r, ar)] for r, ar in zip(TINY, alpha)], 6))
    write(os.path.join(HERE, "raw.pgm"), pgm_p5(RAW))

    write(os.path.join(HERE, "tiny.yaml"),
          yaml("tiny.pgm", extra="# keys map_server does not know are ignored\n"
               "extra_key: [1, 2, 3]\nsampling: {x: 1}\n"))
    write(os.path.join(HERE, "tiny_negate.yaml"), yaml("tiny.pgm", negate="1", mode="trinary"))
    write(os.path.join(HERE, "tiny_scale.yaml"), yaml("tiny.pgm", mode="scale"))
    write(os.path.join(HERE, "tiny_transparent.yaml"), yaml("tiny_transparent.png", mode="scale"))
    write(os.path.join(HERE, "raw.yaml"), yaml("raw.pgm", mode="raw"))

    # --- bad input -------------------------------------------------------------------------
    write(os.path.join(BAD, "missing_image.yaml"), yaml("no_such_image.pgm"))
    write(os.path.join(BAD, "truncated.pgm"), pgm_p5(TINY)[:-7])
    write(os.path.join(BAD, "truncated_pgm.yaml"), yaml("truncated.pgm"))
    write(os.path.join(BAD, "header_garbage.pgm"), b"P5\n4 x3\n255\n" + bytes(12))
    write(os.path.join(BAD, "pgm_header_garbage.yaml"), yaml("header_garbage.pgm"))
    write(os.path.join(BAD, "above_maxval.pgm"), pgm_p5([[0, 50, 200, 9]], maxval=100))
    write(os.path.join(BAD, "pgm_above_maxval.yaml"), yaml("above_maxval.pgm"))
    write(os.path.join(BAD, "huge.pgm"), b"P5\n30000 10\n255\n")
    write(os.path.join(BAD, "huge_pgm.yaml"), yaml("huge.pgm"))
    write(os.path.join(BAD, "zero_size.pgm"), b"P5\n0 3\n255\n")
    write(os.path.join(BAD, "zero_size_pgm.yaml"), yaml("zero_size.pgm"))
    write(os.path.join(BAD, "garbage.png"),
          b"\x89PNG\r\n\x1a\n" + bytes((i * 37 + 11) % 256 for i in range(200)))
    write(os.path.join(BAD, "garbage_png.yaml"), yaml("garbage.png"))
    good = png([[(v,) for v in r] for r in TINY], 0)
    write(os.path.join(BAD, "truncated.png"), good[:good.index(b"IDAT") + 12])
    write(os.path.join(BAD, "truncated_png.yaml"), yaml("truncated.png"))
    ihdr = struct.pack(">IIBBBBB", 4, 3, 8, 0, 0, 0, 0)
    write(os.path.join(BAD, "bad_zlib.png"),
          b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", b"\x78\x9c" + bytes(40)) +
          chunk(b"IEND", b""))
    write(os.path.join(BAD, "bad_zlib_png.yaml"), yaml("bad_zlib.png"))
    ihdr = struct.pack(">IIBBBBB", 30000, 10, 8, 0, 0, 0, 0)  # pixels never read: refused first
    write(os.path.join(BAD, "huge.png"),
          b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(b"")) +
          chunk(b"IEND", b""))
    write(os.path.join(BAD, "huge_png.yaml"), yaml("huge.png"))
    write(os.path.join(BAD, "not_an_image.txt"), b"made by us: this is not an image\n")
    write(os.path.join(BAD, "not_an_image.yaml"), yaml("not_an_image.txt"))

    tiny = "../tiny.pgm"
    write(os.path.join(BAD, "negative_resolution.yaml"), yaml(tiny, resolution="-0.05"))
    write(os.path.join(BAD, "zero_resolution.yaml"), yaml(tiny, resolution="0"))
    write(os.path.join(BAD, "string_resolution.yaml"), yaml(tiny, resolution="fine"))
    write(os.path.join(BAD, "free_above_occupied.yaml"), yaml(tiny, occ="0.3", free="0.6"))
    write(os.path.join(BAD, "threshold_above_one.yaml"), yaml(tiny, occ="1.5"))
    write(os.path.join(BAD, "unknown_mode.yaml"), yaml(tiny, mode="ternary"))
    write(os.path.join(BAD, "nan_origin.yaml"), yaml(tiny, origin="[0.0, .nan, 0.0]"))
    write(os.path.join(BAD, "short_origin.yaml"), yaml(tiny, origin="[1.0]"))
    write(os.path.join(BAD, "negate_two.yaml"), yaml(tiny, negate="2"))
    text = yaml(tiny).decode()
    write(os.path.join(BAD, "missing_resolution.yaml"),
          "".join(l + "\n" for l in text.splitlines() if not l.startswith("resolution")).encode())
    write(os.path.join(BAD, "syntax_error.yaml"),
          b"# made by us for pathdeform tests\nimage: ../tiny.pgm\n"
          b"resolution: 0.05\norigin: [0.0, 0.0, 0.0\nnegate: 0\n")
    write(os.path.join(BAD, "top_level_list.yaml"),
          b"# made by us for pathdeform tests\n- image: ../tiny.pgm\n")


if __name__ == "__main__":
    main()
