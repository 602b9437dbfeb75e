#!/usr/bin/python3
"""Make a small copy of a figure for the docs: scaled to WIDTH pixels, 64-colour palette PNG.

usage: scripts/shrink_figure.py IN.png OUT.png [WIDTH=1000] [COLOURS=64]

(figures with a legend and dark ink keep their colours better with COLOURS=256)
"""
import sys

from PIL import Image

if len(sys.argv) < 3:
    sys.exit(__doc__)
width = int(sys.argv[3]) if len(sys.argv) > 3 else 1000
colours = int(sys.argv[4]) if len(sys.argv) > 4 else 64
img = Image.open(sys.argv[1]).convert("RGB")
img = img.resize((width, round(img.height * width / img.width)), Image.LANCZOS)
img.quantize(colors=colours, method=Image.Quantize.MEDIANCUT).save(sys.argv[2], optimize=True)
