#!/usr/bin/python3
"""Put snapshot figures side by side: the paper's six-panel sequences (250, 500, ... 1500 m of slip).

usage: scripts/figure_sequence.py OUT.png FIG.png [FIG.png ...] [--columns 2] [--width 2000] [--colours 256]

Each FIG is a figure as `stratadem run` or `stratadem render` draws it (its own title names the scene and
the slip, its legend the packages); they are scaled to the same width, laid out row by row in the given
number of columns (panel width = width / columns) and saved as a palette PNG.
"""
import argparse

from PIL import Image


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("figures", nargs="+")
    ap.add_argument("--columns", type=int, default=2)
    ap.add_argument("--width", type=int, default=2000)
    ap.add_argument("--colours", type=int, default=256)
    a = ap.parse_args()
    if a.columns < 1 or a.width < a.columns:
        ap.error("--columns must be >= 1 and --width at least one pixel per column")
    w = a.width // a.columns
    panels = []
    for f in a.figures:
        img = Image.open(f).convert("RGB")
        panels.append(img.resize((w, round(img.height * w / img.width)), Image.LANCZOS))
    rows = [panels[i:i + a.columns] for i in range(0, len(panels), a.columns)]
    heights = [max(p.height for p in r) for r in rows]
    sheet = Image.new("RGB", (w * a.columns, sum(heights)), "white")
    y = 0
    for r, h in zip(rows, heights):
        for k, p in enumerate(r):
            sheet.paste(p, (k * w, y))
        y += h
    sheet.quantize(colors=a.colours, method=Image.Quantize.MEDIANCUT).save(a.out, optimize=True)
    print(a.out)


if __name__ == "__main__":
    main()
