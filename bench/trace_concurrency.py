#!/usr/bin/env python3
"""How many processes worked at once, from a trace that `mcpl run --trace` wrote.

    bench/trace_concurrency.py trace.json [--iterations N]

Prints the wall time spent with 0, 1 and 2 or more processes working (the trace's "work"
slices), per iteration when --iterations is given, and which kinds of process worked alone
(a process's kind: its name without the stream and without a replica number), the tail an
iteration ends on while the other threads have nothing runnable.
"""
import argparse
import collections
import json
import re
import sys


def kind(name):
    name = re.sub(r"^[^/]*/", "", name)  # the stream
    return re.sub(r"/\d+$", "", name)  # the replica


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trace")
    ap.add_argument("--iterations", type=int, default=1, help="divide the times by this many iterations")
    a = ap.parse_args()
    try:
        with open(a.trace) as f:
            doc = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"trace_concurrency: cannot read {a.trace}: {e}")
    events = doc["traceEvents"] if isinstance(doc, dict) else doc
    names = {e["tid"]: e["args"]["name"] for e in events if e.get("name") == "thread_name"}
    work = [(e["ts"], e["ts"] + e["dur"], e["tid"]) for e in events if e.get("ph") == "X" and e.get("name") == "work"]
    if not work:
        sys.exit(f"trace_concurrency: {a.trace} has no work slices (was it written by mcpl run --trace?)")
    edges = sorted([(b, 1, t) for b, _, t in work] + [(e, -1, t) for _, e, t in work])
    at_once = collections.Counter()
    alone = collections.Counter()
    running = set()
    last = None
    for t, d, tid in edges:
        if last is not None:
            at_once[min(len(running), 2)] += t - last
            if len(running) == 1:
                alone[kind(names.get(next(iter(running)), "?"))] += t - last
        last = t
        if d == 1:
            running.add(tid)
        else:
            running.discard(tid)
    n = max(1, a.iterations)
    per = " per iteration" if n > 1 else ""
    print(f"processes working at once (ms{per}): " + ", ".join(f"{'2+' if k == 2 else k}: {v / 1000 / n:.2f}" for k, v in sorted(at_once.items())))
    print(f"working alone (ms{per}):")
    for k, v in alone.most_common(8):
        print(f"  {k:24s} {v / 1000 / n:.2f}")


if __name__ == "__main__":
    main()
