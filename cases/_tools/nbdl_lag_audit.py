#!/usr/bin/env python3
"""Audit of the NBDL frontal cases' DERIVED head lag (issue 14; the numbers
of cases/nbdl-frontal-15g/README.md, "The reference head lag, audited").
Python 3 standard library only; reads a case's data/ through the builder
(nbdl_frontal.py), changes nothing:

  python3 cases/_tools/nbdl_lag_audit.py cases/nbdl-frontal-15g [MODEL.csv]

Prints, per run: the lag peak as the case derives it and the neck-line
length (T1 point -> derived C0-C1) over 0-130 and 0-200 ms; the mean curve's
lag peak for other T1 -> C0-C1 rest geometries; the lag with seed 002's own
pivot (the centre of the circle fitted to the C0-C1 path, 0 ms to the head
rotation peak). With MODEL.csv (`neckval simulate` output of the case) it
also applies the derivation to the model's own head_disp_x, head_disp_z and
head_rot_y and prints the largest difference from its neck_rot_y channel.
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import nbdl_frontal as nf  # noqa: E402


def runs_of(case):
    raw, t, ids = nf.read_set(os.path.join(case, "data"), nf.T1_FILES + nf.HEAD_FILES)
    conv, excluded, _ = nf.head_conventions(raw, t, ids)
    out = {}
    for k in ids:
        if any(kk == k for kk, _ in excluded):
            continue  # as the case: a run without a usable trace has no head_lag
        dx, dz = raw["head_xdisp"][k], raw["head_zdisp"][k]
        if conv == "seat":
            dx = [a - b for a, b in zip(dx, raw["t1_xdisp"][k])]
            dz = [a - b for a, b in zip(dz, raw["t1_zdisp"][k])]
        out[k] = (dx, dz, raw["head_yrotdisp"][k])
    return t, out


def oc_path(v0, dx, dz, hr):
    """C0-C1 relative to the T1 point [cm], rest T1 -> C0-C1 = v0, lab axes."""
    c0 = nf.HEAD_CG  # the head frame is parallel to the lab at rest (Table 1)
    cg0 = (v0[0] + c0[0], v0[1] + c0[1])
    out = []
    for x, z, h in zip(dx, dz, hr):
        c = nf.rot_y(math.radians(h), c0)
        out.append((cg0[0] + x / 10 - c[0], cg0[1] + z / 10 - c[1]))
    return out


def lag_of(path, hr, pivot=(0.0, 0.0)):
    a0 = math.atan2(path[0][0] - pivot[0], path[0][1] - pivot[1])
    return [math.degrees(math.atan2(x - pivot[0], z - pivot[1]) - a0) - h for (x, z), h in zip(path, hr)]


def peak(t, v, t_end=200.0):
    i = max((i for i in range(len(t)) if t[i] <= t_end), key=lambda i: v[i])
    return v[i], t[i]


def circle_fit(pts):
    """Algebraic (Kasa) circle: x^2 + z^2 = 2 a x + 2 b z + c."""
    A = [[0.0] * 3 for _ in range(3)]
    r = [0.0] * 3
    for x, z in pts:
        row = (2 * x, 2 * z, 1.0)
        for i in range(3):
            r[i] += row[i] * (x * x + z * z)
            for j in range(3):
                A[i][j] += row[i] * row[j]
    M = [A[i] + [r[i]] for i in range(3)]
    for i in range(3):
        p = max(range(i, 3), key=lambda q: abs(M[q][i]))
        M[i], M[p] = M[p], M[i]
        for q in range(3):
            if q != i:
                f = M[q][i] / M[i][i]
                M[q] = [M[q][j] - f * M[i][j] for j in range(4)]
    a, b, c = (M[i][3] / M[i][i] for i in range(3))
    return (a, b), math.sqrt(c + a * a + b * b)


def main():
    case = sys.argv[1]
    t, runs = runs_of(case)
    v0, _ = nf.initial_oc_from_t1()
    L0 = math.hypot(*v0)
    print("%s: model rest T1 -> C0-C1 (%.2f, %.2f) cm, length %.2f cm" % (case, v0[0], v0[1], L0))
    for k, (dx, dz, hr) in runs.items():
        path = oc_path(v0, dx, dz, hr)
        p, tp = peak(t, lag_of(path, hr))
        L = [math.hypot(*q) for q in path]
        l130 = [L[i] for i in range(len(t)) if t[i] <= 130]
        l200 = [L[i] for i in range(len(t)) if t[i] <= 200]
        i = t.index(tp)
        print("%s: lag peak %.1f deg at %.1f ms (head cg %+.1f, %+.1f mm from rest, head %+.1f deg); neck line "
              "%.2f-%.2f cm over 0-130 ms, %.2f-%.2f cm over 0-200 ms" % (
                  k, p, tp, dx[i], dz[i], hr[i], min(l130), max(l130), min(l200), max(l200)))
    for L in (10.0, L0, 13.0, 15.0):
        for ang in (0.0, math.degrees(math.atan2(v0[0], v0[1])), 25.0):
            v = (L * math.sin(math.radians(ang)), L * math.cos(math.radians(ang)))
            lags = [lag_of(oc_path(v, *r), r[2]) for r in runs.values()]
            mean = [sum(c[i] for c in lags) / len(lags) for i in range(len(t))]
            p, tp = peak(t, mean)
            print("rest T1 -> C0-C1 %.2f cm at %.1f deg from vertical: mean-curve lag peak %.1f deg at %.1f ms" % (
                L, ang, p, tp))
    for k, (dx, dz, hr) in runs.items():
        path = oc_path(v0, dx, dz, hr)
        ih = t.index(peak(t, hr)[1])
        centre, radius = circle_fit(path[:ih + 1])
        p, tp = peak(t, lag_of(path, hr, centre))
        print("%s: circle pivot (0-%.1f ms) at (%.2f, %.2f) cm from the T1 point, radius %.2f cm: lag peak %.1f deg "
              "at %.1f ms" % (k, t[ih], centre[0], centre[1], radius, p, tp))
    if len(sys.argv) > 2:
        with open(sys.argv[2]) as f:
            rows = list(csv.reader(line for line in f if not line.startswith("#")))
        col = {h.split(" [")[0]: i for i, h in enumerate(rows[0])}
        v = [[float(x) for x in r] for r in rows[1:]]
        get = lambda n: [r[col[n]] for r in v]
        der = nf.neck_rotation(get("head_disp_x"), get("head_disp_z"), get("head_rot_y"))
        print("%s: max |derived neck rotation - neck_rot_y| %.3f deg" % (
            sys.argv[2], max(abs(a - b) for a, b in zip(der, get("neck_rot_y")))))


if __name__ == "__main__":
    main()
