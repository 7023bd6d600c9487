#!/usr/bin/python3
"""The report page of a pipeline run: OUT/index.html, plain HTML with the PNGs beside it.

  /usr/bin/python3 scripts/make_index.py OUT

OUT is the folder scripts/pipeline.sh wrote (dem/, sweep/, fit/, control/fitted/,
control/eq13/, stage_times.tsv). Every figure and table of the study on one page: the drum
with its dropping zone, NZ against speed (the paper's Fig. 6) per case, the optimal speed
against number and size (Fig. 7), the fitted surface and contour with the sweep's points
(Figs. 8-9) beside Eq. (13)'s, the ANOVA, the control responses (Figs. 11-16) with targets
from the fit and from Eq. (13), and the improved-vs-traditional comparison. Written
atomically; relative links only, so the folder can be copied anywhere.
"""
import csv
import glob
import html
import json
import os
import sys
import tempfile


def fail(message):
    print(f"make_index.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def first_line(path):
    with open(path) as f:
        line = f.readline().strip()
    return line[2:] if line.startswith("# ") else line


def img(out, rel, caption):
    if not os.path.exists(os.path.join(out, rel)):
        return f'<p class="missing">missing: {html.escape(rel)}</p>'
    r = html.escape(rel)
    return (f'<figure><a href="{r}"><img src="{r}" alt="{html.escape(caption)}"></a>'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def table(header, body):
    h = "".join(f"<th>{html.escape(str(c))}</th>" for c in header)
    b = "".join("<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in r) + "</tr>"
                for r in body)
    return f"<table><thead><tr>{h}</tr></thead><tbody>{b}</tbody></table>"


def fmt(v, digits=4):
    if v is None or v == "":
        return "–"
    try:
        return f"{float(v):.{digits}f}"
    except ValueError:
        return str(v)


def main():
    if len(sys.argv) != 2:
        fail("usage: make_index.py OUT")
    out = sys.argv[1]
    for need in ["sweep/optimal_speeds.csv", "fit/model.json", "fit/anova.txt"]:
        if not os.path.exists(os.path.join(out, need)):
            fail(f"{os.path.join(out, need)} is missing (run scripts/pipeline.sh)")
    parts = []
    sweep_gen = first_line(os.path.join(out, "sweep/optimal_speeds.csv"))

    # Stage times.
    times = os.path.join(out, "stage_times.tsv")
    if os.path.exists(times):
        with open(times) as f:
            t = [line.rstrip("\n").split("\t") for line in f if line.strip()]
        total = sum(float(r[2]) for r in t)
        parts.append("<h2>Stages</h2>" + table(["stage", "what", "wall (s)"],
                                               t + [["", "all", f"{total:.1f}"]]))

    # 1. The drum.
    dem = os.path.join(out, "dem/summary.json")
    parts.append("<h2>1. The drum and its dropping zone (sag_dem)</h2>")
    if os.path.exists(dem):
        s = json.load(open(dem))
        p = s["probes"]
        z = p["dropping_zone"]
        parts.append(
            f"<p>One run of the default charge ({s['fill']['ore_count']} ore particles, bulk fill "
            f"{100 * s['fill']['bulk_fraction']:.1f} %) at {s['speed']['final_omega_rad_s']:.3f} rad/s: "
            f"NZ {z['nz_all']['mean']:.1f} ± {z['nz_all']['standard_error']:.1f}, power "
            f"{p['power_kw']['mean']:.1f} ± {p['power_kw']['standard_error']:.1f} kW, "
            f"steady state {'reached' if s['steady_state']['reached'] else 'not reached'}.</p>")
    parts.append(img(out, "dem/snapshot.png", "final cross-section with the dropping zone and its sub-bins"))

    # 2. The sweep.
    opt = rows(os.path.join(out, "sweep/optimal_speeds.csv"))
    parts.append("<h2>2. The cross-over test (sag_sweep)</h2>")
    body = []
    for r in opt:
        ok = r["status"] == "ok"
        body.append([r["size_mm"], r["number"], r["status"],
                     (fmt(r["optimal_speed_rad_s"]) + " ± " + fmt(r["optimal_speed_err_rad_s"])) if ok else "–",
                     fmt(r["nz_max"], 1) if ok else "–", fmt(r["power_full_kw"], 1) if ok else "–",
                     fmt(r["argmax_omega_rad_s"], 3), r["speeds_run"], fmt(r["dem_seconds"], 0)])
    parts.append(table(["size (mm)", "number", "status", "V_op (rad/s)", "NZ max (slice)",
                        "power, full drum (kW)", "largest NZ at (rad/s)", "speeds", "DEM-s"], body))
    parts.append(f'<p class="gen">{html.escape(sweep_gen)}; table: <a href="sweep/optimal_speeds.csv">'
                 'optimal_speeds.csv</a>, curves: <a href="sweep/nz_curves.csv">nz_curves.csv</a></p>')
    parts.append("<h3>Fig. 7: optimal speed against number and size</h3>")
    parts.append(img(out, "sweep/fig7.png", "optimal speed against number (a) and size (b)"))
    parts.append("<h3>Fig. 6: NZ against speed, per sub-bin and in total, each case</h3>")
    figs6 = sorted(glob.glob(os.path.join(out, "sweep/fig6-*.png")),
                   key=lambda p: [float(x) for x in os.path.basename(p)[9:-4].split("-number")])
    parts.append('<div class="grid">' + "".join(
        img(out, os.path.relpath(f, out), os.path.basename(f)[:-4]) for f in figs6) + "</div>")

    # 3. The fit.
    model = json.load(open(os.path.join(out, "fit/model.json")))
    parts.append("<h2>3. The response surface V_op(size, number) (sag_fit)</h2>")
    fs = model.get("fit_statistics", model.get("statistics", {}))
    parts.append('<div class="grid">' + img(out, "fit/fitted-surface.png", "fitted surface (Fig. 8)")
                 + img(out, "fit/fitted-contour.png", "fitted contour with the sweep's optima (Fig. 9)")
                 + img(out, "fit/eq13-surface.png", "the paper's Eq. (13), surface")
                 + img(out, "fit/eq13-contour.png", "the paper's Eq. (13), contour") + "</div>")
    with open(os.path.join(out, "fit/anova.txt")) as f:
        parts.append("<h3>ANOVA and coefficients</h3><pre>" + html.escape(f.read()) + "</pre>")
    del fs

    # 4. The drive.
    parts.append("<h2>4. The drive under sliding mode control (sag_control)</h2>")
    parts.append("<p>Every scenario twice: with its target speed from the fitted model (left) and from the "
                 "paper's Eq. (13) (right). The paper-* presets keep the paper's electrical speed frame "
                 "(the mill then turns at V_op / P); the mill-* scenarios control the shaft speed, "
                 "gear ratio × V_op (docs/control.md).</p>")
    metrics = sorted(glob.glob(os.path.join(out, "control/fitted/*_metrics.json")))
    cmp_rows = []
    for m in metrics:
        name = os.path.basename(m)[: -len("_metrics.json")]
        jf = json.load(open(m))
        e13 = os.path.join(out, "control/eq13", os.path.basename(m))
        je = json.load(open(e13)) if os.path.exists(e13) else None
        t = jf["scenario"]["target"]
        te = je["scenario"]["target"] if je else {}
        parts.append(f"<h3>{html.escape(name)}: {html.escape(jf['scenario'].get('description', ''))}</h3>")
        parts.append(f"<p>case {t['size_mm']:g} mm × {t['number']:g}: V_op fitted "
                     f"{t['v_op_rad_s']:.4f} rad/s → target {t['target_speed_rad_s']:.3f} rad/s; Eq. (13) "
                     f"{te.get('v_op_rad_s', float('nan')):.4f} rad/s → {te.get('target_speed_rad_s', float('nan')):.3f} rad/s"
                     f"{'' if t.get('inside_design_region', True) else ' (outside the fitted design region)'}</p>")
        parts.append('<div class="grid">' + img(out, f"control/fitted/{name}_speed.png", "target from the fit")
                     + img(out, f"control/eq13/{name}_speed.png", "target from Eq. (13)") + "</div>")
        for src, j in [("fit", jf), ("Eq. 13", je)]:
            if not j:
                continue
            for r in j["runs"]:
                cmp_rows.append([name, src, r["controller"], fmt(r["target_speed_rad_s"], 3),
                                 fmt(r["rise_time_s"]), fmt(r["settling_time_s"]), fmt(r["overshoot_pct"], 2),
                                 f"{r['steady_state_error_rad_s']:.2e}" if r["steady_state_error_rad_s"] is not None else "–",
                                 f"{r['chattering_pp_rad_s']:.2e}" if r["chattering_pp_rad_s"] is not None else "–",
                                 fmt(r["iae"], 3)])
    parts.append("<h3>Improved against traditional reaching law (and PI)</h3>")
    parts.append(table(["scenario", "target from", "controller", "target (rad/s)", "rise (s)", "settling (s)",
                        "overshoot (%)", "steady error (rad/s)", "chattering p-p (rad/s)", "IAE"], cmp_rows))

    css = ("body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em;color:#222}"
           "img{max-width:100%;border:1px solid #ccc}figure{margin:0.5em}figcaption{font-size:0.85em;color:#555}"
           ".grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(420px,1fr));gap:0.5em}"
           "table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:0.2em 0.5em;"
           "text-align:right;font-size:0.9em}th{background:#eee}pre{background:#f6f6f6;padding:0.5em;"
           "overflow-x:auto;font-size:0.8em}.gen{font-size:0.8em;color:#666}.missing{color:#b00}")
    page = ("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>sagmill: optimal speed "
            f"of a SAG mill, DEM to drive</title><style>{css}</style></head><body>"
            "<h1>sagmill: the optimal speed of a SAG mill, from the DEM to the drive</h1>"
            "<p>The study of “Optimal Speed Control for a Semi-Autogenous Mill Based on Discrete Element "
            "Method”, run end to end by <code>scripts/pipeline.sh</code>: sag_dem → sag_sweep → sag_fit → "
            "sag_control.</p>" + "".join(parts) + "</body></html>\n")
    fd, tmp = tempfile.mkstemp(dir=out, prefix=".index.", suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(page)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, os.path.join(out, "index.html"))
    print(f"wrote {os.path.join(out, 'index.html')}")


if __name__ == "__main__":
    main()
