#!/usr/bin/env python3
"""Writes MEASURED example curves from the colour-science package's data (BSD-3-Clause):

camera_nikon_d5100_npl.csv: spectral sensitivities of a Nikon D5100 (R, G, B), measured at the
  UK National Physical Laboratory with a monochromator: Darrodi, Finlayson, Goodman & Mackiewicz,
  "Reference data set for camera spectral sensitivity estimation", J. Opt. Soc. Am. A 32(3),
  381 (2015), doi:10.1364/JOSAA.32.000381; as shipped by colour-science 0.4.7
  (colour/characterisation/datasets/cameras/dslr/sensitivities.py, "Nikon 5100 (NPL)").
  380-780 nm, 5 nm. In that data each channel is scaled to its own peak = 1, so the gains of the
  channels relative to each other are not those of the raw sensor: an ASC matrix from these
  curves is right up to one gain per channel (row of T); ISC (glare calibrate) measures it.
lens_iso7589.csv: the "ISO Standard Lens" spectral transmittance of ISO 7589:2002 (photographic
  sensitometry), as shipped by colour-science (colour/characterisation/datasets/lenses/sds.py).
  350-690 nm, 10 nm; zero above 690 nm in glare's convention (the shipped red LED has 7e-6 of
  its power there).

The values are copied unchanged (no smoothing, no resampling); only the header is added.
The data are read with `ast` from the package's source file, so numpy is not needed:

  python3 -m pip download --no-deps colour-science==0.4.7   # or: pip install colour-science
  python3 make_camera_npl.py [colour_science-0.4.7-py3-none-any.whl]

Without an argument the installed package is used. Writes the CSVs next to this script.
"""
import ast
import importlib.util
import os
import sys
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
CAMERA_FILE = "colour/characterisation/datasets/cameras/dslr/sensitivities.py"
LENS_FILE = "colour/characterisation/datasets/lenses/sds.py"


def source(rel, wheel):
    if wheel:
        with zipfile.ZipFile(wheel) as z:
            return z.read(rel).decode("utf-8")
    spec = importlib.util.find_spec("colour")
    if spec is None or not spec.submodule_search_locations:
        sys.exit("colour-science is not installed: pip install colour-science, or pass the wheel")
    root = os.path.dirname(list(spec.submodule_search_locations)[0])
    with open(os.path.join(root, rel), encoding="utf-8") as f:
        return f.read()


def literal(text, name):
    for node in ast.parse(text).body:
        target = node.targets[0] if isinstance(node, ast.Assign) else getattr(node, "target", None)
        if getattr(target, "id", None) == name:
            return ast.literal_eval(node.value)
    sys.exit(f"{name} not found")


def version(wheel):
    if wheel:
        return os.path.basename(wheel).split("-")[1]
    from importlib.metadata import version as v

    return v("colour-science")


def write(path, header, rows):
    with open(path, "w") as f:
        f.write("\n".join(header + rows) + "\n")


def main():
    wheel = sys.argv[1] if len(sys.argv) > 1 else None
    ver = version(wheel)
    cam = literal(source(CAMERA_FILE, wheel), "DATA_CAMERA_SENSITIVITIES_DSLR")["Nikon 5100 (NPL)"]
    grid = sorted(cam)
    for l in grid:
        if min(cam[l]) < 0:
            sys.exit(f"negative sensitivity at {l} nm")
    write(
        os.path.join(HERE, "camera_nikon_d5100_npl.csv"),
        [
            "# MEASURED camera: Nikon D5100 spectral sensitivities (NPL monochromator measurement),",
            "# Darrodi, Finlayson, Goodman & Mackiewicz, JOSA A 32(3), 381 (2015), doi:10.1364/JOSAA.32.000381,",
            f"# from colour-science {ver} (BSD-3-Clause, Copyright 2013 Colour Developers), \"Nikon 5100 (NPL)\".",
            "# Values unchanged; each channel is scaled to its own peak = 1 in that data (channel gains not kept).",
            "# Written by make_camera_npl.py.",
            "wavelength_nm,R,G,B",
        ],
        [f"{l:g},{cam[l][0]:.10g},{cam[l][1]:.10g},{cam[l][2]:.10g}" for l in grid],
    )
    lens = literal(source(LENS_FILE, wheel), "DATA_LENSES_ISO")["ISO Standard Lens"]
    grid = sorted(lens)
    write(
        os.path.join(HERE, "lens_iso7589.csv"),
        [
            "# STANDARD lens: the ISO Standard Lens spectral transmittance of ISO 7589:2002, 350-690 nm",
            f"# (zero outside), from colour-science {ver} (BSD-3-Clause, Copyright 2013 Colour Developers).",
            "# Values unchanged. Written by make_camera_npl.py.",
            "wavelength_nm,transmittance",
        ],
        [f"{l:g},{lens[l]:.10g}" for l in grid],
    )


if __name__ == "__main__":
    main()
