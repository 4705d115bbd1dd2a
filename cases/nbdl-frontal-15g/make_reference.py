#!/usr/bin/env python3
"""Builds the NBDL 15 g frontal case's input, reference runs and corridors
from the measured files in data/ (copied unchanged from
/work/shared/data/nbdl-15g-frontal/, see data/README.source.md).

Writes (all derived from measured data; every file says how in '#' lines):
  input/t1_accel_mean.csv     mean of the 5 runs' T1 x (and z) acceleration
  input/t1_rot_mean.csv       mean of the 5 runs' T1 rotation and its angular acceleration
  reference/mean.csv          pointwise mean of the 5 runs, one column per channel
  reference/runs/<id>.csv     each run, the same columns
  reference/corridor_sd.csv   <channel>_lower/_upper = mean -/+ 1 sample SD (n-1)
  reference/corridor_envelope.csv  <channel>_lower/_upper = pointwise min/max
  reference/conventions.txt   the numbers that establish the axis/sign conventions

Python 3 standard library only. Run from anywhere:
  python3 cases/nbdl-frontal-15g/make_reference.py
"""
import csv
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data")
G = 9.80665
DT = 0.5e-3  # s, sampling of the files

# The model's initial geometry (models/dejager-10body.toml, seed 002 Table 1
# and Table 4, Wismans head): used ONLY to derive the volunteers' neck
# rotation, which the files do not contain (see neck_rotation()).
# (s_x, s_z) [cm] of each body's origin in its lower body's frame, theta_y [deg].
CHAIN_ABOVE_T1 = [  # C7 .. C0 (head)
    (0.07, 1.78, 5.00), (-0.26, 1.72, -3.50), (-0.07, 1.45, -3.25), (-0.20, 1.39, -5.00),
    (-0.20, 1.35, -5.00), (-0.20, 1.32, -19.50), (0.07, 1.58, -12.00), (0.13, 1.32, 17.50)]
T1_THETA = 25.75          # deg, T1 relative to T2 (lab)
HEAD_CG = (2.30, 5.50)    # cm, Wismans head cg in the head frame (x, z), Table 4


def load(name):
    with open(os.path.join(DATA, name + ".csv")) as f:
        rows = list(csv.reader(f))
    head = rows[0]
    vals = [[float(x) for x in r] for r in rows[1:] if r]
    t = [v[0] for v in vals]
    ids = [h.split()[0] for h in head[1:]]
    return t, {k: [v[i + 1] for v in vals] for i, k in enumerate(ids)}, ids


def cumtrapz(y):
    out = [0.0]
    for i in range(1, len(y)):
        out.append(out[-1] + 0.5 * DT * (y[i] + y[i - 1]))
    return out


def rot_y(th, v):  # rotate (x, z) by th about y: z toward x for th > 0
    x, z = v
    return (math.cos(th) * x + math.sin(th) * z, -math.sin(th) * x + math.cos(th) * z)


def initial_oc_from_t1():
    """C0-C1 joint (head origin) relative to the T1 origin, lab axes, cm."""
    th = math.radians(T1_THETA)
    p = (0.0, 0.0)
    for sx, sz, dth in CHAIN_ABOVE_T1:
        d = rot_y(th, (sx, sz))
        p = (p[0] + d[0], p[1] + d[1])
        th += math.radians(dth)
    return p, th  # th: head frame angle at rest (0 for Table 1)


def neck_rotation(dx_mm, dz_mm, head_rot_deg):
    """Rotation about y of the line T1 origin -> C0-C1 joint, from t = 0.

    Derived: head cg position = its initial position (MODEL geometry, above)
    plus the measured displacement; the C0-C1 joint = cg - R(head rot) * cg
    offset. The files hold no condyle position, so the initial T1 -> condyle
    vector is the model's, an assumption."""
    oc0, th0 = initial_oc_from_t1()
    c0 = rot_y(th0, HEAD_CG)
    cg0 = (oc0[0] + c0[0], oc0[1] + c0[1])
    ang0 = math.atan2(oc0[0], oc0[1])
    out = []
    for dx, dz, hr in zip(dx_mm, dz_mm, head_rot_deg):
        cg = (cg0[0] + dx / 10, cg0[1] + dz / 10)
        c = rot_y(th0 + math.radians(hr), HEAD_CG)
        oc = (cg[0] - c[0], cg[1] - c[1])
        out.append(math.degrees(math.atan2(oc[0], oc[1]) - ang0))
    return out


def cfc_filter(x, cfc, dt):
    """SAE J211-1 CFC filter: 2-pole Butterworth run forward and backward."""
    wd = 2 * math.pi * cfc * 2.0775
    wa = math.sin(wd * dt / 2) / math.cos(wd * dt / 2)
    den = 1 + math.sqrt(2) * wa + wa * wa
    a0 = wa * wa / den
    b1 = -2 * (wa * wa - 1) / den
    b2 = (-1 + math.sqrt(2) * wa - wa * wa) / den

    def one(u):
        y = list(u)
        for i in range(2, len(u)):
            y[i] = a0 * (u[i] + 2 * u[i - 1] + u[i - 2]) + b1 * y[i - 1] + b2 * y[i - 2]
        return y
    return one(one(x)[::-1])[::-1]


def angular_acceleration(rot_deg, cfc=60, pad=200):
    """Second central difference of the CFC-filtered rotation [rad/s^2].
    Padded with rest before t = 0 and an odd reflection after the end (no
    step for the filter there)."""
    th = [math.radians(v) for v in rot_deg]
    ext = [0.0] * pad + th + [2 * th[-1] - th[-1 - k] for k in range(1, pad + 1)]
    f = cfc_filter(ext, cfc, DT)[pad:pad + len(th)]
    al = [0.0] + [(f[i + 1] - 2 * f[i] + f[i - 1]) / DT ** 2 for i in range(1, len(f) - 1)]
    return al + [al[-1]]


def integrate_exact(al):
    """Angle from rest for an acceleration linear between samples (as the
    simulation's drive integrates it)."""
    w, q = 0.0, [0.0]
    for i in range(1, len(al)):
        q.append(q[-1] + DT * w + DT * DT * (2 * al[i - 1] + al[i]) / 6)
        w += 0.5 * DT * (al[i] + al[i - 1])
    return q


def write(path, comments, t_ms, cols):
    with open(path, "w") as f:
        for c in comments:
            f.write("# " + c + "\n")
        f.write(",".join(["time [ms]"] + [n + " [" + u + "]" for n, u, _ in cols]) + "\n")
        for k, t in enumerate(t_ms):
            f.write(",".join(["%g" % t] + ["%.6g" % v[k] for _, _, v in cols]) + "\n")


def main():
    raw = {}
    t = None
    for name in ["t1_xaccel", "t1_zaccel", "t1_xdisp", "t1_zdisp", "t1_yrotdisp", "head_xaccel",
                 "head_zaccel", "head_yrotaccel", "head_xdisp", "head_zdisp", "head_yrotdisp"]:
        t, raw[name], ids = load(name)
    n = len(t)
    src = ("measured: NBDL 15 g frontal volunteer runs LX1635-LX1639 (Ewing & Thomas 1972; NHTSA "
           "database; ARCGen repo IMMC-UWaterloo/ARCGen commit 3c1aa17, TestCases/NBDL 15g Frontal), "
           "copied unchanged in data/ from /work/shared/data/nbdl-15g-frontal/")

    # ---- conventions: the numbers that establish them
    lines = []
    for k in ids:
        ax = [G * a for a in raw["t1_xaccel"][k]]
        vx = cumtrapz(ax)
        xx = cumtrapz(vx)
        worst = {}
        for comp in ("x", "z"):
            rel = [G * (h - b) for h, b in zip(raw["head_%saccel" % comp][k], raw["t1_%saccel" % comp][k])]
            d = cumtrapz(cumtrapz(rel))
            worst[comp] = max(abs(1e3 * d[i] - raw["head_%sdisp" % comp][k][i]) for i in range(n))
        rot = cumtrapz(cumtrapz(raw["head_yrotaccel"][k]))
        wr = max(abs(math.degrees(rot[i]) - raw["head_yrotdisp"][k][i]) for i in range(n))
        i200 = t.index(200.0)
        lines.append("%s: T1 x velocity change at 200 ms %.2f m/s, T1 lab x travel %.3f m, t1_xdisp "
                     "%.1f mm; max |int2(head_a - T1_a) - head_disp| x %.2f mm, z %.2f mm; "
                     "max |int2(head_yrotaccel) - head_yrotdisp| %.2f deg" % (
                         k, vx[i200], xx[i200], raw["t1_xdisp"][k][i200], worst["x"], worst["z"], wr))
    with open(os.path.join(HERE, "reference", "conventions.txt"), "w") as f:
        f.write("Checks made by make_reference.py on data/ (trapezoid double integration, 0.5 ms):\n")
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))

    # ---- input: mean of the five runs
    mean = lambda name: [sum(raw[name][k][i] for k in ids) / len(ids) for i in range(n)]
    write(os.path.join(HERE, "input", "t1_accel_mean.csv"),
          ["DERIVED from measured data: pointwise mean of the T1 acceleration of the 5 NBDL runs "
           "LX1635-LX1639 (data/t1_xaccel.csv, data/t1_zaccel.csv), made by make_reference.py.",
           "Laboratory frame: x forward (the volunteer faces +x), z up; the sled is accelerated toward "
           "-x (15 g -Gx), so t1_accel_x is negative; zero at rest (gravity not included).",
           "t1_accel_z is kept for information only: it holds instrumentation spikes (+/-100 g) and is "
           "NOT applied (as in seed 002)."],
          t, [("t1_accel_x", "g", mean("t1_xaccel")), ("t1_accel_z", "g", mean("t1_zaccel"))])

    # T1 rotation (flexion positive, about lab y): mean of the five runs and
    # the angular acceleration that reproduces it (for the diagnosis effect
    # base_rotation; seed 002 does not apply it).
    rot = mean("t1_yrotdisp")
    alpha = angular_acceleration(rot)
    back = integrate_exact(alpha)
    err = max(abs(math.degrees(back[i]) - rot[i]) for i in range(n))
    write(os.path.join(HERE, "input", "t1_rot_mean.csv"),
          ["DERIVED from measured data: pointwise mean of the T1 rotation about y of the 5 NBDL runs "
           "LX1635-LX1639 (data/t1_yrotdisp.csv; positive = flexion, forward), made by make_reference.py.",
           "t1_angaccel_y: second central difference of t1_rot_y after a CFC 60 filter (SAE J211-1); "
           "its exact double integral reproduces t1_rot_y within %.3f deg over 0-%g ms." % (err, t[-1]),
           "Not applied by the case's own simulation (seed 002 neglects it): the diagnosis effect "
           "base_rotation applies it to the base about the T1 origin."],
          t, [("t1_rot_y", "deg", rot), ("t1_angaccel_y", "rad/s^2", alpha)])
    print("T1 rotation: mean peak %.1f deg; int2(alpha) within %.3f deg" % (max(rot), err))

    # ---- reference channels per run
    def channels(k):
        hx, hz = raw["head_xaccel"][k], raw["head_zaccel"][k]
        dx, dz, hr = raw["head_xdisp"][k], raw["head_zdisp"][k], raw["head_yrotdisp"][k]
        nr = neck_rotation(dx, dz, hr)
        return [
            ("head_accel_x", "g", hx),
            ("head_accel_z", "g", hz),
            ("head_accel_res", "g", [math.hypot(a, b) for a, b in zip(hx, hz)]),
            ("head_angaccel_y", "rad/s^2", raw["head_yrotaccel"][k]),
            ("head_disp_x", "mm", dx),
            ("head_disp_z", "mm", dz),
            ("head_rot_y", "deg", hr),
            ("neck_rot_y", "deg", nr),
            ("head_lag", "deg", [a - b for a, b in zip(nr, hr)]),
        ]
    note = ["Channels (signs as case.toml): head_accel_* head cg linear acceleration, laboratory "
            "frame, sled included, zero at rest; head_accel_res = sqrt(x^2 + z^2) DERIVED (y not "
            "measured); head_angaccel_y about lab y (left), positive = flexion (chin down); head_disp_* "
            "head cg displacement from t = 0 relative to the T1 origin, lab axes (checked: = double "
            "integral of head minus T1 acceleration, conventions.txt); head_rot_y head rotation about y "
            "from t = 0, lab frame (= T1 anatomical frame, which stays parallel to the lab); neck_rot_y "
            "and head_lag = neck_rot_y - head_rot_y DERIVED with the MODEL's initial T1 -> condyle "
            "geometry (the files hold no condyle position): an assumption, see make_reference.py."]
    per_run = {k: channels(k) for k in ids}
    for k in ids:
        write(os.path.join(HERE, "reference", "runs", k + ".csv"),
              [src, "Run " + k + ", one column per case channel."] + note, t, per_run[k])
    names = [(c[0], c[1]) for c in per_run[ids[0]]]
    mcols, sdcols, envcols = [], [], []
    for j, (name, unit) in enumerate(names):
        runs = [per_run[k][j][2] for k in ids]
        m = [sum(r[i] for r in runs) / len(runs) for i in range(n)]
        sd = [math.sqrt(sum((r[i] - m[i]) ** 2 for r in runs) / (len(runs) - 1)) for i in range(n)]
        mcols.append((name, unit, m))
        sdcols += [(name + "_lower", unit, [a - b for a, b in zip(m, sd)]),
                   (name + "_upper", unit, [a + b for a, b in zip(m, sd)])]
        envcols += [(name + "_lower", unit, [min(r[i] for r in runs) for i in range(n)]),
                    (name + "_upper", unit, [max(r[i] for r in runs) for i in range(n)])]
    write(os.path.join(HERE, "reference", "mean.csv"),
          [src, "DERIVED: pointwise mean of the 5 runs (same time axis, no alignment; T1 x "
           "acceleration of all five crosses -1 g at 51.0-53.5 ms)."] + note, t, mcols)
    write(os.path.join(HERE, "reference", "corridor_sd.csv"),
          [src, "DERIVED corridor: pointwise mean -/+ 1 sample standard deviation (divisor n-1 = 4) "
           "of the 5 runs, no time alignment."] + note, t, sdcols)
    write(os.path.join(HERE, "reference", "corridor_envelope.csv"),
          [src, "DERIVED corridor: pointwise minimum and maximum of the 5 runs (envelope, the method "
           "of seed 002's volunteer envelopes), no time alignment."] + note, t, envcols)
    oc0, _ = initial_oc_from_t1()
    print("model initial C0-C1 joint from T1 origin (x, z) = (%.2f, %.2f) cm" % oc0)


if __name__ == "__main__":
    main()
