"""Timings of the Python module (docs/PERFORMANCE.md, "The Python module"):
FuzzySystem.eval on 10^6 points, and what a Python controller costs per control step.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_timing.py

Medians of 5 repetitions; no pytest, no benchmark library.
"""

import statistics
import time

import numpy as np

import amlfc


def median_s(fn, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main():
    rng = np.random.default_rng(1)
    n = 1_000_000
    e, de = rng.uniform(-8, 8, n), rng.uniform(-30, 30, n)
    fs = amlfc.FuzzySystem.default()
    for path in ("grid", "cell"):
        t = median_s(lambda: fs.eval(e, de, path=path))
        print(f"FuzzySystem.eval, {n:,} points, path {path}: {t * 1e3:.1f} ms, {n / t / 1e6:.1f} M points/s, "
              f"{t / n * 1e9:.1f} ns/point")

    def pd(obs):
        return max(-1.0, min(1.0, 0.2 * obs.e_deg + 0.2 * obs.de_dps))

    def zero(obs):
        return 0.0

    steps = 4001  # 20 s at 200 Hz
    builtin = median_s(lambda: amlfc.run("balance", "pid", set={"pid.ki": 0}, samples=False))
    for name, fn in (("the PD law", pd), ("return 0.0", zero)):
        t = median_s(lambda: amlfc.run("balance", controller=fn, set={"pid.ki": 0}, samples=False))
        print(f"balance, 20 s, Python controller ({name}): {t * 1e3:.1f} ms per run; built-in PID {builtin * 1e3:.1f} ms; "
              f"overhead {(t - builtin) / steps * 1e6:.2f} us per control step")


if __name__ == "__main__":
    main()
