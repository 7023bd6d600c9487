#!/usr/bin/env python3
"""sagmill from Python, notebook style: a small sweep, its response surface, a Fig. 7-like
plot of the optimal speed V_op over (size, number), and a drive's control response.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/sweep_fit_control.py [OUT]

Everything is computed by the C++ library (the same code as sag_sweep, sag_fit and
sag_control); this script only chooses the inputs and draws. The sweep is a toy: a Φ1 m
drum of the shipped data/sag_dem/small-drum.toml with 3 sizes x 3 numbers of ore, a short
ladder of 6 speeds, so that it runs in a minute or two on 2 cores. Its V_op is of that toy
drum, not the paper's mill (docs/python.md; the paper-scale study is data/sweeps/paper.toml).
"""
import os
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import sagmill  # noqa: E402

# %% Where things are
ROOT = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("SAGMILL_DATA_DIR", ROOT / "data"))
OUT = Path(sys.argv[1] if len(sys.argv) > 1 else "python_example_out").resolve()
OUT.mkdir(parents=True, exist_ok=True)
t_start = time.perf_counter()
print(f"sagmill {sagmill.__version__}, {sagmill.get_threads()} threads; outputs in {OUT}")

# %% The analytic model (§2): the critical speed and the detachment angle of the toy drum
th = sagmill.theory(radius_m=0.5, omega_rad_s=3.5)
print(f"theory: R = 0.5 m, critical {th['critical_speed_rad_s']:.3f} rad/s; at 3.5 rad/s "
      f"detachment {th['detachment_angle_deg']:.1f} deg, drop {th['drop_height_m']:.3f} m")

# %% A small sweep: sizes x numbers of ore, a ladder of speeds for each case
dem_cfg = DATA / "sag_dem" / "small-drum.toml"
sweep_cfg = OUT / "sweep.toml"
sweep_cfg.write_text(f"""
[dem]
config = "{dem_cfg}"
[sweep]
strategy = "ladder"
seed = 7
[sweep.sizes_mm]
values = [36.0, 40.0, 44.0]
[sweep.numbers]
values = [200, 250, 300]
[sweep.speeds_rad_s]
from = 1.9
to = 3.9
step = 0.4
[ladder]
spinup_s = 1.0
transient_s = 0.3
average_s = 0.8
""")
plan = sagmill.sweep_plan(str(sweep_cfg))
print(f"sweep: {len(plan['cases'])} cases x {len(plan['speeds_rad_s'])} speeds "
      f"({plan['strategy']})")
t0 = time.perf_counter()
res = sagmill.sweep_run(str(sweep_cfg), str(OUT / "sweep"), jobs=2, threads=1,
                        on_case=lambda key, status, done, total:
                        print(f"  case {done}/{total} {key}: {status}", flush=True))
print(f"sweep: {res['status']['totals']['recorded']} cases recorded "
      f"({res['status']['totals']['ok']} ok) in {time.perf_counter() - t0:.1f} s wall")
table = res["tables"]["optimal_speeds"]
for s, n, w, e, st in zip(table["size_mm"], table["number"], table["optimal_speed_rad_s"],
                          table["optimal_speed_err_rad_s"], table["status"]):
    print(f"  size {s:4.0f} mm, number {n:4.0f}: V_op = {w:.4f} ± {e:.4f} rad/s ({st})")

# %% The response surface V_op(size, number), as sag_fit fits it
# Only the cases whose NZ maximum lies inside the speed range (status "ok") are fitted, as
# sag_fit does; a toy sweep this short may have too few of them for a quadratic.
data = {k: list(table[k]) for k in ["size_mm", "number", "optimal_speed_rad_s", "status"]}
ok = sum(s == "ok" for s in table["status"])
order = "quadratic" if ok >= 7 else "2fi" if ok >= 5 else "linear"
print(f"fit: {ok} ok cases -> {order} model")
fit = sagmill.fit(data, ["size_mm", "number"], "optimal_speed_rad_s", model=order)
st = fit.statistics
print(f"fit: R^2 {st['r2']:.3f}, adj. R^2 {st['adj_r2']:.3f}; canonical: "
      f"{fit.canonical['nature']}; optimum {fit.optimum['predicted']:.4f} rad/s at "
      f"size {fit.optimum['actual'][0]:.1f} mm, number {fit.optimum['actual'][1]:.0f}")
for row in fit.anova["terms"]:
    p = "-" if row["p"] is None else f"{row['p']:.3g}"
    print(f"  ANOVA {row['source']:<14} SS {row['ss']:.3e}  df {row['df']}  p {p}")

# %% Fig. 7: the V_op surface over the design region
sizes = np.linspace(36.0, 44.0, 41)
numbers = np.linspace(200.0, 300.0, 41)
V = np.array([[fit.predict(size_mm=s, number=n)["value"] for s in sizes] for n in numbers])
fig, ax = plt.subplots(figsize=(6, 4.5))
cs = ax.contourf(sizes, numbers, V, levels=14, cmap="viridis")
ax.contour(sizes, numbers, V, levels=14, colors="k", linewidths=0.4)
ax.scatter(table["size_mm"], table["number"], c="w", edgecolors="k", zorder=3, label="cases")
fig.colorbar(cs, ax=ax, label="V_op (rad/s)")
ax.set_xlabel("ore size (mm)")
ax.set_ylabel("number of ore particles")
ax.set_title("Optimal speed V_op (quadratic fit; cf. the paper's Fig. 7)")
ax.legend(loc="upper right")
fig.tight_layout()
fig.savefig(OUT / "fig7_vop_surface.png", dpi=120)
print(f"wrote {OUT / 'fig7_vop_surface.png'}")

# %% The drive: start from rest to the paper's target speed, both controllers
runs = sagmill.control(str(DATA / "scenarios" / "paper-start.toml"), duration_s=1.0)
fig, ax = plt.subplots(figsize=(6, 4))
for r in runs:
    tr = r["trace"]
    ax.plot(tr["t_s"], tr["speed_rad_s"], label=r["controller"])
    m = r["metrics"]
    print(f"control: {r['controller']:<12} rise {m.get('rise_time_s')} s, settling "
          f"{m.get('settling_time_s')} s, overshoot {m.get('overshoot_pct')} %, "
          f"{r['samples']} samples")
ax.plot(runs[0]["trace"]["t_s"], runs[0]["trace"]["target_rad_s"], "k--", lw=0.8,
        label="target")
ax.set_xlabel("t (s)")
ax.set_ylabel("speed (rad/s, controlled frame)")
ax.set_title("Start from rest (paper-start scenario)")
ax.legend()
fig.tight_layout()
fig.savefig(OUT / "control_start.png", dpi=120)
print(f"wrote {OUT / 'control_start.png'}")
print(f"total wall time {time.perf_counter() - t_start:.1f} s")
