#!/usr/bin/python3
"""Plot a sagmill response-surface model file: a 3-D surface (the paper's Fig. 8) and a
contour map (Fig. 9) of the response over two factors, other factors held fixed.

Usage:
  /usr/bin/python3 scripts/plot_rsm.py MODEL.json --out-dir DIR [--data DATA.csv]
      [--x FACTOR --y FACTOR] [--fix name=value,...] [--prefix NAME]

Writes DIR/NAME-surface.png and DIR/NAME-contour.png (NAME defaults to the model file's
stem), each atomically (temporary file, then rename). With --data the runs used for the
fit are drawn over the contour map (rows whose status is not "ok" are skipped). Needs
Debian's python3-matplotlib; the model is evaluated from its "coefficients" (actual
units, term keys "intercept", "a", "a*b", "a^2").
"""
import argparse
import csv
import json
import os
import sys
import tempfile


def fail(message):
    print(f"plot_rsm.py: error: {message}", file=sys.stderr)
    sys.exit(2)


def parse_term(key, names):
    """Exponent per factor for a term key."""
    powers = {n: 0 for n in names}
    if key == "intercept":
        return powers
    for part in key.split("*"):
        name, _, exp = part.partition("^")
        if name not in powers:
            fail(f"term '{key}' names an unknown factor '{name}'")
        if exp and not exp.isdigit():
            fail(f"term '{key}': bad exponent '{exp}'")
        powers[name] += int(exp) if exp else 1
    return powers


def evaluate(terms, values):
    total = 0.0
    for coef, powers in terms:
        prod = coef
        for name, p in powers.items():
            if p:
                prod = prod * values[name] ** p
        total = total + prod
    return total


def save_atomically(fig, path):
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".plot-", suffix=".png", dir=directory)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=120, format="png")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model")
    ap.add_argument("--out-dir", required=True)
    ap.add_argument("--data", help="CSV of the runs to overlay")
    ap.add_argument("--x", help="factor along x (default: the first)")
    ap.add_argument("--y", help="factor along y (default: the second)")
    ap.add_argument("--fix", default="", help="values of the other factors, name=value,...")
    ap.add_argument("--prefix", help="file name prefix (default: model file stem)")
    ap.add_argument("--points", type=int, default=60, help="grid points per axis")
    args = ap.parse_args()

    try:
        with open(args.model, encoding="utf-8") as f:
            model = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{args.model}: {e}")
    try:
        factors = [(f["name"], float(f["low"]), float(f["high"])) for f in model["factors"]]
        coefficients = model["coefficients"]
    except (KeyError, TypeError, ValueError):
        fail(f"{args.model}: not a sagmill model file (needs 'factors' and 'coefficients')")
    names = [f[0] for f in factors]
    if len(names) < 2:
        fail("a surface needs a model of at least two factors")
    xname = args.x or names[0]
    yname = args.y or names[1]
    for n in (xname, yname):
        if n not in names:
            fail(f"no factor '{n}' in the model; its factors are: {', '.join(names)}")
    if xname == yname:
        fail("--x and --y must differ")
    ranges = {n: (lo, hi) for n, lo, hi in factors}
    fixed = {n: 0.5 * (lo + hi) for n, lo, hi in factors}
    for item in filter(None, args.fix.split(",")):
        name, _, value = item.partition("=")
        if name not in names:
            fail(f"--fix: no factor '{name}'; factors: {', '.join(names)}")
        try:
            fixed[name] = float(value)
        except ValueError:
            fail(f"--fix: '{name}': '{value}' is not a number")
    terms = [(float(c), parse_term(k, names)) for k, c in coefficients.items()]
    response = model.get("response", "response")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    xs = np.linspace(*ranges[xname], args.points)
    ys = np.linspace(*ranges[yname], args.points)
    gx, gy = np.meshgrid(xs, ys)
    values = {n: np.full_like(gx, fixed[n]) for n in names}
    values[xname] = gx
    values[yname] = gy
    gz = evaluate(terms, values)

    runs = None
    if args.data:
        try:
            with open(args.data, encoding="utf-8", newline="") as f:
                rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
        except OSError as e:
            fail(f"{args.data}: {e}")
        rows = [r for r in rows if r.get("status", "ok") == "ok"]
        try:
            runs = np.array([[float(r[xname]), float(r[yname])] for r in rows])
        except (KeyError, ValueError) as e:
            fail(f"{args.data}: cannot read columns {xname}, {yname}: {e}")

    others = ", ".join(f"{n} = {fixed[n]:g}" for n in names if n not in (xname, yname))
    subtitle = f" ({others})" if others else ""
    gen = model.get("generator", {})
    stamp = os.path.basename(args.model)
    if gen:
        stamp = f"{gen.get('tool', '?')} sagmill {gen.get('version', '?')} ({gen.get('git_revision', '?')}) {stamp}"
    prefix = args.prefix or os.path.splitext(os.path.basename(args.model))[0]
    os.makedirs(args.out_dir, exist_ok=True)

    fig = plt.figure(figsize=(7, 5.5))
    ax = fig.add_subplot(projection="3d")
    surf = ax.plot_surface(gx, gy, gz, cmap="viridis", linewidth=0, antialiased=True)
    ax.set_xlabel(xname)
    ax.set_ylabel(yname)
    ax.set_zlabel(response)
    ax.set_title(f"Response surface of {response}{subtitle}")
    fig.colorbar(surf, shrink=0.6, pad=0.1)
    fig.text(0.01, 0.01, stamp, fontsize=6, color="grey")
    surface_png = os.path.join(args.out_dir, f"{prefix}-surface.png")
    save_atomically(fig, surface_png)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 5))
    filled = ax.contourf(gx, gy, gz, levels=14, cmap="viridis")
    lines = ax.contour(gx, gy, gz, levels=14, colors="k", linewidths=0.5)
    ax.clabel(lines, fontsize=7, fmt="%.4g")
    fig.colorbar(filled, ax=ax, label=response)
    if runs is not None and len(runs):
        ax.plot(runs[:, 0], runs[:, 1], "o", ms=3, mfc="white", mec="k", label="runs")
        ax.legend(loc="upper right", fontsize=7)
    opt = model.get("optimum") or {}
    if opt.get("actual"):
        ax.plot(opt["actual"][xname], opt["actual"][yname], "r*", ms=12)
    ax.set_xlabel(xname)
    ax.set_ylabel(yname)
    ax.set_title(f"Contours of {response}{subtitle}")
    fig.text(0.01, 0.01, stamp, fontsize=6, color="grey")
    contour_png = os.path.join(args.out_dir, f"{prefix}-contour.png")
    save_atomically(fig, contour_png)
    plt.close(fig)
    print(surface_png)
    print(contour_png)


if __name__ == "__main__":
    main()
