#!/usr/bin/python3
"""Plots a run log of `anguilla run` (JSON lines) so that the path can be read at a glance:

- left, the path of the middle link, zoomed on it: the net motion (the pose at every gait
  period start and every step end, bold: a square mission draws a square), the raw path
  behind it (thin and faint: the middle link swings about a metre each way within a period),
  where each step ended, numbered 1, 2, ... with a legend of the steps ("1 forward 1.00 m"),
  each step's target, and the heading the eel faces (its head) at every step end;
- top right, the same path to scale with the body: the eel's outline (REEL II: 5 links of
  2 x half_length_m = 2 m, a 10 m body) at the start and at a few step ends, thin and faint;
- bottom right, the estimate's error against the simulated truth over time, the step ends
  marked with their numbers.

    /usr/bin/python3 scripts/plot_run.py run.jsonl run.png

`anguilla run ... --plot FILE.png` calls it with the run's log; scripts/demo draws
out/square.png with it (docs/square.png is that picture).
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STEP_COLOUR = "tab:red"
NET_COLOUR = "black"
MAX_BODIES = 6
# How a segment of the net path is drawn, by the step it belongs to.
STYLES = {
    "forward": {"colour": "tab:blue", "lw": 3.0, "ls": "-",
                "label": "forward / parallel: {who} at each period start"},
    "turn": {"colour": "0.45", "lw": 1.4, "ls": "-",
             "label": "turns (the middle link wanders while the body turns)"},
    "other": {"colour": "tab:purple", "lw": 1.4, "ls": "-", "label": "other steps (hold, stop, drive)"},
}
STYLES["parallel"] = STYLES["forward"]  # body outlines in the to-scale panel: the start and up to 5 step ends


def link_ends(x, y, theta, joints, half_length, body):
    """Polyline through the link ends of the chain (runtime/model/eel_parameters.h
    conventions): the body frame at the middle link's centre, x from the head towards the
    tail; psi = (-phi1, -phi2, phi4, phi5) for REEL II, i.e. head-side joint angles flip sign.
    The first point is the head."""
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
    px = [cx[0] - d * math.cos(heading[0])] + [cx[i] + d * math.cos(heading[i]) for i in range(n)]
    py = [cy[0] - d * math.sin(heading[0])] + [cy[i] + d * math.sin(heading[i]) for i in range(n)]
    return px, py


def wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def pose_of(event):
    """The simulated truth where the log has it, else the estimate."""
    return event.get("truth") or event.get("estimate")


def describe_step(end, start_estimate):
    """'forward ~1.0 m', 'turn ~+90 deg', ... from the step's target and the estimate where it
    started (the target is fixed relative to it), plus where the mission asked for it."""
    primitive = end.get("primitive", "step")
    label = end.get("label", "")
    where = ""
    if "(" in label and label.endswith(")"):
        where = " " + label[label.index("("):]
    if start_estimate is not None and "target" in end:
        (x0, y0, t0), (x1, y1, t1) = start_estimate[:3], end["target"][:3]
        if primitive in ("forward", "parallel"):
            return f"{primitive} ~{math.hypot(x1 - x0, y1 - y0):.1f} m{where}"
        if primitive == "turn":
            return f"turn ~{math.degrees(wrap(t1 - t0)):+.0f} deg{where}"
    return (label or primitive) if not where else primitive + where


def place_labels(ax, points, radius_px=13.0):
    """Offsets (in points) for a numbered label beside each point such that no two labels and
    no label and marked point overlap: candidates around each point at growing distances, the
    first free one wins (greedy, in the order of the steps)."""
    fig = ax.figure
    fig.canvas.draw()
    to_px = ax.transData.transform
    px_per_pt = fig.dpi / 72.0
    anchors = [tuple(to_px(p)) for p in points]
    placed = []
    offsets = []
    directions = [(math.cos(a), math.sin(a)) for a in
                  [math.radians(d) for d in (45, 135, -45, -135, 90, -90, 0, 180,
                                             22, 158, -22, -158, 68, 112, -68, -112)]]
    for (ax_px, ay_px) in anchors:
        chosen = None
        for distance in (22, 34, 48, 64, 82):
            for (dx, dy) in directions:
                cx, cy = ax_px + dx * distance, ay_px + dy * distance
                free = all(math.hypot(cx - qx, cy - qy) >= 2 * radius_px + 2 for qx, qy in placed)
                free = free and all(math.hypot(cx - qx, cy - qy) >= radius_px + 6
                                    for qx, qy in anchors)
                if free:
                    chosen = (cx, cy)
                    break
            if chosen:
                break
        if chosen is None:
            chosen = (ax_px + 22, ay_px + 22)
        placed.append(chosen)
        offsets.append(((chosen[0] - ax_px) / px_per_pt, (chosen[1] - ay_px) / px_per_pt))
    return offsets


def set_limits(ax, xs, ys, margin):
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    span = max(hi_x - lo_x, hi_y - lo_y, 0.5)
    cx, cy = (lo_x + hi_x) / 2, (lo_y + hi_y) / 2
    half = span / 2 + margin * span
    ax.set_xlim(cx - half, cx + half)
    ax.set_ylim(cy - half, cy + half)


def main(log_path, out_path):
    events = [json.loads(line) for line in open(log_path)]
    start = next((e for e in events if e["event"] == "start"), {})
    d = start.get("half_length_m", 1.0)
    body = start.get("body_link", 2)
    n_links = start.get("n_links", 5)
    states = [e for e in events if e["event"] == "state"]
    periods = [e for e in events if e["event"] == "period"]
    ends = [e for e in events if e["event"] == "step_end"]
    if not states:
        sys.exit("plot_run.py: the log has no state lines")
    have_truth = all("truth" in s for s in states)
    who = "truth (simulated)" if have_truth else "estimate"

    # Fixed panel positions (figure fractions): the zoomed path left, its key beside it, the
    # to-scale view and the estimate's error on the right.
    fig = plt.figure(figsize=(16, 8))
    ax = fig.add_axes([0.05, 0.07, 0.42, 0.86])
    ax_key = fig.add_axes([0.475, 0.07, 0.17, 0.86])
    ax_key.axis("off")
    ax_scale = fig.add_axes([0.69, 0.50, 0.29, 0.41])
    ax_err = fig.add_axes([0.69, 0.07, 0.29, 0.32])

    # The net motion: the pose at the start, every period start and every step end, in time
    # order; each segment drawn as the step it belongs to (swimming steps bold, turns thin).
    first = pose_of(states[0])
    net = [(states[0]["t"], first, ends[0].get("primitive") if ends else "")]
    primitive_of = {e.get("step"): e.get("primitive", "") for e in ends + periods}
    net += [(e["t"], pose_of(e), primitive_of.get(e.get("step"), "")) for e in periods + ends
            if pose_of(e)]
    net.sort(key=lambda tp: tp[0])
    nx = [p[0] for _, p, _ in net]
    ny = [p[1] for _, p, _ in net]
    drawn = set()
    for i in range(1, len(net)):
        kind = net[i][2]
        style = STYLES.get(kind, STYLES["other"])
        label = None
        if style["label"] not in drawn:
            label = style["label"].format(who=who)
            drawn.add(style["label"])
        ax.plot(nx[i - 1:i + 1], ny[i - 1:i + 1], style["ls"], color=style["colour"],
                lw=style["lw"], label=label, solid_capstyle="round")
    ax.plot(nx, ny, ".", color=NET_COLOUR, ms=4)
    ax.plot(first[0], first[1], "o", color="tab:green", ms=11, zorder=5, label="start")

    # Step ends: numbered, targets, the facing direction (theta + pi: the head leads).
    end_points = []
    descriptions = []
    start_estimate = states[0]["estimate"]  # a step starts where the one before it ended
    for e in ends:
        p = pose_of(e)
        if not p:
            continue
        end_points.append((p[0], p[1]))
        descriptions.append(describe_step(e, start_estimate))
        start_estimate = e.get("estimate", start_estimate)
    targets = [e["target"] for e in ends if "target" in e]
    if targets:
        ax.plot([t[0] for t in targets], [t[1] for t in targets], "x", color=STEP_COLOUR, ms=7,
                mew=1.5, alpha=0.8, label="step targets")

    xs = nx + [t[0] for t in targets]
    ys = ny + [t[1] for t in targets]
    set_limits(ax, xs, ys, 0.18)
    ax.set_aspect("equal", adjustable="box")
    span = ax.get_xlim()[1] - ax.get_xlim()[0]
    arrow = 0.06 * span
    for e in ends:
        p = pose_of(e)
        if not p:
            continue
        face = p[2] + math.pi
        ax.annotate("", xy=(p[0] + arrow * math.cos(face), p[1] + arrow * math.sin(face)),
                    xytext=(p[0], p[1]),
                    arrowprops=dict(arrowstyle="-|>", color="0.25", lw=1.2, mutation_scale=10))
    if ends:
        ax.plot([], [], "-", color="0.25", marker=">", ms=5, label="facing (head) at a step end")
    ax.plot([p[0] for p in end_points], [p[1] for p in end_points], "o", color=STEP_COLOUR,
            ms=5, zorder=6)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("path of the middle link (zoomed; numbers: where each step ended)")
    ax.grid(alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    key = ax_key.legend(handles, labels, fontsize=8, loc="upper left", framealpha=0.9,
                        borderaxespad=0)
    ax_key.add_artist(key)
    if descriptions:
        shown = descriptions if len(descriptions) <= 30 else descriptions[:29] + ["..."]
        step_handles = [plt.Line2D([], [], ls="", marker="o", color=STEP_COLOUR, ms=5)
                        for _ in shown]
        ax_key.legend(step_handles, [f"{k}  {s}" for k, s in enumerate(shown, start=1)],
                      fontsize=7.5, loc="lower left", framealpha=0.9, title="steps",
                      title_fontsize=8, handlelength=0.8, borderaxespad=0)

    # To scale: the body at the start and at a few step ends, and the net path.
    length = 2 * d * n_links
    poses = [(states[0], "start")]
    if ends:
        stride = max(1, math.ceil(len(ends) / (MAX_BODIES - 1)))
        chosen = ends[stride - 1::stride][:MAX_BODIES - 1]
        for e in chosen:
            s = min(states, key=lambda st: abs(st["t"] - e["t"]))
            poses.append((s, f"end of step {ends.index(e) + 1}"))
    all_x, all_y = list(nx), list(ny)
    for i, (s, _) in enumerate(poses):
        p = pose_of(s)
        bx, by = link_ends(p[0], p[1], p[2], s["joints"], d, body)
        colour = "tab:green" if i == 0 else "0.55"
        ax_scale.plot(bx, by, "-", color=colour, lw=1.0, alpha=0.6 if i else 0.8)
        ax_scale.plot(bx[0], by[0], "o", color=colour, ms=3)
        all_x += bx
        all_y += by
    ax_scale.plot([s["estimate"][0] for s in states], [s["estimate"][1] for s in states], "-",
                  color="tab:blue", lw=0.5, alpha=0.5)
    ax_scale.plot(nx, ny, "-", color=NET_COLOUR, lw=1.5)
    set_limits(ax_scale, all_x, all_y, 0.05)
    ax_scale.set_aspect("equal", adjustable="box")
    zx, zy = ax.get_xlim(), ax.get_ylim()
    ax_scale.add_patch(plt.Rectangle((zx[0], zy[0]), zx[1] - zx[0], zy[1] - zy[0], fill=False,
                                     ec="tab:blue", lw=0.8, ls=":"))
    ends_shown = ", ".join(lbl.replace("end of step ", "") for _, lbl in poses[1:])
    ax_scale.set_title(f"to scale: the body is {length:.3g} m long ({n_links} links of "
                       f"{2 * d:.3g} m), green at the start,\ngrey at the end of step"
                       f"{'s' if len(poses) > 2 else ''} {ends_shown} (head: dot); black: net "
                       "path, blue: raw path;\ndotted: the zoomed panel", fontsize=8)
    ax_scale.set_xlabel("x [m]", fontsize=8)
    ax_scale.tick_params(labelsize=7)
    ax_scale.grid(alpha=0.3)

    # The estimate's error.
    if have_truth:
        t = [s["t"] for s in states]
        pos = [math.hypot(s["estimate"][0] - s["truth"][0], s["estimate"][1] - s["truth"][1])
               for s in states]
        head = [abs(wrap(s["estimate"][2] - s["truth"][2])) for s in states]
        ax_err.plot(t, pos, lw=0.8, label="position |estimate - truth| [m]")
        ax_err.plot(t, head, lw=0.8, label="heading [rad]")
        for e in ends:
            ax_err.axvline(e["t"], color=STEP_COLOUR, lw=0.6, alpha=0.5)
        if ends:
            numbers = ax_err.secondary_xaxis("top")
            numbers.set_xticks([e["t"] for e in ends],
                               [str(k) for k in range(1, len(ends) + 1)])
            numbers.tick_params(labelsize=7, colors=STEP_COLOUR, length=2)
        ax_err.set_ylim(0, 1.4 * max(pos + head + [1e-3]))
        ax_err.legend(fontsize=7, loc="upper right", ncol=2, framealpha=0.9)
    else:
        ax_err.text(0.5, 0.5, "no ground truth (robot run)", ha="center",
                    transform=ax_err.transAxes)
    ax_err.set_xlabel("t [s]", fontsize=8)
    ax_err.set_title("estimate error against the truth (red: the step ends, numbered)",
                     fontsize=8, pad=14)
    ax_err.tick_params(labelsize=7)
    ax_err.grid(alpha=0.3)
    for k, ((x, y), off) in enumerate(zip(end_points, place_labels(ax, end_points)), start=1):
        ax.annotate(str(k), (x, y), textcoords="offset points", xytext=off, ha="center",
                    va="center", fontsize=8, color="white", fontweight="bold", zorder=7,
                    bbox=dict(boxstyle="circle,pad=0.25", fc=STEP_COLOUR, ec="none"),
                    arrowprops=dict(arrowstyle="-", color=STEP_COLOUR, lw=0.8, shrinkA=0,
                                    shrinkB=3))
    try:
        fig.savefig(out_path, dpi=100)
    except OSError as exc:
        sys.exit(f"plot_run.py: cannot write {out_path}: {exc.strerror}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: plot_run.py RUN.jsonl OUT.png")
    main(sys.argv[1], sys.argv[2])
