#!/usr/bin/env python3
"""The table of scripts/bench/side_by_side.sh: particle-steps per second of sagmill (1 and 2
threads) and LIGGGHTS (1 and 2 MPI ranks) per case, median and range over the runs, and the
ratios sagmill / LIGGGHTS at equal cores and each code's 1 -> 2 gain; then, where the
RESULT lines hold each code's own split of the timed steps (pair_s, neigh_s, rest_s), the
nanoseconds per particle-step of each section and the ratio LIGGGHTS / sagmill per section.

    python3 scripts/bench/side_by_side_table.py out/side-by-side/raw.txt
"""
import statistics
import sys


def parse(path):
    rows = []
    header = []
    for line in open(path, encoding="utf-8"):
        if line.startswith("#"):
            header.append(line.strip())
            continue
        if not line.startswith("RESULT"):
            continue
        fields = dict(f.split("=", 1) for f in line.split()[1:] if "=" in f)
        rows.append(fields)
    return header, rows


def fmt(values):
    med = statistics.median(values)
    return f"{med:.3g} ({min(values):.3g}–{max(values):.3g})", med


def main():
    header, rows = parse(sys.argv[1])
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])
    for h in header:
        print(h)
    print()
    print("| case (count × mm) | sagmill 1 thread | sagmill 2 threads | LIGGGHTS 1 rank | "
          "LIGGGHTS 2 ranks | ratio 1 core | ratio 2 cores | sagmill 1→2 | LIGGGHTS 1→2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for c in cases:
        cell = {}
        for code in ("sagmill", "liggghts"):
            for t in ("1", "2"):
                vals = [float(r["rate"]) for r in rows
                        if r["case"] == c and r["code"] == code and r["threads"] == t]
                cell[code, t] = fmt(vals) if vals else ("–", float("nan"))
        s1, s2 = cell["sagmill", "1"][1], cell["sagmill", "2"][1]
        l1, l2 = cell["liggghts", "1"][1], cell["liggghts", "2"][1]
        print(f"| {c} | {cell['sagmill', '1'][0]} | {cell['sagmill', '2'][0]} | "
              f"{cell['liggghts', '1'][0]} | {cell['liggghts', '2'][0]} | {s1 / l1:.2f}× | "
              f"{s2 / l2:.2f}× | {s2 / s1:.2f}× | {l2 / l1:.2f}× |")
    print()
    print("Particle-steps per second after the spin-up: median (range) of the runs; ratios of "
          "medians.")
    print_sections(cases, rows)


SECTIONS = (("pair_s", "pairs (contact law)"), ("neigh_s", "neighbour list"),
            ("rest_s", "rest (walls, integration, …)"), ("seconds", "whole step"))


def print_sections(cases, rows):
    """Per section, the median over the runs of ns per particle-step (section seconds / (steps
    × particles)) of each code, and LIGGGHTS / sagmill: how much faster sagmill is there."""
    if not any("pair_s" in r for r in rows):
        return
    print()
    print("| case (count × mm) | cores | section | sagmill ns | LIGGGHTS ns | LIGGGHTS / sagmill |")
    print("|---|---|---|---|---|---|")
    for c in cases:
        for t in ("1", "2"):
            for key, name in SECTIONS:
                med = {}
                for code in ("sagmill", "liggghts"):
                    vals = [1e9 * float(r[key]) / (float(r["steps"]) * float(r["particles"]))
                            for r in rows if r["case"] == c and r["code"] == code and
                            r["threads"] == t and key in r]
                    med[code] = statistics.median(vals) if vals else float("nan")
                print(f"| {c} | {t} | {name} | {med['sagmill']:.0f} | {med['liggghts']:.0f} | "
                      f"{med['liggghts'] / med['sagmill']:.2f}× |")
    print()
    print("Section seconds per particle-step, median of the runs (2 cores: wall-clock of the "
          "process, LIGGGHTS' sections averaged over its ranks). sagmill's pair pass also "
          "integrates the particles that touch no wall and get no reaction from another block; "
          "LIGGGHTS integrates in its rest.")


if __name__ == "__main__":
    main()
