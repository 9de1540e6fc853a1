#!/usr/bin/env python3
"""Independent reference for frame correction and in-situ calibration (paper Eqs. 12-13, sect. 2.3).

Pure Python (standard library only), sharing no code with the Rust crate:
- makes single-light images of a droplet (blue backlight, green and red glare points), mixes them
  by the normalised ASC matrix of asc_reference.json (shipped curves + lens), adds a dark level and
  seeded noise, rounds and clips at 65535 (one frame overexposed, paper Fig. 7);
- writes the frames with its own encoders: 16-bit RGB PNG (every PNG row filter: None, Sub, Up,
  Average, Paeth) and a two-page 16-bit RGB uncompressed little-endian TIFF;
- writes ISC calibration sets (one light on per set, some saturated pixels);
- computes what `glare correct` and `glare calibrate` must produce: l = C (I - dark) per pixel,
  rounded half up and clamped to 0..65535, the clipping mask (any channel at 65535), the clamp
  counts; per light and channel the maximum (and the 99th percentile, nearest rank) over pixels
  with no channel saturated, minus dark, averaged over frames; the columns normalised.

Writes recording/, calibration/<light>/, matrix.json and expected.json next to this file; the
Rust test tests/imaging_reference.rs reads them. Run: python3 make_recording.py
"""
import json
import math
import os
import random
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 24, 16
DARK = 64.0
SAT = 65535


def gauss_jordan_inverse(a):
    n = len(a)
    m = [list(map(float, row)) + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        piv = m[c][c]
        m[c] = [v / piv for v in m[c]]
        for r in range(n):
            if r != c:
                f = m[r][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [row[n:] for row in m]


def blob(x, y, cx, cy, s, peak):
    return peak * math.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * s * s))


def lights_of(frame, hot):
    """blue, green, red single-light images (counts of each light's own brightest channel)."""
    cx, cy, r = W / 2, H / 2, W / 4
    shift = 1.2 * math.sin(0.9 * frame)
    blue, green, red = [], [], []
    for y in range(H):
        for x in range(W):
            d = math.hypot(x - cx, y - cy)
            edge = 1 / (1 + math.exp((r - d) / 1.2))
            blue.append(3000 * edge + blob(x, y, cx, cy, 1.5, 1500))
            green.append(blob(x, y, cx - 0.7 * r + shift, cy - 0.3 * r, 1.6, 20000 * hot)
                         + blob(x, y, cx - 0.8 * r, cy + 0.4 * r, 1.2, 9000))
            red.append(blob(x, y, cx + 0.75 * r - shift, cy - 0.2 * r, 1.5, 26000)
                       + blob(x, y, cx + 0.6 * r, cy + 0.5 * r, 1.0, 7000))
    return [blue, green, red]


def mix(tn, lights, rng, noise):
    """Interleaved RGB u16 pixels: round(T_hat l + dark + noise), clipped to 0..65535."""
    out = []
    for p in range(W * H):
        for k in range(3):
            v = sum(tn[k][i] * lights[i][p] for i in range(3)) + DARK + rng.uniform(-noise, noise)
            out.append(min(SAT, max(0, math.floor(v + 0.5))))
    return out


def paeth(a, b, c):
    p = a + b - c
    pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
    if pa <= pb and pa <= pc:
        return a
    return b if pb <= pc else c


def png_rgb16(pixels):
    bpp, stride = 6, W * 6
    raw = bytearray()
    prev = bytes(stride)
    for y in range(H):
        row = b"".join(struct.pack(">H", v) for v in pixels[y * W * 3:(y + 1) * W * 3])
        ftype = y % 5
        f = bytearray()
        for i in range(stride):
            a = row[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            pred = [0, a, b, (a + b) // 2, paeth(a, b, c)][ftype]
            f.append((row[i] - pred) & 0xFF)
        raw += bytes([ftype]) + f
        prev = row

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", W, H, 16, 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b"")


def tiff_rgb16(pages):
    """Baseline little-endian TIFF, one uncompressed chunky RGB strip per page."""
    out = bytearray(b"II*\x00" + struct.pack("<I", 8))
    for n, pixels in enumerate(pages):
        data = struct.pack("<%dH" % len(pixels), *pixels)
        ifd_at = len(out)
        entries = 10
        bps_at = ifd_at + 2 + 12 * entries + 4
        strip_at = bps_at + 6
        tags = [
            (256, 3, 1, W), (257, 3, 1, H), (258, 3, 3, bps_at), (259, 3, 1, 1), (262, 3, 1, 2),
            (273, 4, 1, strip_at), (277, 3, 1, 3), (278, 3, 1, H), (279, 4, 1, len(data)), (284, 3, 1, 1),
        ]
        ifd = bytearray(struct.pack("<H", entries))
        for tag, typ, count, value in tags:
            packed = struct.pack("<HI", value, 0)[:4] if typ == 3 and count == 1 else struct.pack("<I", value)
            ifd += struct.pack("<HHI", tag, typ, count) + packed
        last = n == len(pages) - 1
        next_at = 0 if last else strip_at + len(data)
        ifd += struct.pack("<I", next_at)
        out += ifd + struct.pack("<3H", 16, 16, 16) + data
    return bytes(out)


def correct(c, pixels):
    """l = C (I - dark): rounded half up, clamped; mask; clamp counts (paper Eq. 13)."""
    lights = [[0] * (W * H) for _ in range(3)]
    mask, below, above = [], [0, 0, 0], [0, 0, 0]
    for p in range(W * H):
        px = pixels[3 * p:3 * p + 3]
        if any(v >= SAT for v in px):
            mask.append(p)
        for i in range(3):
            v = sum(c[i][k] * (px[k] - DARK) for k in range(3))
            if v < -0.5:
                below[i] += 1
            r = math.floor(v + 0.5)
            if r > 65535:
                above[i] += 1
            lights[i][p] = min(65535, max(0, r))
    return lights, mask, below, above


def statistic(pixels, kind):
    used = [pixels[3 * p:3 * p + 3] for p in range(W * H) if all(v < SAT for v in pixels[3 * p:3 * p + 3])]
    out = []
    for k in range(3):
        vals = sorted(px[k] for px in used)
        if kind == "max":
            out.append(float(vals[-1]))
        else:  # nearest rank: smallest value with at least ceil(p/100 N) at or below
            rank = max(1, math.ceil(kind / 100 * len(vals)))
            out.append(float(vals[rank - 1]))
    return out, len(used), W * H - len(used)


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def main():
    with open(os.path.join(HERE, "..", "spectra", "asc_reference.json")) as f:
        case = [c for c in json.load(f)["cases"] if c["lens"]][0]
    names, tn, raw = case["lights"], case["transfer_normalized"], case["transfer"]
    c = gauss_jordan_inverse(tn)
    rng = random.Random(20260316)

    # the recording: frames 1-3 PNG, frame 4 overexposed (green hot spot), a 2-page TIFF
    frames = {}
    for j, hot in enumerate([1.0, 1.0, 1.0, 4.0, 1.0, 1.0]):
        frames[j] = mix(tn, lights_of(j, hot), rng, 3.0)
    expected_frames = {}
    for j in range(4):
        name = "frame_%02d" % (j + 1)
        write(os.path.join(HERE, "recording", name + ".png"), png_rgb16(frames[j]))
        expected_frames[name] = frames[j]
    write(os.path.join(HERE, "recording", "pages.tif"), tiff_rgb16([frames[4], frames[5]]))
    expected_frames["pages.00000"] = frames[4]
    expected_frames["pages.00001"] = frames[5]

    out_frames = {}
    for name, pixels in expected_frames.items():
        lights, mask, below, above = correct(c, pixels)
        out_frames[name] = {
            "lights": lights, "mask": mask, "below_zero": below, "above_max": above,
            "input_sum": sum(pixels),
        }

    # ISC calibration sets: only light i on, 3 frames each; frame 2 of every set has a hot spot
    isc = {"max": [], 99.0: []}
    cal_info = []
    for i, light in enumerate(names):
        stats = {"max": [], 99.0: []}
        excluded = 0
        for j in range(3):
            ls = lights_of(10 + j, 1.0)
            gain = [0.9, 1.0, 1.1][j]
            single = [[gain * v if q == i else 0.0 for v in ls[q]] for q in range(3)]
            if j == 1:  # a saturated patch in the light's own channel
                for p in (5 * W + 5, 5 * W + 6, 6 * W + 5):
                    single[i][p] = 80000.0
            pixels = mix(tn, single, rng, 2.0)
            write(os.path.join(HERE, "calibration", light, "cal_%d.png" % j), png_rgb16(pixels))
            for kind in stats:
                v, used, exc = statistic(pixels, kind)
                stats[kind].append(v)
            excluded += exc
        for kind in stats:
            col = [sum(s[k] for s in stats[kind]) / 3 - DARK for k in range(3)]
            isc[kind].append(col)
        cal_info.append({"light": light, "frames_used": 3, "pixels_excluded": excluded})

    def as_matrix(cols):  # rows = channels, columns = lights
        t = [[cols[i][k] for i in range(3)] for k in range(3)]
        norm = [[t[k][i] / max(t[q][i] for q in range(3)) for i in range(3)] for k in range(3)]
        return {"transfer": t, "transfer_normalized": norm, "correction": gauss_jordan_inverse(norm)}

    matrix = {"lights": names, "channels": case["channels"], "transfer": raw, "correction": c,
              "source": {"method": "ASC", "by": "references/imaging/make_recording.py (asc_reference.json, lens)"}}
    with open(os.path.join(HERE, "matrix.json"), "w") as f:
        json.dump(matrix, f, indent=1)
    expected = {
        "generated_by": "references/imaging/make_recording.py (pure Python, own PNG/TIFF encoders, Gauss-Jordan)",
        "width": W, "height": H, "dark": DARK, "saturation": SAT, "lights": names,
        "transfer_normalized": tn, "correction": c, "frames": out_frames,
        "isc_max": as_matrix(isc["max"]), "isc_p99": as_matrix(isc[99.0]), "calibration": cal_info,
    }
    with open(os.path.join(HERE, "expected.json"), "w") as f:
        json.dump(expected, f, separators=(",", ":"))


if __name__ == "__main__":
    main()
