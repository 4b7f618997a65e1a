"""Vertical force on the forced-heaving 2a box, raw and median-filtered, with the spike index
(largest |F - running median of 11 steps| over the force range). Usage: plot_forced.py CSV PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

rows = [r for r in csv.reader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
head, data = rows[0], np.array([[float(x) for x in r] for r in rows[1:]])
t = data[:, head.index("t")]
fig, ax = plt.subplots(figsize=(8, 4))
for col, lw in (("Fz_raw", 0.6), ("Fz_filtered", 1.0)):
    f = data[:, head.index(col)]
    med = np.array([np.median(f[max(0, i - 5):i + 6]) for i in range(len(f))])
    spike = np.max(np.abs(f - med)[5:-5]) / (f.max() - f.min())
    ax.plot(t, f, lw=lw, label=f"{col} (spike index {spike:.3f})")
    print(f"{col}: spike index {spike:.3f}")
ax.set_xlabel("t [s]")
ax.set_ylabel("F_z [N]")
ax.set_title("2a box, forced heave a = 1 cm, T = 1 s, 2D 150x48")
ax.legend()
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
print("wrote", sys.argv[2])
