#!/usr/bin/env python3
"""Draws a results folder's figures with matplotlib, as PNG and SVG.

Usage: coop_plots.py PLOTS_DIR [PLOTS_DIR ...]
       coop_plots.py --check        (exits 3 naming the package if matplotlib is missing)

The C++ tools (sim/trial/src/plots.cpp) write the data: PLOTS_DIR/data/figures.csv names each
figure (kind, output stem, title, data files, axis labels) and the CSVs beside it hold the
numbers. This script only draws: one process per call, however many figures or folders, so
matplotlib is imported once (about 1-2 s). Every figure is PNG_SIZE pixels and an SVG whose
text stays text (searchable, editable in a paper).
"""
import csv
import math
import os
import sys

PNG_DPI = 100
FIG_SIZE_IN = (10.0, 7.0)  # 1000 x 700 pixels at PNG_DPI (docs/experiments.md)
MISSING_EXIT = 3


def need_matplotlib():
    try:
        import matplotlib
    except ImportError:
        sys.stderr.write(
            "coop_plots.py: matplotlib is missing for %s: install the Debian package "
            "python3-matplotlib (tools/install-deps.sh)\n" % sys.executable)
        sys.exit(MISSING_EXIT)
    matplotlib.use("Agg")
    matplotlib.rcParams.update({
        "svg.fonttype": "none",  # text as <text>, not outlines
        "svg.hashsalt": "coop-transport",  # stable ids: the same data gives the same SVG
        "font.size": 10,
        "legend.fontsize": 8,
    })
    # Figures without pyplot: no figure manager, and a tenth of a second less per figure.
    import matplotlib.figure
    return matplotlib


def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def num(text):
    return float(text) if text not in ("", None) else math.nan


def rect_corners(x, y, theta, size_x, size_y):
    c, s = math.cos(theta), math.sin(theta)
    pts = []
    for dx, dy in ((size_x / 2, size_y / 2), (-size_x / 2, size_y / 2),
                   (-size_x / 2, -size_y / 2), (size_x / 2, -size_y / 2)):
        pts.append((x + c * dx - s * dy, y + s * dx + c * dy))
    return pts


def draw_scene(ax, trials):
    """Arena outline, every distinct start box and goal, to scale in floor metres."""
    from matplotlib.patches import Polygon, Rectangle
    first = trials[0]
    w, l = num(first["arena_w_m"]), num(first["arena_l_m"])
    if not (w > 0 and l > 0):
        w = l = 4.0
    ax.add_patch(Rectangle((0, 0), w, l, fill=False, edgecolor="black", linewidth=1.5,
                           label="arena"))
    seen_box, seen_goal = set(), set()
    for t in trials:
        box = (t["box_x_m"], t["box_y_m"], t["box_theta_rad"])
        if box not in seen_box:
            ax.add_patch(Polygon(
                rect_corners(num(t["box_x_m"]), num(t["box_y_m"]), num(t["box_theta_rad"]),
                             num(t["box_size_x_m"]), num(t["box_size_y_m"])),
                closed=True, fill=False, edgecolor="0.45", linestyle="--", linewidth=1,
                label="box at start" if not seen_box else None))
            seen_box.add(box)
        goal = (t["goal_x_m"], t["goal_y_m"], t["goal_theta_rad"])
        if goal not in seen_goal:
            ax.add_patch(Polygon(
                rect_corners(num(t["goal_x_m"]), num(t["goal_y_m"]), num(t["goal_theta_rad"]),
                             num(t["goal_size_x_m"]), num(t["goal_size_y_m"])),
                closed=True, facecolor=(0.16, 0.67, 0.16, 0.35), edgecolor=(0.1, 0.5, 0.1),
                label="goal" if not seen_goal else None))
            seen_goal.add(goal)
    margin = 0.03 * max(w, l)
    ax.set_xlim(-margin, w + margin)
    ax.set_ylim(-margin, l + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="0.9", linewidth=0.6)


def paths_by(rows):
    """{(trial, body): ([x], [y])} in file order."""
    out = {}
    for r in rows:
        xs, ys = out.setdefault((r["trial"], r["body"]), ([], []))
        xs.append(num(r["x_m"]))
        ys.append(num(r["y_m"]))
    return out


def legend_outside(ax, handles=None):
    n = len(ax.get_legend_handles_labels()[0]) if handles is None else len(handles)
    kw = dict(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
              ncol=1 if n <= 26 else 2, frameon=False)
    if handles is not None:
        kw["handles"] = handles
    ax.legend(**kw)


def trial_label(t):
    return "trial %s (%s)" % (t["trial"], t["outcome"])


def box_paths(ax, spec, folder, mpl):
    trials = read_csv(os.path.join(folder, spec["trials"]))
    paths = paths_by(read_csv(os.path.join(folder, spec["paths"])))
    draw_scene(ax, trials)
    for t in trials:
        xs, ys = paths.get((t["trial"], "box"), ([], []))
        ax.plot(xs, ys, color=t["colour"], linewidth=1.4, label=trial_label(t))
        if xs:
            ax.plot(xs[:1], ys[:1], "o", color=t["colour"], markersize=4)
            ok = t["outcome"] == "success"
            ax.plot(xs[-1:], ys[-1:], "D" if ok else "X", color=t["colour"] if ok else "red",
                    markersize=5 if ok else 7)
    from matplotlib.lines import Line2D
    handles, _ = ax.get_legend_handles_labels()
    handles += [Line2D([], [], marker="o", color="0.3", linestyle="", label="start"),
                Line2D([], [], marker="D", color="0.3", linestyle="", label="end (success)"),
                Line2D([], [], marker="X", color="red", linestyle="", label="end (failed)")]
    legend_outside(ax, handles)


def robot_paths(ax, spec, folder, mpl):
    trials = read_csv(os.path.join(folder, spec["trials"]))
    paths = paths_by(read_csv(os.path.join(folder, spec["paths"])))
    draw_scene(ax, trials)
    from matplotlib.lines import Line2D
    styles = ["-", "--", ":", "-."]
    robots = sorted({body for (_, body) in paths if body != "box"})
    for t in trials:
        for k, body in enumerate(robots):
            xs, ys = paths.get((t["trial"], body), ([], []))
            ax.plot(xs, ys, color=t["colour"], linestyle=styles[k % len(styles)], linewidth=1.0,
                    label=trial_label(t) if k == 0 else None)
            if xs:
                ax.plot(xs[:1], ys[:1], "o", color=t["colour"], markersize=4)
                ax.plot(xs[-1:], ys[-1:], "x", color=t["colour"], markersize=6)
    handles, _ = ax.get_legend_handles_labels()
    for k, body in enumerate(robots):
        handles.append(Line2D([], [], color="0.3", linestyle=styles[k % len(styles)],
                              label=body.replace("robot", "robot ")))
    handles += [Line2D([], [], marker="o", color="0.3", linestyle="", label="robot start"),
                Line2D([], [], marker="x", color="0.3", linestyle="", label="robot end")]
    legend_outside(ax, handles)


def histogram(ax, spec, folder, mpl):
    trials = read_csv(os.path.join(folder, spec["trials"]))
    column = spec["column"]
    values = [num(t[column]) for t in trials if t["outcome"] == "success"]
    values = [v for v in values if math.isfinite(v)]
    bins = 8
    lo, hi = (min(values), max(values)) if values else (0.0, 1.0)
    if hi - lo < 1e-9:
        lo, hi = lo - 0.5, hi + 0.5
    width = (hi - lo) / bins
    edges = [lo + width * b for b in range(bins + 1)]
    counts, _, _ = ax.hist(values, bins=edges, color="#3277b4", edgecolor="black",
                           label="successful trials (n = %d)" % len(values))
    for c, a, b in zip(counts, edges[:-1], edges[1:]):
        ax.annotate("%d" % c, ((a + b) / 2, c), ha="center", va="bottom", fontsize=8,
                    xytext=(0, 2), textcoords="offset points")
    ax.set_xticks(edges)
    decimals = max(0, math.ceil(-math.log10(width)) + 1)  # enough to tell the edges apart
    ax.set_xticklabels(["%.*f" % (decimals, e) for e in edges])
    ax.tick_params(axis="x", labelrotation=45)
    ax.set_ylim(0, max(1, max(counts) if len(counts) else 1) * 1.15)
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel(spec["x_label"])
    ax.set_ylabel(spec["y_label"])
    ax.text(0.99, 0.98, "%d bins, bin width %.3g %s" % (bins, width, spec["unit"]),
            transform=ax.transAxes, ha="right", va="top")
    ax.legend(loc="upper left", frameon=False)


def sweep(ax, spec, folder, mpl):
    rows = [r for r in read_csv(os.path.join(folder, spec["paths"]))
            if r["metric"] == spec["column"]]
    series = []
    for r in rows:
        if r["series"] not in series:
            series.append(r["series"])
    texts = []
    for r in rows:
        if r["x_text"] not in texts:
            texts.append(r["x_text"])
    numeric = all(r["x_value"] != "" for r in rows)
    if numeric:
        values = sorted({num(r["x_value"]) for r in rows})
        gaps = [b - a for a, b in zip(values, values[1:]) if b > a]
        step = min(gaps) if gaps else 1.0
    else:
        step = 1.0
    colours = mpl.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, name in enumerate(series):
        # Series side by side around each point so their bars do not hide each other.
        dx = 0.0 if len(series) == 1 else 0.12 * step * (k / (len(series) - 1) - 0.5)
        pts = []
        for r in rows:
            if r["series"] != name or not math.isfinite(num(r["mean"])):
                continue
            x = num(r["x_value"]) if numeric else texts.index(r["x_text"])
            pts.append((x + dx, num(r["mean"]), num(r["sd"]), num(r["success_rate"])))
        pts.sort()
        colour = colours[k % len(colours)]
        xs = [p[0] for p in pts]
        ms = [p[1] for p in pts]
        sds = [p[2] if math.isfinite(p[2]) else 0.0 for p in pts]
        ax.errorbar(xs, ms, yerr=sds, color=colour, marker="o", capsize=4, linewidth=1.2,
                    label=name)
        for x, m, _, rate in pts:
            if math.isfinite(rate):
                ax.annotate("%.0f%%" % (100 * rate), (x, m), xytext=(5, 5),
                            textcoords="offset points", fontsize=8, color=colour)
    if not numeric:
        ax.set_xticks(range(len(texts)))
        ax.set_xticklabels(texts, rotation=30, ha="right")
        ax.set_xlim(-0.5, len(texts) - 0.5)
    ax.set_xlabel(spec["x_label"])
    ax.set_ylabel(spec["y_label"])
    ax.grid(True, color="0.9", linewidth=0.6)
    ax.text(0.0, -0.16 if not numeric else -0.11,
            "mean \u00b1 SD over successful trials; % = success rate", transform=ax.transAxes,
            fontsize=8)
    legend_outside(ax)


KINDS = {"box_paths": box_paths, "robot_paths": robot_paths, "histogram": histogram,
         "sweep": sweep}


def up_to_date(plots_dir, data, spec):
    """Both files newer than the figure's data, the figure list and this script: a resumed batch
    or sweep that ran nothing new draws nothing (the C++ side rewrites only changed data)."""
    deps = [os.path.join(data, "figures.csv"), os.path.abspath(__file__)]
    deps += [os.path.join(data, spec[k]) for k in ("trials", "paths") if spec[k]]
    newest = max(os.stat(p).st_mtime_ns for p in deps)
    for ext in ("png", "svg"):
        out = os.path.join(plots_dir, spec["out"] + "." + ext)
        if not os.path.exists(out) or os.stat(out).st_mtime_ns <= newest:
            return False
    return True


class Matplotlib:
    """matplotlib, imported at the first figure that needs drawing (the import is most of the
    cost)."""
    module = None

    def get(self):
        if self.module is None:
            self.module = need_matplotlib()
        return self.module


def draw_folder(mpl, plots_dir):
    data = os.path.join(plots_dir, "data")
    written = []
    for spec in read_csv(os.path.join(data, "figures.csv")):
        if spec["kind"] not in KINDS:
            raise ValueError("%s: unknown figure kind %r" % (os.path.join(data, "figures.csv"),
                                                             spec["kind"]))
        if up_to_date(plots_dir, data, spec):
            continue
        m = mpl.get()
        fig = m.figure.Figure(figsize=FIG_SIZE_IN, dpi=PNG_DPI)
        ax = fig.add_subplot()
        KINDS[spec["kind"]](ax, spec, data, m)
        ax.set_title(spec["title"], y=1.01)  # a fixed place: matplotlib skips its search for one
        # Fixed margins (not bbox "tight"): every PNG is exactly the documented size.
        # The histogram's legend is inside its axes; the others' is on the right.
        right = 0.95 if spec["kind"] == "histogram" else 0.74
        fig.subplots_adjust(left=0.08, right=right, top=0.93, bottom=0.15)
        for ext in ("png", "svg"):
            path = os.path.join(plots_dir, spec["out"] + "." + ext)
            if ext == "svg":
                fig.savefig(path, metadata={"Date": None})
            else:  # light compression: a third of the PNG time, files a little larger
                fig.savefig(path, dpi=PNG_DPI, pil_kwargs={"compress_level": 1})
            written.append(path)
    return written


def main(argv):
    if len(argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    if argv[1] == "--check":
        need_matplotlib()
        return 0
    mpl = Matplotlib()
    for plots_dir in argv[1:]:
        for path in draw_folder(mpl, plots_dir):
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
