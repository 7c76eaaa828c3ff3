#!/usr/bin/python3
"""The paper's performance figure from a reloc-eval sweep: goal error against change ratio, one
series per scheme (and pair budget when several), log scale, the 2 m success line marked.

Reads DIR/results.csv, writes DIR/performance.png. Uses Debian's python3-matplotlib: run it with
/usr/bin/python3.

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
    print(f"plot_sweep: {folder / 'performance.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
