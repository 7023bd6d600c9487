#!/usr/bin/python3
"""Plots of sag_dem runs (Debian's python3-matplotlib; run with /usr/bin/python3).

  plot_dem.py DIR
      DIR/snapshot.png: the drum cross-section at the end of the run (DIR/snapshot.csv),
      particles drawn to scale and coloured by speed, the shell and lifter-top circles, and
      the dropping zone with its sub-bins (from DIR/summary.json).

  plot_dem.py --zone-figure OUT.png [--radius R] [--run DIR ...]
      The default dropping zone of a drum of radius R (default 3 m, the paper's drum) with
      the paper's §2 trajectories (detachment at cos a = w^2 R / g, parabola to the shell)
      for w = 1.28 ... 1.64 rad/s, optionally over the final particles of sag_dem runs.

Frame: drum axis z, gravity -y, w > 0 counter-clockwise seen from +z (the shoulder is upper
right, the toe lower left), as everywhere in sagmill.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

G = 9.80665  # standard gravity: analytic::kStandardGravity, the DEM's default gravity
# The shipped default zone (data/sag_dem.toml [probes.dropping_zone]), fractions of R.
DEFAULT_ZONE = {"x_min": -0.85, "x_max": 0.35, "y_min": -0.55, "y_max": 0.15, "r_max": 0.92,
                "bins": 12}


def read_rows(path):
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def provenance(path):
    with open(path) as f:
        first = f.readline().strip()
    return first[2:] if first.startswith("# ") else ""


def zone_outline(z, radius, n=200):
    """The rectangle clipped to the disc r <= r_max R, as a polygon (metres)."""
    x0, x1 = z["x_min"] * radius, z["x_max"] * radius
    y0, y1 = z["y_min"] * radius, z["y_max"] * radius
    rm = z["r_max"] * radius
    pts = []
    # Walk the rectangle's boundary finely and pull points outside the disc onto it.
    edges = [((x0, y0), (x1, y0)), ((x1, y0), (x1, y1)), ((x1, y1), (x0, y1)),
             ((x0, y1), (x0, y0))]
    for (ax, ay), (bx, by) in edges:
        for k in range(n):
            t = k / n
            x, y = ax + t * (bx - ax), ay + t * (by - ay)
            r = math.hypot(x, y)
            if r > rm:
                x, y = x * rm / r, y * rm / r
            pts.append((x, y))
    return pts


def draw_zone(ax, z, radius, label="dropping zone"):
    ax.add_patch(Polygon(zone_outline(z, radius), closed=True, fill=False, ec="crimson", lw=1.6,
                         label=label))
    w = (z["x_max"] - z["x_min"]) / z["bins"]
    rm = z["r_max"] * radius
    for b in range(1, z["bins"]):
        x = (z["x_min"] + b * w) * radius
        ylo, yhi = z["y_min"] * radius, z["y_max"] * radius
        if abs(x) < rm:
            h = math.sqrt(rm * rm - x * x)
            ylo, yhi = max(ylo, -h), min(yhi, h)
            if ylo < yhi:
                ax.plot([x, x], [ylo, yhi], color="crimson", lw=0.5, alpha=0.6)


def draw_drum(ax, radius, inner=None):
    ax.add_patch(Circle((0, 0), radius, fill=False, ec="black", lw=1.2))
    if inner and inner < radius:
        ax.add_patch(Circle((0, 0), inner, fill=False, ec="grey", lw=0.6, ls="--"))


def draw_particles(ax, rows, fig):
    xs = [float(r["x_m"]) for r in rows]
    ys = [float(r["y_m"]) for r in rows]
    sp = [float(r["speed_m_s"]) for r in rows]
    d = [2.0 * float(r["radius_m"]) for r in rows]
    col = EllipseCollection(d, d, [0.0] * len(d), units="xy", offsets=list(zip(xs, ys)),
                            offset_transform=ax.transData, cmap="viridis", alpha=0.8)
    col.set_array(sp)
    ax.add_collection(col)
    fig.colorbar(col, ax=ax, label="speed (m/s)", shrink=0.8)


def trajectory(radius, omega):
    """The paper's §2 path in sagmill's frame: detach at (R sin a, R cos a), fly to the shell."""
    ca = omega * omega * radius / G
    a = math.acos(ca)
    x0, y0 = radius * math.sin(a), radius * math.cos(a)
    v = omega * radius
    vx, vy = -v * math.cos(a), v * math.sin(a)
    pts = [(x0, y0)]
    t, dt = 0.0, 1e-3
    while True:
        t += dt
        x, y = x0 + vx * t, y0 + vy * t - 0.5 * G * t * t
        if x * x + y * y >= radius * radius and t > 0.05:
            break
        pts.append((x, y))
    return pts


def snapshot(out_dir):
    with open(os.path.join(out_dir, "summary.json")) as f:
        s = json.load(f)
    rows = read_rows(os.path.join(out_dir, "snapshot.csv"))
    radius = s["drum"]["radius_m"]
    z = s["probes"]["dropping_zone"]["region_r"]
    fig, ax = plt.subplots(figsize=(7.2, 6.4))
    draw_drum(ax, radius, s["drum"].get("inner_radius_m"))
    draw_particles(ax, rows, fig)
    draw_zone(ax, z, radius)
    nz = s["probes"]["dropping_zone"]["nz_all"]
    w = s["speed"]["final_omega_rad_s"]
    ax.set_title("t = %.2f s, $\\omega$ = %.3f rad/s (%.0f %% of critical), NZ = %.1f $\\pm$ %.1f"
                 % (s["simulation"]["rotation_time_s"], w,
                    100 * s["speed"]["fraction_of_critical"], nz["mean"], nz["standard_error"]),
                 fontsize=9)
    finish(ax, fig, radius, provenance(os.path.join(out_dir, "snapshot.csv")) +
           " | plot_dem.py; axis z toward the viewer, gravity -y, rotation counter-clockwise",
           os.path.join(out_dir, "snapshot.png"))


def zone_figure(out, radius, runs):
    fig, ax = plt.subplots(figsize=(7.2, 6.4))
    draw_drum(ax, radius, radius - 0.15 if radius == 3.0 else None)
    for d in runs:
        rows = read_rows(os.path.join(d, "snapshot.csv"))
        ax.scatter([float(r["x_m"]) for r in rows], [float(r["y_m"]) for r in rows], s=1.5,
                   color="grey", alpha=0.5, label="final particles, " + os.path.basename(d))
    cmap = plt.get_cmap("plasma")
    speeds = [1.28, 1.37, 1.46, 1.55, 1.64]
    for k, w in enumerate(speeds):
        pts = trajectory(radius * (1.0 if radius != 3.0 else 1.0), w * math.sqrt(3.0 / radius))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=cmap(k / len(speeds)), lw=1.2,
                label="§2 path, $\\omega$ = %.2f rad/s" % (w * math.sqrt(3.0 / radius)))
    draw_zone(ax, DEFAULT_ZONE, radius, label="default dropping zone (12 sub-bins)")
    ax.annotate("shoulder", (0.55 * radius, 0.55 * radius), fontsize=8)
    ax.annotate("toe", (-0.75 * radius, -0.72 * radius), fontsize=8)
    ax.annotate("rotation", xy=(0.72 * radius, -0.62 * radius), xytext=(0.25 * radius, -0.9 * radius),
                arrowprops={"arrowstyle": "->"}, fontsize=8)
    finish(ax, fig, radius, "sagmill scripts/plot_dem.py --zone-figure; drum radius %.3g m; "
           "zone in fractions of R: x %.2f..%.2f, y %.2f..%.2f, r <= %.2f" %
           (radius, DEFAULT_ZONE["x_min"], DEFAULT_ZONE["x_max"], DEFAULT_ZONE["y_min"],
            DEFAULT_ZONE["y_max"], DEFAULT_ZONE["r_max"]), out)


def finish(ax, fig, radius, footer, out):
    ax.set_xlim(-1.08 * radius, 1.08 * radius)
    ax.set_ylim(-1.08 * radius, 1.08 * radius)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend(loc="upper left", fontsize=7)
    fig.text(0.01, 0.005, footer, fontsize=6, color="dimgray")
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, out)  # atomic: never a half-written PNG
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("dir", nargs="?", help="a sag_dem output folder")
    ap.add_argument("--zone-figure", metavar="OUT.png")
    ap.add_argument("--radius", type=float, default=3.0)
    ap.add_argument("--run", action="append", default=[], help="sag_dem output folder to overlay")
    a = ap.parse_args()
    if a.zone_figure:
        zone_figure(a.zone_figure, a.radius, a.run)
    elif a.dir:
        snapshot(a.dir)
    else:
        ap.error("give a sag_dem output folder or --zone-figure OUT.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
