#!/usr/bin/env python3
"""How much mass rides rigidly with the sled in the Kang 2018 base cell's
reading, established on the data.

In the first 10 ms of the pulse the sled reaches 6-9 g while the head has
not yet moved (head accelerations below 0.3 g, rotations below 0.1 deg), so
the base cell's force along the pulse is the inertia of what moves with the
sled: F(t) - F(0) = m_rigid * a_sled(t). This prints that apparent mass
m_app = (F(t) - F(0)) / a_sled(t) for each specimen and direction at 5, 7.5
and 10 ms (side: Fy; oblique: the component of (Fx, Fy) along the pulse;
front: the corridors' midline of force_x), next to the same ratio of a
neckval simulation (`neckval simulate` CSVs given with --model NAME=CSV).

Usage (from the repository root):
  cases/_tools/kang2018_base_mass.py [--model LABEL=side.csv,oblique.csv,front.csv ...]
Reads cases/kang2018-{side,oblique,front}/reference/ and input/sled_accel.csv.
Sign conventions as the cases' READMEs: J211 axes; the sled moves toward
J211 +y (side), (-x + y)/sqrt 2 (oblique), -x (front).
"""
import argparse
import bisect
import csv
import math
import os
import sys

G = 9.80665
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
TIMES_MS = (5.0, 7.5, 10.0)
# direction -> (case folder, [(column, weight)] giving the force along the pulse, J211 axes)
DIRECTIONS = {
    'side': ('kang2018-side', [('base_force_y', 1.0)]),
    'oblique': ('kang2018-oblique', [('base_force_x', -math.sqrt(0.5)), ('base_force_y', math.sqrt(0.5))]),
    'front': ('kang2018-front', [('base_force_x', -1.0)]),
}


def read_csv(path, time_scale=1.0):
    """Header row 'name [unit]', '#' comments; returns ({name: column}, times in ms)."""
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith('#'))]
    if not rows:
        sys.exit(f'{path}: no header row')
    names = [h.split(' [')[0] for h in rows[0]]
    cols = {n: [] for n in names}
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(names):
            sys.exit(f'{path}:row {i}: {len(r)} cells, expected {len(names)}')
        for n, v in zip(names, r):
            cols[n].append(float(v) if v not in ('', 'nan', 'NaN') else math.nan)
    t = [x * time_scale for x in cols[names[0]]]
    return cols, t


def at(t, y, when):
    """Linear interpolation of y(t) at `when` (t ascending)."""
    i = bisect.bisect_left(t, when)
    if i <= 0:
        return y[0]
    if i >= len(t):
        return y[-1]
    f = (when - t[i - 1]) / (t[i] - t[i - 1])
    return y[i - 1] + f * (y[i] - y[i - 1])


def apparent_masses(cols, t, weights, sled_t, sled_g, force_sign=1.0):
    f = [force_sign * sum(w * cols[c][k] for c, w in weights) for k in range(len(t))]
    f0 = at(t, f, 0.0)
    return [(at(t, f, when) - f0) / (at(sled_t, sled_g, when) * G) for when in TIMES_MS]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--model', action='append', default=[],
                    help='LABEL=side.csv,oblique.csv,front.csv: neckval simulate outputs (time in s, J211-signed channels)')
    a = ap.parse_args()
    models = []
    for m in a.model:
        label, _, files = m.partition('=')
        paths = files.split(',')
        if len(paths) != 3:
            sys.exit(f'--model {m}: expected LABEL=side.csv,oblique.csv,front.csv')
        models.append((label, dict(zip(('side', 'oblique', 'front'), paths))))
    print('apparent rigid mass m_app = (F(t) - F(0)) / a_sled(t) along the pulse [kg], at ' +
          ', '.join(f'{x:g}' for x in TIMES_MS) + ' ms')
    for d, (case, weights) in DIRECTIONS.items():
        base = os.path.join(ROOT, case)
        scols, st = read_csv(os.path.join(base, 'input', 'sled_accel.csv'))
        sled = scols['sled_accel']
        sources = []
        runs = os.path.join(base, 'reference', 'runs')
        if os.path.isdir(runs):
            sources += [(f'data {r[:-4]}', os.path.join(runs, r)) for r in sorted(os.listdir(runs))]
        else:
            sources.append(('data corridor midline', os.path.join(base, 'reference', 'mean.csv')))
        for label, path in sources:
            cols, t = read_csv(path)
            m = apparent_masses(cols, t, weights, st, sled)
            print(f'  {d:8s} {label:24s} ' + '  '.join(f'{x:5.2f}' for x in m))
        for label, paths in models:
            cols, t = read_csv(paths[d], 1000.0)
            m = apparent_masses(cols, t, weights, st, sled)
            print(f'  {d:8s} model {label:18s} ' + '  '.join(f'{x:5.2f}' for x in m))


if __name__ == '__main__':
    main()
