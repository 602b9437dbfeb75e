#!/usr/bin/python3
"""Make a small copy of a figure for the docs: scaled to WIDTH pixels, 64-colour palette PNG.

usage: scripts/shrink_figure.py IN.png OUT.png [WIDTH=1000] [COLOURS=64] [METHOD=mediancut|octree]

(figures with a legend and dark ink keep their colours better with COLOURS=256; figures whose few coloured
lines lie on a field of grey dots keep them only with METHOD=octree: median cut spends the palette on the greys)
"""
import sys

from PIL import Image

if len(sys.argv) < 3:
    sys.exit(__doc__)
width = int(sys.argv[3]) if len(sys.argv) > 3 else 1000
colours = int(sys.argv[4]) if len(sys.argv) > 4 else 64
img = Image.open(sys.argv[1]).convert("RGB")
img = img.resize((width, round(img.height * width / img.width)), Image.LANCZOS)
method = {"mediancut": Image.Quantize.MEDIANCUT, "octree": Image.Quantize.FASTOCTREE}.get(
    sys.argv[5] if len(sys.argv) > 5 else "mediancut")
if method is None:
    sys.exit(f"shrink_figure.py: METHOD must be mediancut or octree, not '{sys.argv[5]}'")
img.quantize(colors=colours, method=method).save(sys.argv[2], optimize=True)
