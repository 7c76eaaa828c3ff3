#!/usr/bin/python3
"""The paper's performance figure from a reloc-eval sweep: goal error against change ratio, one
series per scheme (and pair budget when several), log scale, the 2 m success line marked. With
several pair budgets, also the break point against N_p (breakpoint_np.png): the largest change
ratio up to which a scheme succeeds on at least 90 % of the runs at every ratio swept.

Reads DIR/results.csv, writes DIR/performance.png (and DIR/breakpoint_np.png). Uses Debian's
python3-matplotlib: run it with /usr/bin/python3.

  plot_sweep.py DIR
"""

import csv
import pathlib
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = pathlib.Path(sys.argv[1])
    try:
        with open(folder / "results.csv") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_sweep: {e}", file=sys.stderr)
        return 1
    nps = sorted({r["np"] for r in rows}, key=int)
    series = {}
    for r in rows:
        label = r["scheme"] + (f", N_p {r['np']}" if len(nps) > 1 else "")
        error = float(r["goal_error_m"])
        # No estimate at the goal: drawn at the top of the axis.
        series.setdefault(label, {}).setdefault(float(r["change_ratio"]), []).append(
            error if error >= 0 else 1e3)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, by_ratio in sorted(series.items()):
        ratios = sorted(by_ratio)
        ax.plot(ratios, [statistics.median(by_ratio[x]) for x in ratios], "o-", markersize=3,
                linewidth=1, label=label)
    ax.axhline(2.0, color="black", linestyle="--", linewidth=1, label="2 m (success)")
    ax.set_yscale("log")
    ax.set_ylim(1e-3, 2e3)
    ax.set_xlabel("change ratio")
    seeds = len({r["seed"] for r in rows})
    ax.set_ylabel("goal error [m]" + (f" (median of {seeds} seeds)" if seeds > 1 else ""))
    ax.set_title("relocation error at the goal against change ratio")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", linewidth=0.3)
    fig.tight_layout()
    fig.savefig(folder / "performance.png", dpi=120)
    plt.close(fig)
    print(f"plot_sweep: {folder / 'performance.png'}")
    if len(nps) > 1:
        plot_break_points(folder, rows, nps)
    return 0


def break_point(rows):
    """The largest ratio up to which >= 90 % of the runs at every ratio succeed (None: none)."""
    by_ratio = {}
    for r in rows:
        error = float(r["goal_error_m"])
        by_ratio.setdefault(float(r["change_ratio"]), []).append(0 <= error < 2.0)
    best = None
    for ratio in sorted(by_ratio):
        runs = by_ratio[ratio]
        if sum(runs) < 0.9 * len(runs):
            break
        best = ratio
    return best


def plot_break_points(folder, rows, nps):
    fig, ax = plt.subplots(figsize=(7, 4))
    for scheme in sorted({r["scheme"] for r in rows}):
        xs, ys, costs = [], [], []
        for np_ in nps:
            subset = [r for r in rows if r["scheme"] == scheme and r["np"] == np_]
            point = break_point(subset)
            if point is None:
                continue
            xs.append(int(np_))
            ys.append(100 * point)
            costs.append(statistics.median(float(r["mean_ransac_ms"]) for r in subset))
        ax.plot(xs, ys, "o-", label=scheme)
        for x, y, c in zip(xs, ys, costs):
            ax.annotate(f"{c:.1f} ms", (x, y), textcoords="offset points", xytext=(4, -12),
                        fontsize=7)
    ax.axhline(58, color="black", linestyle="--", linewidth=1, label="paper's hybrid: 58 %")
    ax.set_xscale("log")
    ax.set_xlabel("pairs per viewpoint N_p (labels: mean relocator ms per viewpoint)")
    ax.set_ylabel("break point [% change]")
    ax.set_title("break point against the pair budget")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", linewidth=0.3)
    fig.tight_layout()
    fig.savefig(folder / "breakpoint_np.png", dpi=120)
    plt.close(fig)
    print(f"plot_sweep: {folder / 'breakpoint_np.png'}")


if __name__ == "__main__":
    sys.exit(main())
