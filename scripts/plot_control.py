#!/usr/bin/python3
"""Plots of sag_control runs in the style of the paper's Figs. 11-16.

Usage (Debian's python3-matplotlib; run with /usr/bin/python3):
    for f in data/scenarios/paper-*.toml; do build/apps/sag_control run "$f" --out out/control; done
    /usr/bin/python3 scripts/plot_control.py out/control [--out out/control/plots]

For every <scenario>_metrics.json in the folder it draws
  <scenario>_speed.png   speed of every controller against time, the target, and i_q
                         (Figs. 11-14; the comparison scenario gives Fig. 16),
  <scenario>_steady.png  the speed over the steady window, the chattering of Fig. 15.
Each figure carries the generator and config hash of the run in its footer and metadata.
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


def read_series(path):
    """Columns of a sag_control CSV (comment lines starting with '#' skipped)."""
    with open(path, newline="") as f:
        rows = [line for line in f if not line.startswith("#")]
    reader = csv.DictReader(rows)
    cols = {name: [] for name in reader.fieldnames}
    for row in reader:
        for name in reader.fieldnames:
            cols[name].append(float(row[name]))
    return cols


def save_atomically(fig, path, metadata):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=folder, suffix=".png")
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=130, metadata=metadata)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    plt.close(fig)


def footer(fig, doc):
    gen = doc["generator"]
    text = "%s %s (%s) %s" % (gen["tool"], gen["version"], gen["git_revision"], gen["config_hash"])
    fig.text(0.01, 0.005, text, fontsize=6, color="0.4")
    return {"Software": text}


def plot_scenario(doc, folder, out):
    sc = doc["scenario"]
    name = sc["name"]
    target = sc["target"]
    series = {}
    for run in doc["runs"]:
        csv_path = run.get("csv")
        if not csv_path:
            continue
        if not os.path.isabs(csv_path) and not os.path.exists(csv_path):
            csv_path = os.path.join(folder, os.path.basename(csv_path))
        series[run["controller"]] = (run, read_series(csv_path))
    if not series:
        print("%s: no CSV time series listed; run sag_control with --out" % name, file=sys.stderr)
        return []

    fig, (ax, axi) = plt.subplots(2, 1, figsize=(7, 6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.4]})
    for ctl, (run, s) in series.items():
        st = run.get("settling_time_s")
        label = ctl + (" (2%% band at %.3f s)" % st if st is not None else "")
        ax.plot(s["t_s"], s["speed_rad_s"], label=label, lw=1.2)
        axi.plot(s["t_s"], s["iq_a"], lw=1.0, label=ctl)
    ax.axhline(target["target_speed_rad_s"], color="k", ls="--", lw=0.8,
               label="target %.3f rad/s (model)" % target["target_speed_rad_s"])
    if target.get("paper_target_speed_rad_s") is not None:
        ax.axhline(target["paper_target_speed_rad_s"], color="r", ls=":", lw=0.8,
                   label="paper's stated %.2f rad/s" % target["paper_target_speed_rad_s"])
    ax.set_ylabel("motor speed w (rad/s, %s frame)" % sc["speed_frame"])
    ax.set_title(sc["description"] or name, fontsize=9)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    axi.set_ylabel("i_q (A)")
    axi.set_xlabel("time (s)")
    axi.grid(alpha=0.3)
    meta = footer(fig, doc)
    written = [os.path.join(out, name + "_speed.png")]
    save_atomically(fig, written[-1], meta)

    # Steady window: the chattering of Fig. 15.
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for ctl, (run, s) in series.items():
        t0 = s["t_s"][-1] - 0.2
        idx = [i for i, t in enumerate(s["t_s"]) if t >= t0]
        pp = run.get("chattering_pp_rad_s")
        ax.plot([s["t_s"][i] for i in idx], [s["speed_rad_s"][i] for i in idx],
                label="%s (p-p %.2e rad/s)" % (ctl, pp if pp is not None else float("nan")))
    ax.axhline(target["target_speed_rad_s"], color="k", ls="--", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (rad/s)")
    ax.set_title("%s: steady state (last 0.2 s)" % name, fontsize=9)
    ax.ticklabel_format(useOffset=False)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    meta = footer(fig, doc)
    written.append(os.path.join(out, name + "_steady.png"))
    save_atomically(fig, written[-1], meta)
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("folder", help="folder written by 'sag_control run ... --out FOLDER'")
    ap.add_argument("--out", help="where to write the PNGs (default: the folder)")
    args = ap.parse_args()
    out = args.out or args.folder
    docs = sorted(f for f in os.listdir(args.folder) if f.endswith("_metrics.json"))
    if not docs:
        print("no *_metrics.json in %s" % args.folder, file=sys.stderr)
        return 2
    for f in docs:
        with open(os.path.join(args.folder, f)) as fh:
            doc = json.load(fh)
        for path in plot_scenario(doc, args.folder, out):
            print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
