"""The paper's Example 2 over the friction coefficient, on Dask.

    python examples/friction_sweep.py [--out DIR] [--refinement R] [--points N]

A soft plate (8 cm x 4 cm) thrown at (0.1, -0.1) m/s onto a rigid floor,
for mu = 0, 0.05, ..., 0.8 (17 points) and two impact laws: the paper's
impulses and the complementarity law. Every run is one task of
``contact2d.sweep`` on an embedded Dask LocalCluster (one worker process per
core). Then the same runs in a serial loop: the results must be equal bit
for bit, and the wall times are compared.

Writes DIR/friction_sweep.png (the rebound velocity and the plate's slant
at t = 0.2 s against mu) and DIR/friction_sweep.csv.

``--refinement R`` divides the elements and the time step by R (default 6:
96 x 48 elements, 240 steps), so that a task is long enough for the
speed-up of the workers to show over Dask's own overhead per task.
"""

import argparse
import csv
import math
import os
import pathlib
import time

import numpy as np

import contact2d as c2d


def rebound(mu, impact, refinement):
    """One run: the rebound velocity (vx, vy of the centre of mass) and the
    slant of the bottom edge at t = 0.2 s, in degrees, positive when the
    plate has turned counter-clockwise."""
    problem = c2d.paper.oblique_plate(mu, refinement=refinement)
    problem.integrator = c2d.KimKwak.trapezoidal(impact_correction=impact)
    simulation = problem.build()
    simulation.run_until(c2d.paper.PLATE_STEPS * c2d.paper.PLATE_TIME_STEP)
    mesh = problem.body(0).mesh
    bottom = mesh.edge_nodes("bottom")
    x = mesh.nodes + simulation.displacement(0)
    left, right = x[bottom[0]], x[bottom[-1]]
    slant = math.degrees(math.atan2(right[1] - left[1], right[0] - left[0]))
    velocity = simulation.momentum() / simulation.body_mass(0)
    return {"mu": mu, "impact": impact, "vx": velocity[0], "vy": velocity[1], "slant": slant}


def figure(results, path, refinement):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    styles = {"paper": ("o-", "paper's impulses"), "complementarity": ("s--", "complementarity law")}
    for impact, (style, label) in styles.items():
        rows = [r for r in results if r["impact"] == impact]
        mu = [r["mu"] for r in rows]
        top.plot(mu, [r["vy"] for r in rows], style, label=label)
        bottom.plot(mu, [r["slant"] for r in rows], style, label=label)
    top.axhline(0.1, color="grey", lw=0.8, ls=":", label="incoming vertical speed (0.1 m/s)")
    top.set_ylabel("rebound velocity $v_y$ of the\ncentre of mass at t = 0.2 s (m/s)")
    bottom.set_ylabel("slant of the bottom edge\nat t = 0.2 s (degrees, + = ccw)")
    bottom.set_xlabel("friction coefficient $\\mu$")
    top.set_title(
        "Example 2 (Kim & Kwak 1996): a plate thrown at (0.1, -0.1) m/s onto a rigid floor,\n"
        f"{16 * refinement} x {8 * refinement} elements, time step {5 / refinement:.3g} ms, two impact laws",
        fontsize=10,
    )
    for axis in (top, bottom):
        axis.grid(alpha=0.3)
        axis.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/friction_sweep")
    parser.add_argument("--refinement", type=int, default=6)
    parser.add_argument("--points", type=int, default=17)
    options = parser.parse_args()
    out = pathlib.Path(options.out)
    out.mkdir(parents=True, exist_ok=True)

    frictions = np.linspace(0.0, 0.8, options.points).round(10)
    points = [
        {"mu": float(mu), "impact": impact, "refinement": options.refinement}
        for impact in ("paper", "complementarity")
        for mu in frictions
    ]
    load = os.getloadavg()[0]

    import distributed

    workers = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    started = time.perf_counter()
    with distributed.LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address="127.0.0.1:0"
    ) as cluster, distributed.Client(cluster) as client:
        client.wait_for_workers(workers)
        startup = time.perf_counter() - started
        # One task per worker first, so that the workers have imported
        # contact2d before the clock starts.
        c2d.sweep(rebound, points[:workers], client=client, progress=False)
        started = time.perf_counter()
        parallel = c2d.sweep(rebound, points, client=client)
        parallel_time = time.perf_counter() - started

    started = time.perf_counter()
    serial = [rebound(**point) for point in points]
    serial_time = time.perf_counter() - started
    assert parallel == serial, "the sweep differs from the serial loop"

    # The same with the embedded cluster of contact2d.sweep (its start-up included).
    started = time.perf_counter()
    embedded = c2d.sweep(rebound, points)
    embedded_time = time.perf_counter() - started
    assert embedded == serial

    with open(out / "friction_sweep.csv", "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=list(serial[0]))
        writer.writeheader()
        writer.writerows(serial)
    figure(serial, out / "friction_sweep.png", options.refinement)

    print(f"Example 2 over mu = 0 .. 0.8 ({options.points} points) x 2 impact laws, refinement {options.refinement}")
    for row in serial:
        print(f"  mu = {row['mu']:.2f}  {row['impact']:15s}  vy = {row['vy']:+.5f} m/s  slant = {row['slant']:+.3f} deg")
    print(f"load average before the runs: {load:.2f}")
    print(f"serial loop:                 {serial_time:7.2f} s")
    print(f"sweep on {workers} workers:          {parallel_time:7.2f} s  (speed-up {serial_time / parallel_time:.2f}x; cluster start-up {startup:.2f} s not counted)")
    print(f"sweep, embedded cluster:     {embedded_time:7.2f} s  (start-up and shut-down included)")
    print(f"results equal bit for bit: yes; figure: {out / 'friction_sweep.png'}")


if __name__ == "__main__":
    main()
