#!/usr/bin/env python3
"""Issue 15's noise gate, before and after, from neckval_truth_bench --out files.

Usage: bench/truth_table.py FILE.jsonl...

Each line is one draw's truth.json (its verdict with the rule as built, and
`whiteness_only`: the verdict the same fits gave on the Ljung-Box test
alone, the rule before the gate). Prints per kind of truth the verdicts
(none / recalibrate / unexplained / the right effect named / another
effect named at confidence <= 0.5 / above 0.5) for both rules, then the rates with 95 % Clopper-Pearson bounds
(the same bisection on the binomial CDF as bench/clopper_pearson.h).
"""
import json
import math
import sys


def cdf(x, n, p):
    return sum(math.exp(math.lgamma(n + 1) - math.lgamma(k + 1) - math.lgamma(n - k + 1) + k * math.log(p) +
                        (n - k) * math.log1p(-p)) for k in range(x + 1))


def upper(x, n):
    if x >= n:
        return 1.0
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if cdf(x, n, mid) > 0.025:
            lo = mid
        else:
            hi = mid
    return hi


def lower(x, n):
    return 0.0 if x <= 0 else 1 - upper(n - x, n)


def rate(x, n):
    return "-" if n == 0 else "%d/%d = %.2f [%.2f, %.2f]" % (x, n, x / n, lower(x, n), upper(x, n))


def column(v, expected):
    if v["id"] in ("none", "recalibrate", "unexplained"):
        return v["id"]
    if v["id"] == expected:
        return "the right effect"
    return "another > 0.5" if v["confidence"] > 0.5 else "another <= 0.5"


draws = []
for f in sys.argv[1:]:
    draws += [json.loads(line) for line in open(f) if line.strip()]
kinds = ["none", "parameter_only", "in_catalog", "out_of_catalog"]
cols = ["none", "recalibrate", "unexplained", "the right effect", "another <= 0.5", "another > 0.5"]
seeds = sorted({d["seed"] for d in draws})
print("%d draws, truth seeds %s" % (len(draws), ",".join(str(s) for s in seeds)))
for rule, key in (("Ljung-Box alone (before)", "whiteness_only"), ("with the noise gate (after)", None)):
    print("\n%s\n| truth | draws | %s |\n|---|---|%s" % (rule, " | ".join(cols), "---|" * len(cols)))
    for k in kinds:
        sub = [d for d in draws if d["kind"] == k]
        row = [sum(column(d["verdict"][key] if key else d["verdict"], d["expected"]) == c for d in sub) for c in cols]
        print("| %s | %d | %s |" % (k, len(sub), " | ".join(str(x) for x in row)))
    v = lambda d: d["verdict"][key] if key else d["verdict"]
    free = [d for d in draws if d["kind"] == "none"]
    out = [d for d in draws if d["kind"] == "out_of_catalog"]
    ok = lambda d: column(v(d), d["expected"]) != "another > 0.5"
    print("effect-free -> none:                              %s" % rate(sum(v(d)["id"] == "none" for d in free), len(free)))
    print("out-of-catalog -> unexplained or no name > 0.5:   %s" % rate(sum(ok(d) for d in out), len(out)))
    print("out-of-catalog -> unexplained:                    %s" % rate(sum(v(d)["id"] == "unexplained" for d in out), len(out)))
changed = [d for d in draws if d["verdict"]["whiteness_only"]["id"] != d["verdict"]["id"]]
print("\nverdicts the gate changed: %d" % len(changed))
for d in sorted(changed, key=lambda d: (d["seed"], d["index"])):
    print("  seed %d index %d %s (%s): %s -> %s" % (d["seed"], d["index"], d["mechanism"], d["kind"],
                                                   d["verdict"]["whiteness_only"]["id"], d["verdict"]["id"]))
