#!/usr/bin/python3
"""Pictures of one run from its record folder (scripts/demo writes it): run.png (the mapped area,
the map's landmarks, those that have changed since, the true trajectory and each scheme's
estimated one), fig4.png (features and hypotheses against viewpoint: the paper's Fig. 4) and
fig6.png (pairs drawn per preference group at one viewpoint: the paper's Fig. 6).

Reads DIR/viewpoints.csv (evaluator), DIR/map.csv and DIR/world.json (sensor-simulator
--describe --map-csv). Uses Debian's python3-matplotlib: run it with /usr/bin/python3.

  plot_run.py DIR [--fig6-viewpoint SEQ]
"""

import argparse
import csv
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"hybrid": "tab:red", "depth-first": "tab:blue", "breadth-first": "tab:green",
           "exhaustive": "tab:purple"}


def load_rows(path):
    by_scheme = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            by_scheme.setdefault(row["scheme"], []).append(row)
    for rows in by_scheme.values():
        rows.sort(key=lambda r: int(r["seq"]))
    return by_scheme


def plot_run_picture(out, by_scheme, world, map_rows):
    fig, ax = plt.subplots(figsize=(7, 10))
    x0, y0, x1, y1 = world["mapped_area"]
    ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.92", zorder=0,
                               label="mapped area"))
    kept = [(float(r["x_m"]), float(r["y_m"])) for r in map_rows if r["changed"] == "0"]
    moved = [(float(r["x_m"]), float(r["y_m"])) for r in map_rows if r["changed"] == "1"]
    if kept:
        ax.scatter(*zip(*kept), s=2, color="0.35", label="map landmarks (unchanged)")
    if moved:
        ax.scatter(*zip(*moved), s=4, marker="x", linewidths=0.5, color="tab:orange",
                   label="map landmarks since moved")
    any_rows = next(iter(by_scheme.values()))
    ax.plot([float(r["true_x_m"]) for r in any_rows], [float(r["true_y_m"]) for r in any_rows],
            color="black", linewidth=2, label="true trajectory")
    for scheme, rows in by_scheme.items():
        valid = [r for r in rows if r["valid"] == "1"]
        ax.scatter([float(r["x_m"]) for r in valid], [float(r["y_m"]) for r in valid], s=4,
                   color=COLOURS.get(scheme, None), label=f"{scheme} estimate")
    # The trajectory's neighbourhood (and the mapped area when it is of the trajectory's size,
    # as in a room), not the whole world.
    xs = [float(r["true_x_m"]) for r in any_rows]
    ys = [float(r["true_y_m"]) for r in any_rows]
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    extent = max(hi_x - lo_x, hi_y - lo_y, 1.0)
    if x1 - x0 <= 2 * extent and y1 - y0 <= 2 * extent:
        lo_x, hi_x, lo_y, hi_y = min(lo_x, x0), max(hi_x, x1), min(lo_y, y0), max(hi_y, y1)
    margin = max(0.5, 0.1 * extent)
    half = max((hi_x - lo_x) / 2 + margin, 0.3 * (hi_y - lo_y + 2 * margin))
    centre = (lo_x + hi_x) / 2
    ax.set_xlim(centre - half, centre + half)
    ax.set_ylim(lo_y - margin, hi_y + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"scenario {world['scenario']}, change ratio {world['change_ratio']}, "
                 f"seed {world['seed']}")
    ax.legend(loc="upper right", fontsize=7, markerscale=3)
    fig.tight_layout()
    fig.savefig(out / "run.png", dpi=120)
    plt.close(fig)


def plot_fig4(out, by_scheme):
    scheme = "hybrid" if "hybrid" in by_scheme else next(iter(by_scheme))
    rows = by_scheme[scheme]
    seq = [int(r["seq"]) for r in rows]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(seq, [int(r["hypotheses"]) for r in rows], label="hypotheses", color="tab:red")
    ax.set_xlabel("viewpoint")
    ax.set_ylabel("hypotheses")
    ax2 = ax.twinx()
    ax2.plot(seq, [int(r["features"]) for r in rows], label="features", color="tab:blue")
    ax2.set_ylabel("features")
    ax.set_title(f"features and hypotheses against viewpoint ({scheme})")
    fig.legend(loc="upper left", bbox_to_anchor=(0.12, 0.88))
    fig.tight_layout()
    fig.savefig(out / "fig4.png", dpi=120)
    plt.close(fig)


def plot_fig6(out, by_scheme, seq_wanted):
    rows = by_scheme.get("hybrid")
    if not rows:
        return None
    with_draws = [r for r in rows if r["group_draws"] and sum(map(int, r["group_draws"].split(";")))]
    if not with_draws:
        return None
    if seq_wanted is None:
        # The first viewpoint where the top group holds hypotheses and the best is relocated (else
        # the middle of the run): where diversification and intensification both show.
        relocated = [r for r in with_draws if r["state"] == "relocated"]
        row = relocated[0] if relocated else with_draws[len(with_draws) // 2]
    else:
        row = min(with_draws, key=lambda r: abs(int(r["seq"]) - seq_wanted))
    draws = list(map(int, row["group_draws"].split(";")))
    sizes = list(map(int, row["group_sizes"].split(";")))
    fig, ax = plt.subplots(figsize=(7, 4))
    groups = range(len(draws))
    ax.bar(groups, draws, color="tab:red", label="pairs drawn n'(i)")
    ax.set_xlabel("preference group i (floor(10 r_h))")
    ax.set_ylabel("pairs drawn at this viewpoint")
    ax.set_xticks(list(groups))
    ax2 = ax.twinx()
    ax2.plot(groups, sizes, "o-", color="tab:blue", label="hypotheses in group n(i)")
    ax2.set_yscale("symlog")
    ax2.set_ylabel("hypotheses in group")
    ax.set_title(f"hybrid, viewpoint {row['seq']}: {sum(draws)} pairs")
    fig.legend(loc="upper center", bbox_to_anchor=(0.5, 0.85))
    fig.tight_layout()
    fig.savefig(out / "fig6.png", dpi=120)
    plt.close(fig)
    return int(row["seq"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir", type=pathlib.Path)
    parser.add_argument("--fig6-viewpoint", type=int, default=None)
    args = parser.parse_args()
    try:
        by_scheme = load_rows(args.dir / "viewpoints.csv")
        world = json.loads((args.dir / "world.json").read_text())
        with open(args.dir / "map.csv") as f:
            map_rows = list(csv.DictReader(f))
    except (OSError, ValueError, KeyError) as e:
        print(f"plot_run: {e}", file=sys.stderr)
        return 1
    if not by_scheme:
        print("plot_run: no viewpoints recorded", file=sys.stderr)
        return 1
    plot_run_picture(args.dir, by_scheme, world, map_rows)
    plot_fig4(args.dir, by_scheme)
    seq = plot_fig6(args.dir, by_scheme, args.fig6_viewpoint)
    made = "run.png, fig4.png" + (f", fig6.png (viewpoint {seq})" if seq else "")
    print(f"plot_run: {made} in {args.dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
