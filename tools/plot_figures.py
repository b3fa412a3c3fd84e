#!/usr/bin/env python3
"""Error against time from table2.csv (tools/figures.sh): a log-log panel per material on its
sphere and per multi-material scene (its "all" rows), a curve per sampler (the paper's
Figure 5). Needs Debian's python3-matplotlib.
Usage: plot_figures.py TABLE2.csv OUT.png"""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def panels(path):
    """{panel title: {sampler: [(seconds, error), ...]}}"""
    out = defaultdict(lambda: defaultdict(list))
    for row in csv.DictReader(open(path)):
        if row["scene"] == "sphere":
            title = row["model"]
        elif row["model"] == "all":
            title = row["scene"]
        else:
            continue
        seconds, error = float(row["seconds"]), float(row["mean_rel_error"])
        if seconds > 0 and error > 0:
            out[title][row["sampler"]].append((seconds, error))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    data = panels(sys.argv[1])
    if not data:
        sys.exit(f"{sys.argv[1]}: no rows to plot")
    samplers = sorted({s for p in data.values() for s in p})
    palette = plt.get_cmap("tab20").colors  # 20 distinct colours: more samplers than the default 10
    style = {s: (palette[(2 * i) % 20 + (i >= 10)], "os^vDpx*h+<>"[i % 12]) for i, s in enumerate(samplers)}
    columns = min(4, len(data))
    rows = math.ceil(len(data) / columns)
    fig, axes = plt.subplots(rows, columns, figsize=(4 * columns, 3.3 * rows), squeeze=False)
    for ax, (title, curves) in zip(axes.flat, sorted(data.items())):
        for sampler, points in sorted(curves.items()):
            points.sort()
            color, marker = style[sampler]
            lw = 2.2 if sampler.startswith("brdfbake") else 1.0
            ax.loglog([p[0] for p in points], [p[1] for p in points], marker=marker, color=color, lw=lw, ms=4, label=sampler)
        ax.set_title(title)
        ax.set_xlabel("seconds")
        ax.set_ylabel("mean relative error")
        ax.grid(True, which="both", alpha=0.3)
    for ax in list(axes.flat)[len(data):]:
        ax.axis("off")
    handles = [plt.Line2D([], [], color=style[s][0], marker=style[s][1], label=s) for s in samplers]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(samplers), 5), frameon=False)
    fig.tight_layout(rect=(0, 0.06 + 0.02 * (len(samplers) > 5), 1, 1))
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
