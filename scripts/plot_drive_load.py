#!/usr/bin/python3
"""The drive under the DEM's load: the torque-speed curve the motor met and its response.

Usage (Debian's python3-matplotlib; run with /usr/bin/python3):
    build/apps/sag_control run data/scenarios/mill-dem-comparison.toml --out out/drive --force
    /usr/bin/python3 scripts/plot_drive_load.py out/drive/mill-dem-comparison_metrics.json \
        --out docs/images/drive_dem_start.png

Draws, from the run's metrics JSON, its CSV time series and the DEM table it names:
  (a) the mill's torque against its speed: the sweep's points (full drum) with ±1 standard
      error, and the load the run integrated (torque_load_n_m referred back to the mill,
      T_mill = n eta T_motor while driving) along the speeds it passed;
  (b) the motor speed of every controller against time, with the target;
  (c) the q-axis current against time, with the motor's current limit.
The footer carries the generator and config hash of the run.
"""
import argparse
import csv
import json
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(rows)
    return [row for row in reader]


def column(rows, name):
    return [float(r[name]) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("metrics", help="<scenario>_metrics.json of sag_control run --out")
    ap.add_argument("--out", required=True, help="PNG to write")
    args = ap.parse_args()
    doc = json.load(open(args.metrics))
    folder = os.path.dirname(os.path.abspath(args.metrics))
    sc = doc["scenario"]
    dem = sc["load"].get("dem")
    if not dem:
        sys.exit("%s: the scenario's load is not a DEM load" % args.metrics)
    n, eta = sc["gear"]["ratio"], sc["gear"]["efficiency"]
    table_path = dem["file"]
    if not os.path.exists(table_path):
        sys.exit("%s: the DEM table %s is not there (run from the source tree)" % (args.metrics, table_path))
    pts = [r for r in read_csv(table_path)
           if float(r["size_mm"]) == dem["size_mm"] and float(r["number"]) == dem["number"]
           and r["torque_full_kn_m"] != ""]

    fig, (ax, axw, axi) = plt.subplots(3, 1, figsize=(7, 9),
                                       gridspec_kw={"height_ratios": [2.2, 2, 1.3]})
    ax.errorbar(column(pts, "omega_rad_s"), column(pts, "torque_full_kn_m"),
                yerr=column(pts, "torque_full_kn_m_err"), fmt="o", ms=3, capsize=2, color="k",
                label="DEM, full drum (%s), ±1 s.e." % os.path.basename(table_path))
    series = {}
    for run in doc["runs"]:
        path = run.get("csv")
        if not path:
            continue
        if not os.path.exists(path):
            path = os.path.join(folder, os.path.basename(path))
        series[run["controller"]] = (run, read_csv(path))
    if not series:
        sys.exit("%s: no CSV time series listed; run sag_control with --out" % args.metrics)
    first = next(iter(series.values()))[1]
    w_mill = [float(r["omega_m_rad_s"]) / n for r in first]
    t_mill = [float(r["torque_load_n_m"]) * n * eta / 1e3 for r in first]
    ax.plot(w_mill, t_mill, "-", color="C3", lw=1.5,
            label="the load the run integrated (%s, T_mill = n η T_motor)" % dem["interpolation"])
    w0_mill = sc["target"]["target_speed_rad_s"] / n
    ax.axvline(w0_mill, color="0.5", ls=":", lw=1)
    ax.text(w0_mill, ax.get_ylim()[0], " target %.4g rad/s" % w0_mill, fontsize=7, va="bottom")
    ax.set_xlabel("mill speed (rad/s)")
    ax.set_ylabel("mill torque (kN m)")
    ax.set_title("(a) the mill's torque against its speed, %g mm × %d" % (dem["size_mm"], dem["number"]),
                 fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)

    for ctl, (run, rows) in series.items():
        st = run.get("settling_time_s")
        label = ctl + (" (2%% band at %.3f s)" % st if st is not None else "")
        axw.plot(column(rows, "t_s"), column(rows, "speed_rad_s"), lw=1.2, label=label)
        axi.plot(column(rows, "t_s"), column(rows, "iq_a"), lw=1.0, label=ctl)
    axw.axhline(sc["target"]["target_speed_rad_s"], color="k", ls="--", lw=0.8, label="target n V_op")
    axw.set_ylabel("motor speed (rad/s)")
    axw.set_title("(b) speed; J = %.5g kg m² at the motor shaft" % sc["motor"]["inertia_kg_m2"], fontsize=9)
    axw.legend(fontsize=7)
    axw.grid(alpha=0.3)
    axi.axhline(sc["motor"]["current_limit_a"], color="k", ls=":", lw=0.8, label="current limit")
    axi.set_xlabel("time (s)")
    axi.set_ylabel("i_q (A)")
    axi.set_title("(c) q-axis current", fontsize=9)
    axi.legend(fontsize=7)
    axi.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0.02, 1, 1))
    gen = doc["generator"]
    text = "%s %s (%s) %s" % (gen["tool"], gen["version"], gen["git_revision"], gen["config_hash"])
    fig.text(0.01, 0.005, text, fontsize=6, color="0.4")
    out_dir = os.path.dirname(os.path.abspath(args.out))
    os.makedirs(out_dir, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=out_dir, suffix=".png")
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110, metadata={"Software": text})
        os.replace(tmp, args.out)
    except BaseException:
        os.unlink(tmp)
        raise
    print(args.out)


if __name__ == "__main__":
    main()
