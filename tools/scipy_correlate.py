#!/usr/bin/env python3
"""Times SciPy's FFT correlation on the project's own grids, beside the project's registration.

Not part of CI. Run from the repository root:

    python3 tools/scipy_correlate.py

It creates a virtual environment in target/scipy-venv (numpy and scipy installed with pip on
first use), exports the office's 36 grids (`cargo xtask bench --export-grids`), times
`scipy.signal.correlate(a, b, method="fft")` over every unordered pair of their ternary classes
(-1, 0, +1), keeping the same +-32 window of shifts and its best score, then runs
`cargo xtask bench --pairs --ternary-only` in the same sitting and prints both figures and their
ratio.

One correlation gives the scores of every shift for (a, b) and, reversed, for (b, a): it answers
both directions of a pair, like the project's pair search. Both figures are therefore given per
ordered pair (a correlation's time halved), on one thread.
"""

import os
import re
import statistics
import subprocess
import sys
import time
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VENV = os.path.join(ROOT, "target", "scipy-venv")
GRIDS = os.path.join(ROOT, "target", "office-grids")
WINDOW = 32


def ensure_scipy():
    """Re-runs this script inside a virtual environment that has numpy and scipy."""
    try:
        import numpy  # noqa: F401
        import scipy  # noqa: F401
        return
    except ImportError:
        pass
    python = os.path.join(VENV, "bin", "python")
    if os.path.realpath(sys.executable) == os.path.realpath(python):
        sys.exit("numpy/scipy still missing inside " + VENV)
    if not os.path.exists(python):
        venv.create(VENV, with_pip=True)
        subprocess.run([python, "-m", "pip", "install", "--quiet", "numpy", "scipy"], check=True)
    os.execv(python, [python] + sys.argv)


def main():
    ensure_scipy()
    # One thread for the FFTs too, as the project's figure.
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    import numpy as np
    from scipy import signal

    subprocess.run(["cargo", "xtask", "bench", "--export-grids", GRIDS], cwd=ROOT, check=True)
    with open(os.path.join(GRIDS, "index.csv")) as f:
        count = sum(1 for _ in f) - 1
    grids = [
        np.loadtxt(os.path.join(GRIDS, f"ternary_{i:02}.csv"), delimiter=",").astype(np.float64)
        for i in range(count)
    ]
    rows, cols = grids[0].shape

    # Convention, checked on one pair: the project's score of (a short, b stored) at shift
    # (dr, dc), the sum over r, c of a[r, c] * b[r + dr, c + dc], is entry
    # (rows - 1 + dr, cols - 1 + dc) of the full correlate(b, a).
    a, b = grids[0], grids[1]
    full = np.rint(signal.correlate(b, a, mode="full", method="fft"))
    dr, dc = 3, -5
    direct = sum(
        a[r, c] * b[r + dr, c + dc]
        for r in range(max(0, -dr), min(rows, rows - dr))
        for c in range(max(0, -dc), min(cols, cols - dc))
    )
    assert full[rows - 1 + dr, cols - 1 + dc] == direct, "correlation index convention"

    def best_of_window(a, b):
        full = signal.correlate(b, a, mode="full", method="fft")
        part = full[rows - 1 - WINDOW: rows + WINDOW, cols - 1 - WINDOW: cols + WINDOW]
        return np.rint(part.max())

    times = []
    for _ in range(3):
        t = time.perf_counter()
        for i in range(count):
            for j in range(i + 1, count):
                best_of_window(grids[i], grids[j])
        times.append(time.perf_counter() - t)
    pairs = count * (count - 1) // 2
    per_correlation = [t * 1e6 / pairs for t in times]
    scipy_us = min(per_correlation) / 2
    print(
        f"scipy.signal.correlate(method='fft'), {pairs} unordered pairs of {rows}x{cols} grids: "
        f"{min(per_correlation):.0f} us per correlation (runs: "
        + ", ".join(f"{t:.0f}" for t in per_correlation)
        + f"), {scipy_us:.0f} us per ordered pair"
    )

    out = subprocess.run(
        ["cargo", "xtask", "bench", "--pairs", "--ternary-only"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    print(out)
    match = re.search(r"one pair search per unordered pair:.*?([\d.]+) µs per ordered pair", out)
    if not match:
        sys.exit("could not read the project's figure")
    project_us = float(match.group(1))
    print(
        f"project (pair search, whole matrix): {project_us:.1f} us per ordered pair; "
        f"SciPy FFT / project = {scipy_us / project_us:.1f}x"
    )


if __name__ == "__main__":
    main()
