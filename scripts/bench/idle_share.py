#!/usr/bin/env python3
"""Per-thread CPU samples of one run, from `perf script -F tid,time,ip,sym,dso` on stdin.

Prints, as Markdown: each thread's samples and its share in libgomp (waiting at a barrier
or for work), each thread's top functions, and for every thread what the other threads ran
while it waited (the sample of each other thread nearest in time, within 0.3 ms): a serial
section shows as one thread working while the rest wait, an imbalance as the pass that the
late thread was still in, and the fork/join itself as both waiting. Used by idle_share.sh.

    idle_share.py [--top N] < perf-script-output
"""
import argparse
import bisect
import collections
import re
import sys

WAIT = "(libgomp: waiting)"


def read(stream):
    samples = collections.defaultdict(list)  # tid -> [(time, function)]
    line_re = re.compile(r"\s*(\d+)\s+([\d.]+):\s+[0-9a-f]+\s+(.*)\s+\((.*)\)\s*$")
    for line in stream:
        m = line_re.match(line)
        if not m:
            continue
        tid, time, sym, dso = m.groups()
        # Template arguments dropped: one row per function.
        sym = re.sub(r"\(.*", "", sym.strip())[:80] or "[unknown]"
        if "libgomp" in dso:
            sym = WAIT
        elif sym == "[unknown]":
            sym = "[unknown] (" + dso.split("/")[-1] + ")"
        samples[tid].append((float(time), sym))
    for s in samples.values():
        s.sort()
    return samples


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--top", type=int, default=12)
    args = ap.parse_args()
    samples = read(sys.stdin)
    tids = sorted(samples, key=lambda t: -len(samples[t]))
    total = sum(len(s) for s in samples.values())
    if total == 0:
        sys.exit("idle_share.py: no samples read")
    print(f"{total} samples (software clock) over {len(tids)} threads\n")
    print("| thread | samples | share of all | in libgomp (waiting) |")
    print("|---|---|---|---|")
    waiting = 0
    for t in tids:
        n = len(samples[t])
        w = sum(1 for _, s in samples[t] if s == WAIT)
        waiting += w
        print(f"| {t} | {n} | {100 * n / total:.1f} % | {100 * w / n:.1f} % |")
    print(f"\nAll threads: {100 * waiting / total:.1f} % of the samples in libgomp.\n")
    for t in tids:
        n = len(samples[t])
        print(f"Thread {t}, top functions:\n")
        print("| function | share of the thread |")
        print("|---|---|")
        for sym, c in collections.Counter(s for _, s in samples[t]).most_common(args.top):
            print(f"| `{sym}` | {100 * c / n:.1f} % |")
        print()
    for waiter in tids:
        for other in tids:
            if other == waiter:
                continue
            times = [x for x, _ in samples[other]]
            seen = collections.Counter()
            for x, sym in samples[waiter]:
                if sym != WAIT or not times:
                    continue
                k = bisect.bisect_left(times, x)
                near = min((j for j in (k - 1, k) if 0 <= j < len(times)),
                           key=lambda j: abs(times[j] - x))
                if abs(times[near] - x) <= 3e-4:
                    seen[samples[other][near][1]] += 1
            n = sum(seen.values())
            if n == 0:
                continue
            print(f"While thread {waiter} waits ({n} samples matched), thread {other} runs:\n")
            print("| function | share |")
            print("|---|---|")
            for sym, c in seen.most_common(args.top):
                label = "(also waiting: fork, join, barrier)" if sym == WAIT else f"`{sym}`"
                print(f"| {label} | {100 * c / n:.1f} % |")
            print()


if __name__ == "__main__":
    main()
