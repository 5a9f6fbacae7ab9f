#!/usr/bin/python3
"""Plots a run log of `anguilla run` (JSON lines): the path of the middle link (estimate solid,
truth dashed), each step's target, the body outline at every period start, and the estimate's
error against the truth over time.

    /usr/bin/python3 scripts/plot_run.py run.jsonl run.png
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def link_centres(x, y, theta, joints, half_length, body):
    """Link centres of the chain (runtime/model/eel_parameters.h conventions): the body frame
    at the middle link's centre, x from the head towards the tail; psi = (-phi1, -phi2, phi4,
    phi5) for REEL II, i.e. head-side joint angles flip sign."""
    n = len(joints) + 1
    psi = [(-q if k < body else q) for k, q in enumerate(joints)]
    heading = [0.0] * n
    heading[body] = theta
    for i in range(body + 1, n):
        heading[i] = heading[i - 1] + psi[i - 1]
    for i in range(body - 1, -1, -1):
        heading[i] = heading[i + 1] - psi[i]
    cx, cy = [0.0] * n, [0.0] * n
    cx[body], cy[body] = x, y
    d = half_length
    for i in range(body + 1, n):
        cx[i] = cx[i - 1] + d * (math.cos(heading[i - 1]) + math.cos(heading[i]))
        cy[i] = cy[i - 1] + d * (math.sin(heading[i - 1]) + math.sin(heading[i]))
    for i in range(body - 1, -1, -1):
        cx[i] = cx[i + 1] - d * (math.cos(heading[i + 1]) + math.cos(heading[i]))
        cy[i] = cy[i + 1] - d * (math.sin(heading[i + 1]) + math.sin(heading[i]))
    # Polyline through the link ends.
    px = [cx[0] - d * math.cos(heading[0])] + [cx[i] + d * math.cos(heading[i]) for i in range(n)]
    py = [cy[0] - d * math.sin(heading[0])] + [cy[i] + d * math.sin(heading[i]) for i in range(n)]
    return px, py


def main(log_path, out_path):
    events = [json.loads(line) for line in open(log_path)]
    start = next((e for e in events if e["event"] == "start"), {})
    d = start.get("half_length_m", 1.0)
    body = start.get("body_link", 2)
    states = [e for e in events if e["event"] == "state"]
    periods = [e for e in events if e["event"] == "period"]
    ends = [e for e in events if e["event"] == "step_end"]
    if not states:
        sys.exit("plot_run.py: the log has no state lines")
    fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(13, 6), gridspec_kw={"width_ratios": [3, 2]})
    ex = [s["estimate"][0] for s in states]
    ey = [s["estimate"][1] for s in states]
    ax.plot(ex, ey, "-", color="tab:blue", label="estimate")
    have_truth = all("truth" in s for s in states)
    if have_truth:
        ax.plot([s["truth"][0] for s in states], [s["truth"][1] for s in states], "--",
                color="tab:orange", label="truth (simulated)")
    for p in periods:
        s = min(states, key=lambda st: abs(st["t"] - p["t"]))
        pose = s.get("truth", s["estimate"])
        px, py = link_centres(pose[0], pose[1], pose[2], s["joints"], d, body)
        ax.plot(px, py, "-", color="0.6", lw=1)
        ax.plot(px[0], py[0], "o", color="0.4", ms=3)  # the head
    for e in ends:
        ax.plot(e["target"][0], e["target"][1], "x", color="tab:red", ms=9, mew=2)
        ax.annotate(e.get("label", e["primitive"]), (e["target"][0], e["target"][1]),
                    textcoords="offset points", xytext=(6, 6), fontsize=8, color="tab:red")
    ax.plot([], [], "x", color="tab:red", label="step targets")
    ax.plot([], [], "-", color="0.6", label="body at each period start (head: dot)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("path of the middle link")
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    if have_truth:
        t = [s["t"] for s in states]
        pos = [math.hypot(s["estimate"][0] - s["truth"][0], s["estimate"][1] - s["truth"][1])
               for s in states]
        head = [abs((s["estimate"][2] - s["truth"][2] + math.pi) % (2 * math.pi) - math.pi)
                for s in states]
        ax_err.plot(t, pos, label="position |estimate - truth| [m]")
        ax_err.plot(t, head, label="heading [rad]")
        ax_err.legend(fontsize=8)
    else:
        ax_err.text(0.5, 0.5, "no ground truth (robot run)", ha="center", transform=ax_err.transAxes)
    ax_err.set_xlabel("t [s]")
    ax_err.set_title("estimate error")
    ax_err.grid(alpha=0.3)
    fig.tight_layout()
    try:
        fig.savefig(out_path, dpi=110)
    except OSError as exc:
        sys.exit(f"plot_run.py: cannot write {out_path}: {exc.strerror}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_run.py RUN.jsonl OUT.png")
    main(sys.argv[1], sys.argv[2])
