#!/usr/bin/env python3
"""checkNamedResiduals replayed on measured draws, without refitting.

Usage: bench/truth_replay_named_residuals.py DUMP_DIR IN.jsonl... > OUT.jsonl

The truth bench's --out lines (one draw each) measured before the check,
and the draws' dumped diagnoses (NECKVAL_TRUTH_DUMP=DUMP_DIR: every
residual's Ljung-Box result and structured part). The check only reads the
named effect's residuals, which the diagnosis computed before it, so its
verdict on the same fits is: a named effect (verdict = best model, an
effect) with objective above 1e-4 whose residuals fail Ljung-Box in most
channels and have a structured part of at least min_change in some channel
gets confidence min(confidence, 0.5) (src/diagnose/diagnose.cpp). Writes
each line with that confidence and the right-verdict rule of
tests/common/truth/trial.cpp re-applied (out-of-catalog: unexplained, or
nothing named above 0.5); a draw without a dump is dropped, its count on
stderr. Check it against a rerun of a draw on the new code (bench/README.md).
"""
import json
import os
import sys

TAG = {"vdt-10gz-b9": "truth_b9_", "vdt-10gz-l7": "truth_vdt_", "nbdl-frontal-15g": "truth_nbdl_", "biosid-lateral-hnp": "truth_"}
CAP = 0.5


def named(v):
    return v not in ("none", "recalibrate", "unexplained")


def main(dump, files):
    kept = dropped = capped = 0
    for f in files:
        for line in open(f):
            if not line.strip():
                continue
            d = json.loads(line)
            case = d.get("case", "biosid-lateral-hnp")
            p = os.path.join(dump, "%s%d_%d.json" % (TAG[case], d["seed"], d["index"]))
            if not os.path.exists(p):
                dropped += 1
                continue
            j = json.load(open(p))
            v = d["verdict"]
            best = j["best_model"]
            cand = [c for c in j["ranked_models"] if c["id"] == best]
            if named(v["id"]) and v["id"] == best and cand and cand[0]["ok"] and cand[0]["objective"] > 1e-4 and v["confidence"] > CAP:
                rs = [r for r in j["residuals"] if r["model"] == best]
                nw = sum(not r["white"] for r in rs)
                if rs and 2 * nw > len(rs) and max(r["structured_of_rms"] for r in rs) >= j["verdict"]["min_change"]:
                    v["confidence_before_residuals"] = v["confidence"]
                    v["confidence"] = CAP
                    capped += 1
                    if d["kind"] == "out_of_catalog":
                        v["right"] = True  # a name at 0.5 is not above 0.5
            kept += 1
            print(json.dumps(d))
    sys.stderr.write("%d draws replayed (%d capped), %d without a dump dropped\n" % (kept, capped, dropped))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
