#!/bin/sh
# neckval diagnose on MEASURED data (issue 14 part 6): the NBDL 15 g
# volunteers, variant `active` (published constants only), fitted on the
# mean of LX1635-37, scored on LX1638 and LX1639 and on the 12 g case,
# which the fit does not see. Four candidates, the README's winner and
# three rivals (base_rotation: the passive model's verdict; the upper
# joint: seed 002's own explanation; the reflex refitted).
# Asserted, with the measured values of cases/nbdl-frontal-15g/README.md
# ("The diagnosis on the living neck"): the diagnosis names
# shear_compliance (dBIC -103.3, threshold 10); its confidence is capped at
# 0.5 because its own residuals are still structured (the catalog does not
# hold all of what the volunteers do) while its BIC weight among these
# candidates is 0.95; the shear factor lies in the fit's own 95 % interval
# (0.065-0.160, where the head-lag study found 0.13 +/- 0.04 by hand); and
# the gain holds where the fit cannot see: mean R of the nine channels
# +0.063 and +0.065 on the held-out runs, +0.070 at 12 g, asserted at half
# of that (+0.03): a gain that did not carry over would fail. About 80 s of
# CPU. Usage: test_diagnose_nbdl_measured.sh NECKVAL SOURCE_DIR
set -eu
NV=$1
SRC=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
"$NV" diagnose "$SRC/cases/nbdl-frontal-15g" --variant active --fit-runs 3 --check-case "$SRC/cases/nbdl-frontal-12g" \
  --quick --windows 0 -j 2 --effects shear_compliance,base_rotation,upper_joint_compliance,active_muscles \
  --out "$W/out" > "$W/log" 2>&1 || { cat "$W/log"; exit 1; }
python3 - "$W/out/diagnosis.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
v = d["verdict"]
assert v["id"] == "shear_compliance", v["id"]
assert v["confidence"] == 0.5, ("capped at 0.5: its residuals stay structured", v["confidence"])
assert v["confidence_before_residuals"] >= 0.8, v["confidence_before_residuals"]
m = next(x for x in d["ranked_models"] if x["id"] == "shear_compliance")
assert m["delta_bic_vs_recalibrate"] <= -10, m["delta_bic_vs_recalibrate"]
f = next(p for p in m["parameters"] if p["name"] == "factor")["value"]
assert 0.065 <= f <= 0.160, ("shear factor", f)
runs = {h["run"].split("/")[-1]: h["gain"] for h in d["held_out"]}
assert set(runs) == {"LX1638.csv", "LX1639.csv"}, runs
for r, g in runs.items():
    assert g >= 0.03, ("held-out gain", r, g)
c = d["checked_cases"][0]
assert c["case"] == "nbdl-frontal-12g" and c["gain"] >= 0.03, c
print("measured 15 g: %s (BIC weight %.3f, capped %.1f), shear %.3f; gains LX1638 %+.3f, LX1639 %+.3f, 12 g %+.3f"
      % (v["id"], v["confidence_before_residuals"], v["confidence"], f, runs["LX1638.csv"], runs["LX1639.csv"], c["gain"]))
PY
