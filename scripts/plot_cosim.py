#!/usr/bin/python3
"""The co-simulation of the drive with a live DEM charge, beside the same scenario on the table.

Usage (Debian's python3-matplotlib; run with /usr/bin/python3):
    build/apps/sag_control run data/scenarios/cosim-spinup.toml --out out/cosim --force
    /usr/bin/python3 scripts/plot_cosim.py out/cosim/cosim-spinup_metrics.json \
        --out docs/images/cosim_spinup.png [--from S] [--to S]

Draws, from the run's metrics JSON and the two CSV time series it names (the live run's
<scenario>_<controller>.csv and the table's <scenario>_<controller>_table.csv), against time:
  (a) the motor speed of both, with the target;
  (b) the motor's electromagnetic torque T_e of both;
  (c) the charge's torque on the drum at the mill, full drum: the live DEM charge's mean
      over each 1 ms coupling interval (thin) and its 0.1 s running mean, against the
      table's load referred back to the mill (T_mill = n eta T_motor while driving);
  (d) the q-axis current of both, with the current limit.
--from/--to restrict the time axis (e.g. around a load step). The footer carries the
generator and config hash of the run.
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
    return list(csv.DictReader(rows))


def column(rows, name):
    return [float(r[name]) for r in rows]


def running_mean(t, v, window):
    out, acc, lo = [], 0.0, 0
    for i in range(len(v)):
        acc += v[i]
        while t[i] - t[lo] > window:
            acc -= v[lo]
            lo += 1
        out.append(acc / (i - lo + 1))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("metrics", help="<scenario>_metrics.json of sag_control run --out (a live scenario)")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--from", dest="t_from", type=float, default=None, help="first time shown (s)")
    ap.add_argument("--to", dest="t_to", type=float, default=None, help="last time shown (s)")
    args = ap.parse_args()
    doc = json.load(open(args.metrics))
    folder = os.path.dirname(os.path.abspath(args.metrics))
    if "cosim" not in doc:
        sys.exit("%s: not a co-simulation (no 'cosim' block: a scenario with [load.live])" % args.metrics)
    sc, co = doc["scenario"], doc["cosim"]
    n, eta = sc["gear"]["ratio"], sc["gear"]["efficiency"]
    runs = {}
    for run in doc["runs"]:
        path = run.get("csv")
        if not path:
            continue
        if not os.path.exists(path):
            path = os.path.join(folder, os.path.basename(path))
        rows = read_csv(path)
        if args.t_from is not None or args.t_to is not None:
            lo = args.t_from if args.t_from is not None else -1e300
            hi = args.t_to if args.t_to is not None else 1e300
            rows = [r for r in rows if lo <= float(r["t_s"]) <= hi]
        runs[run["load"]] = (run, rows)
    if "live" not in runs:
        sys.exit("%s: no CSV time series listed; run sag_control with --out" % args.metrics)

    fig, axes = plt.subplots(4, 1, figsize=(7.5, 10.5), sharex=True,
                             gridspec_kw={"height_ratios": [1.6, 1.2, 1.5, 1.1]})
    axw, axt, axc, axi = axes
    style = {"live": dict(color="C3", lw=1.0), "table": dict(color="C0", lw=1.0, ls="--")}

    def label(kind, run):
        st = run.get("settling_time_s")
        rec = run.get("recovery_time_s")
        extra = []
        if st is not None and st > 0:
            extra.append("2%% band at %.3f s" % st)
        if rec is not None:
            extra.append("recovered at +%.3f s" % rec)
        what = "live DEM charge" if kind == "live" else "DEM table"
        return what + (" (" + ", ".join(extra) + ")" if extra else "")

    for kind in ("table", "live"):
        if kind not in runs:
            continue
        run, rows = runs[kind]
        t = column(rows, "t_s")
        axw.plot(t, column(rows, "speed_rad_s"), label=label(kind, run), **style[kind])
        axt.plot(t, [v / 1e3 for v in column(rows, "torque_e_n_m")],
                 label=("live" if kind == "live" else "table"), **style[kind])
        axi.plot(t, column(rows, "iq_a"), label=("live" if kind == "live" else "table"), **style[kind])
        if kind == "table":
            axc.plot(t, [v * n * eta / 1e3 for v in column(rows, "torque_load_n_m")],
                     label="table's load at the mill (n η T_motor)", **style[kind])
        else:
            tc = column(rows, "torque_charge_mill_n_m")
            axc.plot(t, [v / 1e3 for v in tc], color="C3", lw=0.3, alpha=0.35,
                     label="live DEM charge, mean over each %.3g ms interval" % (1e3 * co["coupling_interval_s"]))
            # What the drive integrated (the load step's scale included), back at the mill.
            held = [v * n * eta for v in column(rows, "torque_load_n_m")]
            axc.plot(t, [v / 1e3 for v in running_mean(t, held, 0.1)], color="C3", lw=1.2,
                     label="live, as the drive met it (n η T_load), 0.1 s running mean")
    axw.axhline(sc["target"]["target_speed_rad_s"], color="k", ls=":", lw=0.8, label="target n V_op")
    axw.set_ylabel("motor speed (rad/s)")
    axw.set_title("(a) motor speed", fontsize=9)
    fig.suptitle("%s: %s" % (sc["name"], co["charge"].replace(", step", ",\nstep", 1)), fontsize=7)
    axw.legend(fontsize=7)
    axt.set_ylabel("T_e (kN m)")
    axt.set_title("(b) motor torque (T_max = %.4g kN m)" % (sc["motor"]["max_torque_n_m"] / 1e3), fontsize=9)
    axt.legend(fontsize=7)
    axc.set_ylabel("charge torque at the mill (kN m)")
    axc.set_title("(c) the charge's torque on the drum, full drum (× %g)" % co["full_drum_factor"], fontsize=9)
    axc.legend(fontsize=7)
    axi.axhline(sc["motor"]["current_limit_a"], color="k", ls=":", lw=0.8, label="current limit")
    axi.set_ylabel("i_q (A)")
    axi.set_xlabel("time (s)")
    axi.set_title("(d) q-axis current", fontsize=9)
    axi.legend(fontsize=7)
    for a in axes:
        a.grid(alpha=0.3)
    fig.tight_layout(rect=(0, 0.02, 1, 0.975))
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
