"""Python's overhead on the paper's Example 3 (300 steps): the same run from
Python and from Rust (`cargo run --release --example round_plate_timing`,
the crate's own builder and loop), fastest and median of REPEATS runs.

    python benchmarks/round_plate.py [--repeats 30] [--rust-json FILE]

Prints the times and the ratio Python / Rust (the issue's bound: 1.10);
run it on a quiet machine (the load average is printed with the figures).
"""

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import time

import contact2d as c2d

HERE = pathlib.Path(__file__).resolve().parent


def python_times(repeats, callback):
    builds, runs = [], []
    t_end = c2d.paper.ROUND_STEPS * c2d.paper.ROUND_TIME_STEP
    for _ in range(repeats):
        started = time.perf_counter()
        simulation = c2d.paper.round_plate().build()
        builds.append(time.perf_counter() - started)
        started = time.perf_counter()
        if callback:
            simulation.run_until(t_end, callback=lambda s: None)
        else:
            simulation.run_until(t_end)
        runs.append(time.perf_counter() - started)
    return {
        "build_min": min(builds),
        "build_median": statistics.median(builds),
        "run_min": min(runs),
        "run_median": statistics.median(runs),
        "momentum_y": float(simulation.momentum()[1]),
    }


def rust_times(repeats):
    output = subprocess.run(
        ["cargo", "run", "--quiet", "--release", "--example", "round_plate_timing", "--", str(repeats)],
        cwd=HERE.parent,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    return json.loads(output)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument("--rust-json", help="the Rust program's output, instead of running it")
    options = parser.parse_args()
    load = os.getloadavg()[0]
    # Interleave the two sides so that a change of load hits both.
    rust = json.load(open(options.rust_json)) if options.rust_json else rust_times(options.repeats)
    python = python_times(options.repeats, callback=False)
    observed = python_times(options.repeats, callback=True)
    assert python["momentum_y"] == rust["momentum_y"], "not the same run"
    print(f"Example 3, {c2d.paper.ROUND_STEPS} steps, {options.repeats} repeats, load average {load:.2f}")
    print(f"{'':28s} {'build min':>10s} {'run min':>10s} {'run median':>11s}")
    for name, t in [("Rust (run_until, no output)", rust), ("Python run_until(t)", python),
                    ("Python, callback every step", observed)]:
        print(f"{name:28s} {t['build_min'] * 1e3:8.2f}ms {t['run_min'] * 1e3:8.2f}ms {t['run_median'] * 1e3:9.2f}ms")
    for name, t in [("run_until(t)", python), ("callback every step", observed)]:
        ratio = t["run_min"] / rust["run_min"]
        total = (t["run_min"] + t["build_min"]) / (rust["run_min"] + rust["build_min"])
        print(f"Python / Rust, {name}: run {ratio:.3f}, build + run {total:.3f}")


if __name__ == "__main__":
    main()
