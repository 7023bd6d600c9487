#!/usr/bin/env python3
"""The table of scripts/bench/physics_side_by_side.sh: for every case directory OUT/w<speed>-<rolling>
with sagmill.json and liggghts.json (bench_side_by_side measure / measure-liggghts), each probe of
both codes with its batch-means standard error, the difference b - a and the combined
error z = |a - b| / sqrt(sa^2 + sb^2). Both runs start from one state and sample the same
instants, so their means are correlated and z (which assumes independent runs) is lenient;
the last column, z_paired = |mean(b_k - a_k)| / se(b_k - a_k), takes the batch-means error of
the per-sample difference (the method of include/sagmill/dem/measure/batch_means.hpp, 10
batches, redone here on the two CSV series). Prints Markdown.

    scripts/bench/physics_table.py OUT
    scripts/bench/physics_table.py --series OUT/w1.5-none   # 0.5-s means of both series
    scripts/bench/physics_table.py --wall-places OUT/w1.5-none   # where the wall contacts are
"""
import csv
import json
import math
import pathlib
import sys

# (key in the JSON, label, scale to the printed unit, decimals)
QUANTITIES = [
    ("power_w", "power (kW)", 1e-3, 1),
    ("contact_power_w", "power without rolling couples (kW)", 1e-3, 1),
    ("torque_n_m", "torque (kN m)", 1e-3, 2),
    ("mass_kg", "charge mass (kg)", 1.0, 0),
    ("nz_all", "NZ (all)", 1.0, 1),
    ("nz_free", "NZ (free flight)", 1.0, 1),
    ("free_flight_fraction", "free flight (%)", 100.0, 2),
    ("no_pair_fraction", "… no pair contact (%)", 100.0, 2),
    ("wall_only_fraction", "… a wall contact only (%)", 100.0, 2),
    ("wall_fraction", "a wall contact (%)", 100.0, 2),
    ("shoulder_deg", "shoulder (deg)", 1.0, 1),
    ("toe_deg", "toe (deg)", 1.0, 1),
    ("kinetic_energy_j", "kinetic energy (kJ)", 1e-3, 2),
]


def batch_means(x, batches=10):
    """Mean and standard error as sagmill's batch_means(): contiguous batches, leftover
    samples in the mean only."""
    mean = sum(x) / len(x)
    per = len(x) // batches
    if per == 0:
        return mean, 0.0
    means = [sum(x[b * per:(b + 1) * per]) / per for b in range(batches)]
    grand = sum(means) / batches
    var = sum((m - grand) ** 2 for m in means) / (batches - 1)
    return mean, math.sqrt(var / batches)


def window_series(case_dir, code, start_s):
    with open(case_dir / f"{code}.csv") as f:
        rows = [r for r in csv.DictReader(f) if float(r["t_s"]) >= start_s - 1e-6]
    return rows


def paired_difference(ra, rb, key, scale):
    """Mean and batch-means error of the per-sample difference b_k - a_k of one column of
    the two codes' window series (scaled), and its z ("—" without an error, "inf" for a
    nonzero mean without one; a zero mean without one is no difference)."""
    n = min(len(ra), len(rb))
    md, sd = batch_means([scale * (float(rb[k][key]) - float(ra[k][key])) for k in range(n)])
    zp = f"{abs(md) / sd:.1f}" if sd > 0 else ("—" if md == 0 else "inf")
    return md, sd, zp


def fmt(m, se, d):
    return f"{m:.{d}f} ± {se:.{d}f}"


def series(case_dir):
    """0.5-s means of kinetic energy, power, NZ and the centre-of-mass angle of both codes
    from the start of the handover: the slow slosh of the charge, and whether both codes
    follow it in phase."""
    cols = [("kinetic_energy_j", 1e-3, "KE (kJ)"), ("power_w", 1e-3, "power (kW)"),
            ("nz_all", 1.0, "NZ"), ("com_angle_deg", 1.0, "CoM angle (deg)")]
    rows = {c: list(csv.DictReader(open(case_dir / f"{c}.csv"))) for c in ("sagmill", "liggghts")}
    head = " | ".join(f"{lab} sagmill | {lab} LIGGGHTS" for _, _, lab in cols)
    print(f"| t (s) | {head} |")
    print("|---" * (1 + 2 * len(cols)) + "|")
    n = min(len(rows["sagmill"]), len(rows["liggghts"]))
    t0 = float(rows["sagmill"][0]["t_s"])
    k = 0
    while k < n:
        t_from = float(rows["sagmill"][k]["t_s"])
        block = [j for j in range(k, n) if float(rows["sagmill"][j]["t_s"]) < t_from + 0.5 - 1e-9]
        cells = []
        for key, scale, _ in cols:
            for code in ("sagmill", "liggghts"):
                v = [scale * float(rows[code][j][key]) for j in block]
                cells.append(f"{sum(v) / len(v):.1f}")
        print(f"| {t_from - t0:.1f}–{t_from - t0 + 0.5:.1f} | " + " | ".join(cells) + " |")
        k = block[-1] + 1


def wall_places(case_dir):
    """Where each code's wall contacts are: the fraction of the charge touching the mesh near
    an end wall, and elsewhere by distance from the axis (bench_side_by_side's place bins),
    with the paired difference of the window's series."""
    a = json.loads((case_dir / "sagmill.json").read_text())
    b = json.loads((case_dir / "liggghts.json").read_text())
    pa, pb = a["probes"]["wall_by_place"], b["probes"]["wall_by_place"]
    step, bins = pa["rho_bin_m"], pa["rho_bins"]
    radius = pa["shell_radius_m"]
    ra = window_series(case_dir, "sagmill", a["average_from_s"])
    rb = window_series(case_dir, "liggghts", b["average_from_s"])
    print("| where (wall contacts) | sagmill (% of charge) | LIGGGHTS (%) | paired difference | z_paired |")
    print("|---|---|---|---|---|")
    for k in range(bins + 1):
        if k == 0:
            where = f"within {pa['end_walls_within_radii']:g} radii of an end wall"
        else:
            lo = radius - (bins - (k - 1)) * step
            where = f"rho {lo:.3f}–{lo + step:.3f} m"
        ma, mb = 100 * pa["fractions"][k]["mean"], 100 * pb["fractions"][k]["mean"]
        md, sd, zp = paired_difference(ra, rb, f"wall_place_{k}", 100.0)
        print(f"| {where} | {ma:.3f} | {mb:.3f} | {md:+.3f} ± {sd:.3f} | {zp} |")


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--series":
        series(pathlib.Path(sys.argv[2]))
        return
    if len(sys.argv) == 3 and sys.argv[1] == "--wall-places":
        wall_places(pathlib.Path(sys.argv[2]))
        return
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = pathlib.Path(sys.argv[1])
    cases = []
    for d in sorted(out.glob("w*-*")):
        a, b = d / "sagmill.json", d / "liggghts.json"
        if a.exists() and b.exists():
            cases.append((d, json.loads(a.read_text()), json.loads(b.read_text())))
    if not cases:
        sys.exit(f"physics_table.py: no finished case under {out}")
    # rolling none first, then by speed
    cases.sort(key=lambda c: (c[1]["rolling"] != "none", c[1]["rolling"], c[1]["omega_rad_s"]))

    print("| ω (rad/s) | rolling | quantity | sagmill | LIGGGHTS 3.8 | LIGGGHTS − sagmill | z |"
          " paired difference | z_paired |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case_dir, a, b in cases:
        ra = window_series(case_dir, "sagmill", a["average_from_s"])
        rb = window_series(case_dir, "liggghts", b["average_from_s"])
        for key, label, scale, d in QUANTITIES:
            if key == "contact_power_w" and a["rolling"] == "none":
                continue  # equal to the power without rolling resistance
            if key not in a["probes"] or key not in b["probes"]:
                continue
            pa, pb = a["probes"][key], b["probes"][key]
            ma, sa = pa["mean"] * scale, pa["se"] * scale
            mb, sb = pb["mean"] * scale, pb["se"] * scale
            diff = mb - ma
            rel = f" ({100 * diff / ma:+.1f} %)" if ma != 0 else ""
            comb = math.hypot(sa, sb)
            z = abs(diff) / comb if comb > 0 else (0.0 if diff == 0 else math.inf)
            zs = "—" if comb == 0 and diff == 0 else f"{z:.1f}"
            paired, zp = "—", "—"
            n = min(len(ra), len(rb))
            # the angles are of the window's mean profile: no per-sample series to pair
            if key not in ("shoulder_deg", "toe_deg") and key in ra[0] and key in rb[0] and n > 0:
                md, sd, zp = paired_difference(ra, rb, key, scale)
                paired = fmt(md, sd, d)
            print(f"| {a['omega_rad_s']:g} | {a['rolling']} | {label} | {fmt(ma, sa, d)} | "
                  f"{fmt(mb, sb, d)} | {diff:+.{d}f}{rel} | {zs} | {paired} | {zp} |")

    print()
    print("| ω (rad/s) | rolling | code | particles | window (s after start of rotation) | samples |"
          " steady (test of [steady_state]) | spread KE / power, last windows |")
    print("|---|---|---|---|---|---|---|---|")
    for _, a, b in cases:
        for r in (a, b):
            st = f"yes, since {r['steady_since_s']:.2f} s" if r["steady"] else "no"
            spread = ("n/a (too few windows)" if r["last_spread_ke"] < 0 else
                      f"{100 * r['last_spread_ke']:.1f} % / {100 * r['last_spread_power']:.1f} %")
            print(f"| {r['omega_rad_s']:g} | {r['rolling']} | {r['code']} | {r['particles']} | "
                  f"{r['average_from_s']:.2f}–{r['average_to_s']:.2f} | {r['window_samples']} | {st} | "
                  f"{spread} |")


if __name__ == "__main__":
    main()
