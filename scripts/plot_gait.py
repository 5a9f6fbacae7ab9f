#!/usr/bin/python3
"""Plots a gait against its travelling wave, like Figures 3 and 4 of Cortés et al.

Usage: plot_gait.py DATA.json OUT.png   (DATA.json is written by `anguilla gait plot`)

Panels: the middle link's path with body outlines at eight instants; joint angles
phi1, phi2, phi4, phi5 against time; body momentum p against time; joint velocities.
The optimal gait is solid, the travelling wave dashed.
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

JOINTS = ["phi1", "phi2", "phi4", "phi5"]
MOMENTA = ["p_x", "p_y", "p_theta"]


def main(data_path, out_path):
    with open(data_path) as f:
        data = json.load(f)
    d = data["half_length"]
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    ax_path, ax_shape, ax_mom, ax_u = axes[0][0], axes[0][1], axes[1][0], axes[1][1]
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for s_idx, series in enumerate(data["series"]):
        style = "-" if s_idx == 0 else "--"
        label = f'{series["label"]} (J = {series["j"]:.3f})'
        t, z, u, links = series["t"], series["z"], series["u"], series["links"]
        xs = [row[0] for row in z]
        ys = [row[1] for row in z]
        ax_path.plot(xs, ys, style, color="k" if s_idx == 0 else "gray", label=label)
        for k in range(0, len(links), max(1, len(links) // 8)):
            for (cx, cy, th) in links[k]:
                ex, ey = d * math.cos(th), d * math.sin(th)
                ax_path.plot([cx - ex, cx + ex], [cy - ey, cy + ey], style,
                             color=colors[k * 8 // len(links) % len(colors)], lw=2 if s_idx == 0 else 1,
                             alpha=1.0 if s_idx == 0 else 0.5)
        n_joints = len(z[0]) - 6
        for j in range(n_joints):
            name = JOINTS[j] if n_joints == 4 else f"r{j}"
            ax_shape.plot(t, [row[6 + j] for row in z], style, color=colors[j],
                          label=name if s_idx == 0 else None)
            ax_u.plot(t, [row[j] for row in u], style, color=colors[j],
                      label=name if s_idx == 0 else None)
        for m in range(3):
            ax_mom.plot(t, [row[3 + m] for row in z], style, color=colors[m],
                        label=MOMENTA[m] if s_idx == 0 else None)
    ax_path.set_aspect("equal", adjustable="datalim")
    ax_path.set_title("middle link path and body outlines")
    ax_path.set_xlabel("x")
    ax_path.set_ylabel("y")
    ax_path.legend(loc="best", fontsize=8)
    ax_shape.set_title("joint angles (solid: optimal, dashed: wave)")
    ax_shape.set_xlabel("t")
    ax_shape.legend(fontsize=8)
    ax_mom.set_title("body momentum p (middle link frame)")
    ax_mom.set_xlabel("t")
    ax_mom.legend(fontsize=8)
    ax_u.set_title("joint velocities u")
    ax_u.set_xlabel("t")
    ax_u.legend(fontsize=8)
    fig.suptitle(data.get("title", "gait"))
    fig.tight_layout()
    fig.savefig(out_path, dpi=90)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_gait.py DATA.json OUT.png")
    main(sys.argv[1], sys.argv[2])
