#!/usr/bin/env python3
"""Compares runtime_bench binaries (say, builds of two commits) on a shared, noisy machine.

  bench/compare_runtime_bench.py [--rounds N] [--repeat R] [--raw FILE] BASE OTHER...
  bench/compare_runtime_bench.py --placements [...] BASE_PREFIX OTHER_PREFIX...

Each round runs every binary once (`--quick --repeat R --json`), rotating which goes first, so
that load from other programs falls on all of them alike. A round's figure for a measurement is
the fastest of its R repeats (ns per token; a single-thread run can only be slowed down by
other programs, never sped up). Printed per binary and measurement: the median over the rounds,
its ratio to BASE's, and the median of the per-round ratios to BASE.

With --placements every argument is a prefix from bench/link_placements.sh (PREFIX_p0, _p16,
_p32, _p48: the same build at four code offsets); all of them are run, and per prefix the
geometric mean over the four placements of the medians is compared, so that where the code
happens to fall (a few percent either way) weighs alike on both sides.
"""
import argparse
import json
import math
import statistics
import subprocess
import sys

# details entries of runtime_bench --json: the single-thread hand-offs and the zero-work chain.
KEYS = [
    "handoff_sequential_depth64",
    "handoff_sequential_depth2",
    "handoff_sequential_depth1024",
    "handoff_tbb_1t_depth64",
    "handoff_tbb_1t_depth2",
    "handoff_tbb_1t_depth1024",
    "chain8_zero_work_sequential",
    "chain8_zero_work_tbb_1t",
]
PLACEMENTS = ("_p0", "_p16", "_p32", "_p48")


def run(binary, repeat):
    out = subprocess.run([binary, "--quick", "--repeat", str(repeat), "--json"], check=True, capture_output=True,
                         text=True)
    d = json.loads(out.stdout)["details"]
    return {k: d[k]["min_ns"] / d[k]["tokens"] for k in KEYS}


def geomean(xs):
    return math.exp(sum(math.log(x) for x in xs) / len(xs))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--raw", help="also write every round's figures to this JSON file")
    ap.add_argument("--placements", action="store_true", help="arguments are link_placements.sh prefixes")
    ap.add_argument("binaries", nargs="+")
    a = ap.parse_args()
    names = a.binaries
    # What is compared (a binary, or a prefix) and the binaries that make it up.
    groups = {n: [n + p for p in PLACEMENTS] if a.placements else [n] for n in names}
    bins = [b for n in names for b in groups[n]]
    res = {b: {k: [] for k in KEYS} for b in bins}
    for r in range(a.rounds):
        order = bins[r % len(bins):] + bins[:r % len(bins)]
        for b in order:
            for k, v in run(b, a.repeat).items():
                res[b][k].append(v)
        print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)
    if a.raw:
        with open(a.raw, "w") as f:
            json.dump(res, f, indent=1)

    base = names[0]
    w = max(len(k) for k in KEYS)
    if a.placements:
        print(f"ns per token, fastest of {a.repeat} repeats, median over {a.rounds} rounds, "
              f"geometric mean over placements {', '.join(p[1:] for p in PLACEMENTS)}")
    else:
        print(f"ns per token, fastest of {a.repeat} repeats, median over {a.rounds} rounds")
    print(f"{'':{w}}  " + "  ".join(f"{n[-22:]:>22}" for n in names))
    for k in KEYS:
        def figure(n):
            return geomean([statistics.median(res[b][k]) for b in groups[n]])

        def per_round_ratio(n):
            # per placement: median over rounds of this / base in the same round and placement
            return geomean([statistics.median(x / y for x, y in zip(res[b][k], res[bb][k]))
                            for b, bb in zip(groups[n], groups[base])])

        mb = figure(base)
        cells = []
        for n in names:
            m = figure(n)
            cells.append(f"{m:7.2f}" if n == base else f"{m:7.2f} x{m / mb:5.3f} r{per_round_ratio(n):5.3f}")
        print(f"{k:{w}}  " + "  ".join(f"{c:>22}" for c in cells))
    print(f"(x: ratio of the figures to {base}; r: the same from the per-round ratios)")


if __name__ == "__main__":
    main()
