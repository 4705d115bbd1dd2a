#!/usr/bin/env python3
"""Both Simbody builds side by side in one run (issue 20): the benchmarks of
build/ (Debian's checked Simbody) and build-fast/ (-DNECKVAL_FAST_SIMBODY=ON)
in alternating rounds, so load drift on a shared machine hits both alike;
prints the median wall and CPU time of each and the ratio fast/checked.

  bench/side_by_side.py [--checked build] [--fast build-fast] [--rounds 5]
      [--reps 3] [--filter REGEX] [--json OUT.json]
      [--callgrind CASE_DIR ...]   also instructions per simulation
                                   (neckval_prof under callgrind: load-independent)

The two builds cannot share a process (same sonames and symbols), hence one
benchmark process per build and round."""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def run_bench(build, filt, reps, out):
    exe = os.path.join(build, "bench", "neckval_bench")
    subprocess.run([exe, f"--benchmark_filter={filt}", f"--benchmark_repetitions={reps}",
                    "--benchmark_format=json", f"--benchmark_out={out}", "--benchmark_out_format=json"],
                   check=True, stdout=subprocess.DEVNULL)
    data = json.load(open(out))
    times = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        u = UNIT[b.get("time_unit", "ns")]
        t = times.setdefault(b.get("run_name", b["name"]), {"real": [], "cpu": []})
        t["real"].append(b["real_time"] * u)
        t["cpu"].append(b["cpu_time"] * u)
    return data["context"].get("simbody", "?"), times


def callgrind_ir(build, case_dir, sims):
    """Instructions per simulation: (N+1 runs - 1 run) / N, so model building
    and start-up cancel."""
    exe = os.path.join(build, "bench", "neckval_prof")
    irs = []
    for n in (1, 1 + sims):
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={d}/cg.out", exe,
                                case_dir, str(n)], capture_output=True, text=True, check=True)
            m = re.search(r"Collected : (\d+)", r.stderr)
            irs.append(int(m.group(1)))
    return (irs[1] - irs[0]) / sims


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--checked", default="build")
    ap.add_argument("--fast", default="build-fast")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--filter", default="Simulate/")
    ap.add_argument("--json", help="write every sample and the medians here")
    ap.add_argument("--callgrind", nargs="*", default=[], metavar="CASE_DIR")
    ap.add_argument("--callgrind-sims", type=int, default=2)
    a = ap.parse_args()

    samples = {"checked": {}, "fast": {}}
    with tempfile.TemporaryDirectory() as d:
        for r in range(a.rounds):
            for side, build in (("checked", a.checked), ("fast", a.fast)) if r % 2 == 0 else \
                               (("fast", a.fast), ("checked", a.checked)):
                kind, times = run_bench(build, a.filter, a.reps, os.path.join(d, f"{side}.json"))
                want = "checked" if side == "checked" else "release"
                if kind != want:
                    sys.exit(f"side_by_side: {build}/bench/neckval_bench reports a {kind} Simbody, expected {want}")
                for name, t in times.items():
                    mine = samples[side].setdefault(name, {"real": [], "cpu": []})
                    for k in mine:
                        mine[k].extend(t[k])
            print(f"round {r + 1}/{a.rounds} done", file=sys.stderr)

    med = {s: {n: {k: statistics.median(v) for k, v in t.items()} for n, t in samples[s].items()} for s in samples}
    names = sorted(set(med["checked"]) & set(med["fast"]))
    n = a.rounds * a.reps
    # Wall time (what the done-when criteria name) and CPU time (less
    # sensitive to other processes on a shared machine).
    print(f"medians of {n} per build; load average {os.getloadavg()[0]:.1f} at the end")
    print(f"{'benchmark':40s} {'checked ms':>11s} {'fast ms':>9s} {'ratio':>6s}   "
          f"{'checked cpu':>11s} {'fast cpu':>9s} {'ratio':>6s}")
    for name in names:
        c, f = med["checked"][name], med["fast"][name]
        print(f"{name:40s} {c['real'] * 1e3:11.3f} {f['real'] * 1e3:9.3f} {f['real'] / c['real']:6.3f}   "
              f"{c['cpu'] * 1e3:11.3f} {f['cpu'] * 1e3:9.3f} {f['cpu'] / c['cpu']:6.3f}")
    irs = {}
    for case in a.callgrind:
        ic, jf = callgrind_ir(a.checked, case, a.callgrind_sims), callgrind_ir(a.fast, case, a.callgrind_sims)
        irs[case] = {"checked": ic, "fast": jf}
        print(f"{'instructions/sim ' + os.path.basename(case.rstrip('/')):40s} {ic / 1e6:10.1f}M {jf / 1e6:8.1f}M "
              f"{jf / ic:6.3f}")
    if a.json:
        json.dump({"samples_s": samples, "median_s": med, "instructions_per_sim": irs}, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
