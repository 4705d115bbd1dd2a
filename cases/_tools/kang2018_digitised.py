#!/usr/bin/env python3
"""Converter of the Kang 2018 PMHS head-neck digitised files
(../shared/data/kang2018-pmhs-head-neck/, saferhbm/validation c6b2675) into
a neckval case's reference and input files.

The digitised format (side.csv, oblique.csv): `;`-separated, a UTF-8 BOM
on the first cell, three header rows (channel name; PMHS number; X = time
in ms or Y = value), then rows of numbers padded with NaN (or empty cells):
each (channel, PMHS) pair is its own curve with its own irregular time
points. front.csv holds corridor polygons instead: one header row of
`time_<ch>;<ch>` pairs, each pair a closed outline (out along one boundary,
back along the other).

What it writes (all or nothing: every file goes to a temporary name and is
renamed only once every file has been made; a malformed input leaves no
output and exits 2 with `file:row N: reason`):
- curves mode (side, oblique):
    reference/mean.csv      mean of PMHS 1 and 2, each linearly interpolated
                            at 0.1 ms over 0..T ms (the peer's resampling)
    reference/runs/PMHS<n>.csv  each specimen's curves on the same grid
    reference/digitised/<file>  the digitised file, copied unchanged
- corridor mode (front): reference/corridor.csv (<ch>_lower, <ch>_upper on
  the 0.1 ms grid) and reference/mean.csv (the corridors' midline: DERIVED,
  not a measured mean; the report labels it so).
- twist mode (twist.csv: one header row of x;y pairs `rotation;torsion`,
  `rot_time;rot`, `mom_time;mom`, PMHS 3 only): reference/mean.csv, the one
  specimen's rotation and moment time curves at 0.1 ms (the "mean" of one
  run: the file the case reads); the torsion-rotation curve stays in the
  copied digitised file.
- --pulse FILE: input/sled_accel.csv, curve 1500 (ordinate x 10 m/s^2, in g)
  on its own points from t = 0.
- --twist FILE: curve 1510 (the twist test's sled angular velocity, rad/ms)
  as input/twist_angaccel.csv: its angular acceleration about the model's
  z (up) on a 0.1 ms grid, by central differences of the curve linearly
  interpolated, with the sign that turns the base positively about J211 z
  (down); input/sled_accel.csv then holds a sled that does not translate.
  The double integral is checked against the curve's own integral and both
  are written to reference/conventions.txt.

Digitising artefacts kept visible: a curve whose time goes back (the
digitiser stepped back on a steep flank, up to 1.6 ms here) is sorted by
time, and the count is printed and written to reference/conventions.txt;
points at an equal time keep the first.

Python 3 standard library only. Tests: tests/io/test_kang_digitised.sh
(run by ctest).
"""
import argparse
import bisect
import math
import os
import shutil
import sys

G = 9.80665


class FormatError(Exception):
    pass


def fail(path, row, reason):
    raise FormatError("%s:row %d: %s" % (path, row, reason))


def number(path, row, col, text):
    t = text.strip()
    if t == "" or t.lower() == "nan":
        return None
    try:
        v = float(t)
    except ValueError:
        fail(path, row, "column %d: '%s' is not a number (expected a number, NaN or an empty cell)" % (col + 1, t))
    if not math.isfinite(v):
        fail(path, row, "column %d: '%s' is not finite" % (col + 1, t))
    return v


def read_rows(path):
    try:
        with open(path, encoding="utf-8-sig", newline="") as f:
            text = f.read()
    except OSError as e:
        raise FormatError("%s:row 0: cannot read (%s)" % (path, e.strerror))
    except UnicodeDecodeError:
        raise FormatError("%s:row 0: not UTF-8 text" % path)
    rows = [line.rstrip("\r").split(";") for line in text.split("\n")]
    while rows and rows[-1] == [""]:
        rows.pop()
    if not rows:
        fail(path, 1, "empty file")
    return rows


def read_pairs(path, rows, first, keys, out, name):
    """Rows first.. of (x, y) column pairs into out[keys[pair]]: both cells a
    number or both padding, and padding only at a curve's end."""
    n = 2 * len(keys)
    ended = set()
    for r in range(first, len(rows)):
        row = rows[r]
        if len(row) != n:
            fail(path, r + 1, "%d columns; expected %d" % (len(row), n))
        for j in range(0, n, 2):
            x, y = number(path, r + 1, j, row[j]), number(path, r + 1, j + 1, row[j + 1])
            key = keys[j // 2]
            if (x is None) != (y is None):
                fail(path, r + 1, "%s: an X without its Y or a Y without its X" % name(key))
            if x is None:
                ended.add(key)
                continue
            if key in ended:
                fail(path, r + 1, "%s: a point after the NaN padding (padding must end a curve)" % name(key))
            out[key].append((x, y))


def read_curves(path):
    """{(channel, pmhs): [(t_ms, y), ...]} sorted by time, and the number of
    back-steps sorted away per curve."""
    rows = read_rows(path)
    if len(rows) < 4:
        fail(path, len(rows), "%d rows; expected three header rows (channel; PMHS; X/Y) and data" % len(rows))
    names, pmhs, xy = rows[0], rows[1], rows[2]
    n = len(names)
    if n % 2 or n == 0:
        fail(path, 1, "%d columns; expected (X, Y) pairs" % n)
    for r, row in ((2, pmhs), (3, xy)):
        if len(row) != n:
            fail(path, r, "%d columns; the channel row has %d" % (len(row), n))
    curves, steps = {}, {}
    for j in range(0, n, 2):
        # An X, Y pair names one channel (a time curve), or two (an x-y
        # curve, e.g. side.csv's corr_rot1;ccorr_mom1 moment-rotation pairs).
        ch = names[j].strip()
        if not ch or not names[j + 1].strip():
            fail(path, 1, "columns %d-%d: '%s', '%s'; expected a channel name on both columns of an X, Y pair" %
                 (j + 1, j + 2, names[j], names[j + 1]))
        if names[j + 1].strip() != ch:
            ch += "/" + names[j + 1].strip()
        if pmhs[j].strip() != pmhs[j + 1].strip() or not pmhs[j].strip().isdigit():
            fail(path, 2, "columns %d-%d: PMHS '%s', '%s'; expected one PMHS number on both" %
                 (j + 1, j + 2, pmhs[j], pmhs[j + 1]))
        if xy[j].strip() != "X" or xy[j + 1].strip() != "Y":
            fail(path, 3, "columns %d-%d: '%s', '%s'; expected X then Y" % (j + 1, j + 2, xy[j], xy[j + 1]))
        key = (ch, int(pmhs[j]))
        if key in curves:
            fail(path, 2, "columns %d-%d: channel %s PMHS %d a second time" % (j + 1, j + 2, ch, key[1]))
        curves[key] = []
    read_pairs(path, rows, 3, list(curves), curves, lambda k: "%s PMHS %d" % k)
    for key, pts in curves.items():
        if len(pts) < 2:
            fail(path, 4, "%s PMHS %d: %d points; expected at least 2" % (key[0], key[1], len(pts)))
        steps[key] = sum(1 for a, b in zip(pts, pts[1:]) if b[0] <= a[0])
        srt = sorted(pts, key=lambda p: p[0])
        curves[key] = [p for k, p in enumerate(srt) if k == 0 or p[0] > srt[k - 1][0]]
    return curves, steps


def read_polygons(path):
    """{channel: [(x, y), ...]} from `time_<ch>;<ch>` (or any x;y) column pairs."""
    rows = read_rows(path)
    names = rows[0]
    n = len(names)
    if n % 2 or n == 0:
        fail(path, 1, "%d columns; expected (x, y) pairs" % n)
    polys = {names[j + 1].strip(): [] for j in range(0, n, 2)}
    read_pairs(path, rows, 1, [names[j + 1].strip() for j in range(0, n, 2)], polys, str)
    return polys


def interp(pts, t):
    xs = [p[0] for p in pts]
    if t <= xs[0]:
        return pts[0][1]
    if t >= xs[-1]:
        return pts[-1][1]
    k = bisect.bisect_right(xs, t)
    (x0, y0), (x1, y1) = pts[k - 1], pts[k]
    return y0 + (y1 - y0) * (t - x0) / (x1 - x0)


def split_outline(path, name, pts):
    """A closed corridor outline -> (lower, upper) boundaries, each sorted by
    time: the outline runs out to its latest time and back."""
    imax = max(range(len(pts)), key=lambda k: pts[k][0])
    a = sorted(pts[: imax + 1])
    b = sorted(pts[imax:])
    if len(a) < 2 or len(b) < 2:
        raise FormatError("%s: corridor %s does not go out and back in time" % (path, name))
    return a, b


class Output:
    """Files written to temporary names, renamed together at commit()."""

    def __init__(self, root):
        self.root, self.files = root, []

    def write(self, rel, text):
        p = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        tmp = p + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        self.files.append((tmp, p))

    def copy(self, src, rel):
        p = os.path.join(self.root, rel)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        shutil.copyfile(src, p + ".tmp")
        self.files.append((p + ".tmp", p))

    def discard(self):
        for tmp, _ in self.files:
            if os.path.exists(tmp):
                os.remove(tmp)

    def commit(self):
        for tmp, p in self.files:
            os.replace(tmp, p)


def table(comment, names, units, t_ms, cols, tfmt="%.1f"):
    out = ["# " + line for line in comment.strip().split("\n")]
    out.append(",".join(["time [ms]"] + ["%s [%s]" % (n, u) for n, u in zip(names, units)]))
    for k, t in enumerate(t_ms):
        out.append(",".join([tfmt % t] + ["%.6g" % c[k] for c in cols]))
    return "\n".join(out) + "\n"


def read_curve(path):
    """An extracted LS-DYNA curve (`time_ms,ordinate_raw` after comment
    lines): its points from t = 0, a repeated time keeping the first."""
    rows = [r for r in read_rows(path) if r and not r[0].startswith("#")]
    pts = []
    for k, r in enumerate(rows[1:]):
        cells = r[0].split(",")
        if len(cells) != 2:
            raise FormatError("%s:row %d: expected time_ms,ordinate_raw" % (path, k + 3))
        t, y = float(cells[0]), float(cells[1])
        if t >= 0 and (not pts or t > pts[-1][0]):
            pts.append((t, y))
    return pts


def parse_map(items):
    """'ax=head_accel_y:g:-1' -> (data name, channel, unit, sign)."""
    out = []
    for it in items:
        d, rest = it.split("=", 1)
        ch, unit, sign = rest.split(":")
        out.append((d, ch, unit, float(sign)))
    return out


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("source", help="the digitised file")
    ap.add_argument("--out", required=True, help="the case folder")
    ap.add_argument("--mode", choices=["curves", "corridors", "twist"], default="curves")
    ap.add_argument("--map", action="append", default=[],
                    help="DATA=CHANNEL:UNIT:SIGN (the column DATA written as CHANNEL [UNIT], times SIGN)")
    ap.add_argument("--t-end", type=float, default=195.0, help="grid end, ms")
    ap.add_argument("--pulse", help="sled_pulse_curve1500.csv: also write input/sled_accel.csv")
    ap.add_argument("--twist", help="twist_curve1510.csv: also write input/twist_angaccel.csv (and a still sled)")
    a = ap.parse_args(argv)
    grid = [k * 0.1 for k in range(int(round(a.t_end / 0.1)) + 1)]
    maps = parse_map(a.map)
    out = Output(a.out)
    src = os.path.basename(a.source)
    note = []
    try:
        if a.mode == "curves":
            curves, steps = read_curves(a.source)
            for d, _, _, _ in maps:
                for p in (1, 2):
                    if (d, p) not in curves:
                        raise FormatError("%s: no channel %s PMHS %d (asked by --map)" % (a.source, d, p))
            runs = {}
            for p in (1, 2):
                cols = [[s * interp(curves[(d, p)], t) for t in grid] for d, _, _, s in maps]
                runs[p] = cols
                for d, ch, _, _ in maps:
                    pts = curves[(d, p)]
                    note.append("%s PMHS %d -> %s: %d digitised points, %.1f .. %.1f ms, %d time back-steps sorted" %
                                (d, p, ch, len(pts), pts[0][0], pts[-1][0], steps[(d, p)]))
                out.write("reference/runs/PMHS%d.csv" % p, table(
                    "PMHS %d of Kang et al. 2018 (IRCOBI paper 21), DIGITISED from the paper's figures (%s of\n"
                    "saferhbm/validation c6b2675), each curve linearly interpolated at 0.1 ms; SAE J211 axes\n"
                    "as the data (x forward, y right, z down; the case's channels map the model's axes onto them).\n"
                    "Made by cases/_tools/kang2018_digitised.py" % (p, src),
                    [m[1] for m in maps], [m[2] for m in maps], grid, cols))
            mean = [[0.5 * (x + y) for x, y in zip(c1, c2)] for c1, c2 in zip(runs[1], runs[2])]
            out.write("reference/mean.csv", table(
                "Mean of PMHS 1 and 2 of Kang et al. 2018, each DIGITISED curve (%s of saferhbm/validation\n"
                "c6b2675) linearly interpolated at 0.1 ms first (the peer's resampling); SAE J211 axes as the\n"
                "data (x forward, y right, z down). Made by cases/_tools/kang2018_digitised.py" % src,
                [m[1] for m in maps], [m[2] for m in maps], grid, mean))
            out.copy(a.source, "reference/digitised/" + src)
        elif a.mode == "twist":
            polys = read_polygons(a.source)
            cols = []
            for d, ch, unit, sgn in maps:
                if d not in polys:
                    raise FormatError("%s: no curve %s (asked by --map)" % (a.source, d))
                pts = sorted(polys[d])
                if len(pts) < 5:
                    raise FormatError("%s: curve %s has %d points; expected at least 5" % (a.source, d, len(pts)))
                cols.append([sgn * interp(pts, t) for t in grid])
                note.append("%s -> %s: %d digitised points, %.1f .. %.1f ms" % (d, ch, len(pts), pts[0][0], pts[-1][0]))
            out.write("reference/mean.csv", table(
                "PMHS 3 of Kang et al. 2018 (IRCOBI paper 21), twist test, DIGITISED from the paper's figures\n"
                "(%s of saferhbm/validation c6b2675), each curve linearly interpolated at 0.1 ms: the one\n"
                "specimen of this test, not a mean. SAE J211 axes as the data (z down). Made by\n"
                "cases/_tools/kang2018_digitised.py" % src, [m[1] for m in maps], [m[2] for m in maps], grid, cols))
            out.copy(a.source, "reference/digitised/" + src)
        else:
            polys = read_polygons(a.source)
            lo_hi, names, units, mids = [], [], [], []
            for d, ch, unit, s in maps:
                if d not in polys:
                    raise FormatError("%s: no corridor %s (asked by --map)" % (a.source, d))
                b1, b2 = split_outline(a.source, d, polys[d])
                v1 = [s * interp(b1, t) for t in grid]
                v2 = [s * interp(b2, t) for t in grid]
                lo = [min(x, y) for x, y in zip(v1, v2)]
                hi = [max(x, y) for x, y in zip(v1, v2)]
                lo_hi += [lo, hi]
                names += [ch + "_lower", ch + "_upper"]
                units += [unit, unit]
                mids.append([0.5 * (x + y) for x, y in zip(lo, hi)])
                note.append("%s -> %s: outline of %d points split at its latest time (%.1f ms)" %
                            (d, ch, len(polys[d]), max(p[0] for p in polys[d])))
            out.write("reference/corridor.csv", table(
                "Corridors of Kang et al. 2018 frontal tests, DIGITISED outlines (%s of saferhbm/validation\n"
                "c6b2675) split into lower and upper boundaries and interpolated at 0.1 ms; SAE J211 axes as\n"
                "the data (x forward, y right, z down). Made by cases/_tools/kang2018_digitised.py" % src, names, units, grid, lo_hi))
            out.write("reference/mean.csv", table(
                "MIDLINE of the Kang 2018 frontal corridors (DERIVED: (lower + upper) / 2 of\n"
                "reference/corridor.csv; NOT a measured mean, the folder has no frontal traces).\n"
                "Made by cases/_tools/kang2018_digitised.py", [m[1] for m in maps], [m[2] for m in maps],
                grid, mids))
            out.copy(a.source, "reference/digitised/" + src)
        if a.pulse:
            pts = [(t, y * 10.0 / G) for t, y in read_curve(a.pulse)]
            out.write("input/sled_accel.csv", table(
                "Sled (T1 pot) acceleration of Kang 2018, curve 1500 of saferhbm/validation c6b2675\n"
                "dyna/Kang-2018.key: ordinate_raw x 10 m/s^2 (SFO 0.01 mm/ms^2), from t = 0 (the FE model's\n"
                "300 ms settling offset removed); points at an equal time keep the first. Along the pulse\n"
                "direction, positive = the direction the sled accelerates. Made by cases/_tools/kang2018_digitised.py",
                ["sled_accel"], ["g"], [p[0] for p in pts], [[p[1] for p in pts]], "%.3f"))
        if a.twist:
            pts = read_curve(a.twist)
            h = 0.1
            tg = [k * h for k in range(int(round(a.t_end / h)) + 1)]
            w = [interp(pts, t) * 1e3 for t in tg]  # rad/s about J211 z (down)
            # Central differences (one-sided at the ends), in rad/s^2 about the model's z (up) = -J211 z.
            acc = [-(w[min(k + 1, len(w) - 1)] - w[max(k - 1, 0)]) / ((min(k + 1, len(w) - 1) - max(k - 1, 0)) * h * 1e-3)
                   for k in range(len(w))]
            # The drive integrates a linear between samples exactly: check its double integral.
            vel, ang, ang_curve, worst = 0.0, 0.0, 0.0, 0.0
            for k in range(1, len(tg)):
                dt = h * 1e-3
                ang += dt * vel + dt * dt * (2 * acc[k - 1] + acc[k]) / 6
                vel += 0.5 * dt * (acc[k - 1] + acc[k])
                ang_curve += 0.5 * dt * (w[k - 1] + w[k])
                worst = max(worst, abs(-ang - ang_curve))
            note.append("twist input: curve 1510 read as the sled's angular velocity in rad/ms about J211 z, %d points; "
                        "its integral %.2f deg at %.0f ms; the written acceleration's exact double integral (about J211 z) "
                        "differs from it by at most %.4f deg" % (len(pts), math.degrees(ang_curve), tg[-1],
                                                                   math.degrees(worst)))
            out.write("input/twist_angaccel.csv", table(
                "Sled (T1 pot) angular acceleration of the Kang 2018 twist test about the MODEL's z (up) = -J211 z:\n"
                "curve 1510 of saferhbm/validation c6b2675 dyna/Kang-2018.key (SFO 1; read as the angular velocity\n"
                "in rad/ms about J211 z: its integral, 87 deg at 85 ms, matches the digitised rotation), linearly\n"
                "interpolated at 0.1 ms and differentiated by central differences. Made by\n"
                "cases/_tools/kang2018_digitised.py", ["t1_angaccel_z"], ["rad/s^2"], tg, [acc]))
            out.write("input/sled_accel.csv", table(
                "The twist test's sled does not translate (BC_twist_halo_fix.key of saferhbm/validation c6b2675:\n"
                "only the rotation about z is prescribed): zero along the slide. Made by\n"
                "cases/_tools/kang2018_digitised.py", ["sled_accel"], ["g"], [0.0, tg[-1]], [[0.0, 0.0]], "%.3f"))
        out.write("reference/conventions.txt", "Digitised curves read from %s\n" % src + "\n".join(note) + "\n")
    except (FormatError, ValueError) as e:
        out.discard()
        sys.stderr.write("kang2018_digitised.py: error: %s\n" % e)
        return 2
    out.commit()
    for line in note:
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
