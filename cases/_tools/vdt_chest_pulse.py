#!/usr/bin/env python3
"""Reconstructs the VDT 10 Gz chest z acceleration (seed 000 Figure 3.3, lost).

Pulse family (RECONSTRUCTED, not measured), as an accelerometer on the chest
reads it along the spinal (z, up) axis, in g, t = 0 at impact:
  t < 0            free fall: reads 0 (the model starts at impact from free fall)
  0 <= t <= tp       r(t) = A sin^2(pi t / (2 tp))                 rise to the peak A at tp
  tp < t <= tp + tf  r(t) = 1 + (A - 1) cos^2(pi (t - tp) / (2 tf)) fall to 1 g
  t > tp + tf        r(t) = 1                                      seat at rest on the stop
The impact speed follows: v0 = int (r - 1) g dt = g (A tp/2 + (A - 1) tf/2 - tp).
One VDT test, one impact speed: the carriage falls freely and is stopped by
the water decelerator, and the drop height sets the impact speed (seed 000
sec. 4.1); whatever the subject's compliance, his chest starts at the
carriage's speed and ends at rest, so the integral above is the same for
every subject of the nominal 10 Gz test. With --impact-speed V0 the fall
time follows from A and tp:
  tf = 2 (V0/g - A tp/2 + tp) / (A - 1),
and A [g] and tp [s] are CALIBRATED (--calibrate) so that ONE published run
of the case reproduces its published head z peak value and time; every
other configuration is then a prediction. Without --impact-speed, tf = tp
(a symmetric haversine; each subject then implies his own impact speed:
7.9 m/s for L7, 12.9 m/s for B9, the reconstruction this replaces).
The shared V0 = 9.183 m/s is DERIVED from the Table 2.1 human mean chest z
peak (13.49 G at 78.1 ms, 14 subjects "tested under similar conditions")
with a symmetric haversine ASSUMED for the mean: V0 = g tp (A - 3/2).

Usage:
  vdt_chest_pulse.py --peak A --fall TF [--peak-time 0.0781 --dt 1e-4 --t-end 0.3] --title ... > pulse.csv
  vdt_chest_pulse.py --calibrate CASE_DIR --variant NAME --target G MS [--impact-speed V0]
                     [--neckval build/neckval] [--channel head_accel_z]
     iterates A, tp (Newton, finite differences) until the variant's peak of
     the channel is within 0.005 g and 0.05 ms of the target, writing
     CASE_DIR/input/pulse.csv at every step (the final one is kept).
"""
import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile

G0 = 9.80665


def pulse(A, tp, tf, t):
    if t <= 0:
        return 0.0
    if t <= tp:
        return A * math.sin(math.pi * t / (2 * tp)) ** 2
    if t <= tp + tf:
        return 1 + (A - 1) * math.cos(math.pi * (t - tp) / (2 * tf)) ** 2
    return 1.0


def write(path, A, tp, tf, dt, t_end, title, note):
    n = int(round(t_end / dt)) + 1
    v0 = G0 * (A * tp / 2 + (A - 1) * tf / 2 - tp)
    with open(path, "w") as f:
        f.write(f"# {title}: chest z acceleration as an accelerometer reads it (free fall = 0, rest = +1 g), RECONSTRUCTED\n")
        f.write(f"# by cases/_tools/vdt_chest_pulse.py: haversine rise to A = {A:.5f} g at tp = {tp * 1e3:.2f} ms, fall to 1 g over tf = {tf * 1e3:.4f} ms,\n")
        f.write(f"# after a free-fall lead-in; implied impact speed {v0:.4f} m/s. {note}\n")
        f.write("# sign: positive = acceleration toward the head (up), the seed's +z\n")
        f.write("time [s],chest_accel_z [g]\n")
        for i in range(n):
            t = i * dt
            f.write(f"{t:.4f},{pulse(A, tp, tf, t):.6f}\n")


def peak(neckval, case, variant, channel):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "o.csv")
        subprocess.run([neckval, "simulate", case, "--variant", variant, "--out", out], check=True,
                       stdout=subprocess.DEVNULL)
        with open(out) as f:
            rows = [r for r in csv.reader(l for l in f if not l.startswith("#"))]
        head = rows[0]
        ti = 0
        ci = [i for i, h in enumerate(head) if h.split(" [")[0] == channel][0]
        unit = head[ci].split("[")[1].rstrip("]").strip()
        tu = head[ti].split("[")[1].rstrip("]").strip()
        best = max(rows[1:], key=lambda r: float(r[ci]))
        val = float(best[ci]) * (1 / G0 if unit == "m/s^2" else 1.0)
        t = float(best[ti]) * (1e3 if tu == "s" else 1.0)
        return val, t


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--peak", type=float, default=12.0, help="A [g]")
    ap.add_argument("--fall", type=float, default=0.0, help="fall time tf [s]; 0: tf = tp")
    ap.add_argument("--peak-time", type=float, default=0.08, help="tp [s], the start value when calibrating")
    ap.add_argument("--dt", type=float, default=1e-4)
    ap.add_argument("--t-end", type=float, default=0.3)
    ap.add_argument("--title", default="VDT 10 Gz")
    ap.add_argument("--calibrate")
    ap.add_argument("--variant")
    ap.add_argument("--target", type=float, nargs=2, metavar=("G", "MS"))
    ap.add_argument("--channel", default="head_accel_z")
    ap.add_argument("--neckval", default="build/neckval")
    ap.add_argument("--impact-speed", type=float, default=0.0,
                    help="V0 [m/s]: the fall time follows from A and tp (0: tf = tp)")
    a = ap.parse_args()

    def fall(A, tp):
        if not a.impact_speed:
            return a.fall or tp
        tf = 2 * (a.impact_speed / G0 - A * tp / 2 + tp) / (A - 1)
        if tf <= 0:
            sys.exit(f"vdt_chest_pulse.py: --impact-speed {a.impact_speed} m/s is below what the rise alone "
                     f"gives (A = {A:.3f} g, tp = {tp * 1e3:.2f} ms): no fall time tf > 0")
        return tf
    if not a.calibrate:
        write("/dev/stdout", a.peak, a.peak_time, fall(a.peak, a.peak_time), a.dt, a.t_end, a.title, "")
        return
    path = os.path.join(a.calibrate, "input", "pulse.csv")
    note = f"Calibrated: variant '{a.variant}' reproduces {a.channel} {a.target[0]} g at {a.target[1]} ms."
    if a.impact_speed:
        note += f" Impact speed fixed at {a.impact_speed} m/s (shared by every VDT subject)."
    x = [a.peak, a.peak_time]

    def f(x):
        write(path, x[0], x[1], fall(x[0], x[1]), a.dt, a.t_end, a.title, note)
        v, t = peak(a.neckval, a.calibrate, a.variant, a.channel)
        return [v - a.target[0], t - a.target[1]], (v, t)

    for it in range(30):
        r, (v, t) = f(x)
        print(f"iter {it}: A = {x[0]:.5f} g, tp = {x[1] * 1e3:.3f} ms -> peak {v:.4f} g at {t:.2f} ms", file=sys.stderr)
        if abs(r[0]) < 0.005 and abs(r[1]) < 0.051:
            break
        hA, hT = 0.05, 0.002
        rA, _ = f([x[0] + hA, x[1]])
        rT, _ = f([x[0], x[1] + hT])
        J = [[(rA[0] - r[0]) / hA, (rT[0] - r[0]) / hT], [(rA[1] - r[1]) / hA, (rT[1] - r[1]) / hT]]
        det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
        dA = (-r[0] * J[1][1] + r[1] * J[0][1]) / det
        dT = (-r[1] * J[0][0] + r[0] * J[1][0]) / det
        x = [x[0] + dA, max(0.01, x[1] + dT)]
    f(x)
    print(f"calibrated: A = {x[0]:.5f} g, tp = {x[1] * 1e3:.4f} ms, tf = {fall(x[0], x[1]) * 1e3:.4f} ms",
          file=sys.stderr)


if __name__ == "__main__":
    main()
