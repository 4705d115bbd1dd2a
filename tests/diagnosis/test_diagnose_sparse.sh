#!/bin/sh
# neckval diagnose on a sparse digitised reference (issue 18 part 5): a
# scratch copy of cases/kang2018-side, shortened to 0-60 ms (the run's
# cost), diagnosed against kang_side_sparse.csv: 33 irregular time points
# over 0-195 ms (steps 1.0-20.5 ms), of which 11 fall inside 0-60 ms. The
# diagnosis must complete (exit 0), fit at the reference's own points
# inside the interval (the file's steps exceed the 0.2 ms fit grid's:
# diagnose/fit.h makeFitTarget), and report finite scores for every
# compared channel before and after. Usage: test_diagnose_sparse.sh NECKVAL SOURCE_DIR
set -eu
NV=$1
SRC=$2
W=$(mktemp -d)
trap 'rm -rf "$W"' EXIT
mkdir -p "$W/cases"
cp -r "$SRC/cases/kang2018-side" "$W/cases/"
cp -r "$SRC/models" "$W/models"
cp -r "$SRC/params" "$W/params"  # the calibrated variant's parameter set
C=$W/cases/kang2018-side
sed -i 's/^t_end = { value = 200, unit = "ms" }/t_end = { value = 60, unit = "ms" }/; s/^interval = { value = \[0, 195\], unit = "ms" }/interval = { value = [0, 60], unit = "ms" }/' "$C/case.toml"
grep -q 'value = \[0, 60\]' "$C/case.toml"
# The two damping scales the side calibration added are dropped here: the
# test is about the sparse grid; with all four free parameters it took
# 348 s (load 4), with the two stiffness scales 19 s.
python3 - "$C/case.toml" <<'PY'
import re, sys
p = sys.argv[1]
s = open(p).read()
n = len(re.findall(r'\[\[diagnosis\.free\]\]\nname = "(rot|trans)_damping_scale"', s))
s = re.sub(r'\[\[diagnosis\.free\]\]\nname = "(rot|trans)_damping_scale"\nmode = "scale"\nparams = "[^"]*"\nlo = [0-9.]+\nhi = [0-9.]+\n', '', s)
assert n == 2 and 'damping_scale' not in s, "expected the two damping scales in the case's [[diagnosis.free]]"
open(p, 'w').write(s)
PY
"$NV" diagnose "$C" --reference "$SRC/tests/diagnosis/kang_side_sparse.csv" --quick --effects time_offset \
  --bootstrap 0 --windows 0 -j 1 --out "$W/out" > "$W/log" 2>&1 || { cat "$W/log"; exit 1; }
python3 - "$W/out/diagnosis.json" "$SRC/tests/diagnosis/kang_side_sparse.csv" <<'PY'
import csv, json, math, sys
d = json.load(open(sys.argv[1]))
g = d["fit_grid"]
chans = g["channels"]
assert len(chans) == 6, chans
# The samples are the file's own points inside the 0-60 ms interval.
rows = [r for r in csv.reader(open(sys.argv[2])) if r and not r[0].startswith("#")]
assert rows[0][0] == "time [ms]", rows[0][0]
inside = [float(r[0]) for r in rows[1:] if 0 <= float(r[0]) <= 60]
steps = [b - a for a, b in zip(inside, inside[1:])]
assert g.get("on_reference_points") is True, g
assert g["samples"] == len(inside), (g, len(inside))
assert abs(g["reference_max_step_ms"] - max(steps)) < 1e-6, (g, max(steps))
for key in ("iso18571_before", "iso18571_after"):
    for c in chans:
        v = d[key][c]
        assert math.isfinite(v) and 0 <= v <= 1, (key, c, v)
print("diagnose on a sparse reference: fitted at its %d own points, best model %s" % (g["samples"], d["best_model"]))
PY
