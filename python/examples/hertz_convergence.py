"""Mesh convergence of Hertz's contact, as a sweep: the model of the Rust
example `examples/hertz.rs` (rigid flat) written in Python.

    python examples/hertz_convergence.py [--out DIR] [--sizes 5 10 20 40]

A plane-strain cylinder of radius R = 1 (E = 1, nu = 0.3) pressed on a
rigid flat by a load P per unit length chosen so that Hertz's half-width is
a = sqrt(4 P R / (pi E*)) = 0.05 R, E* = E / (1 - nu^2). Half model (x = 0
held in x), truncated at x = 0.8 R; elements of side h = a / n up to
1.25 a, then growing by 1.1 per element. One static solve per mesh
(``Simulation.solve_static``); a and p0 from a least-squares fit of p^2
against x^2 over the nodes with x < 0.8 a, p the nodal force over the
node's tributary length. Each mesh is one task of ``contact2d.sweep``.

Writes DIR/hertz_convergence.png (the relative errors of a and p0 against
n) and DIR/hertz_convergence.csv.
"""

import argparse
import csv
import math
import pathlib

import numpy as np

import contact2d as c2d

R, E, NU = 1.0, 1.0, 0.3
A = 0.05 * R
E_STAR = E / (1.0 - NU**2)
LOAD = A * A * math.pi * E_STAR / (4.0 * R)
P0 = 2.0 * LOAD / (math.pi * A)
GROWTH = 1.1


def graded(h, uniform, length):
    """Coordinates 0, h, 2h, ... up to `uniform`, then steps growing by
    GROWTH, scaled to end at `length` (examples/common/hertz.rs)."""
    m = math.ceil(uniform / h)
    xs = [i * h for i in range(m + 1)]
    start = m * h
    steps, step, total = [], h, 0.0
    while total < length - start:
        step *= GROWTH
        steps.append(step)
        total += step
    scale = (length - start) / total
    x = start
    for s in steps:
        x += s * scale
        xs.append(x)
    xs[-1] = length
    return np.array(xs)


def hertz(n):
    """One mesh: the fitted half-width and peak pressure, their errors."""
    h = A / n
    width = 0.8 * R
    xs = graded(h, 1.25 * A, width)
    etas = graded(h / R, 1.25 * A / R, 1.0)
    arc = R - np.sqrt(R * R - xs * xs)
    mesh = c2d.Mesh.structured(
        len(xs) - 1, len(etas) - 1, lambda i, j: (xs[i], arc[i] + (R - arc[i]) * etas[j])
    )
    material = c2d.Material.plane_strain(youngs_modulus=E, poissons_ratio=NU, density=1.0, thickness=1.0)
    bottom = mesh.edge_nodes("bottom")
    candidates = bottom[mesh.nodes[bottom, 0] < 2.0 * A]
    body = c2d.Body(
        mesh,
        material,
        loads=[c2d.Load.traction("top", (0.0, -0.5 * LOAD / width))],
        prescribed=[(int(k), 0, 0.0) for k in mesh.edge_nodes("left")],
    )
    problem = c2d.Problem(time_step=1.0)
    cylinder = problem.add_body(body)
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), cylinder, candidates)
    solution = problem.build().solve_static()
    x = mesh.nodes[candidates, 0]
    # Tributary length: half of each neighbouring element (at x = 0, the
    # symmetry plane, half of the one element on its right).
    left = np.diff(xs[: len(candidates)], prepend=0.0)
    right = np.diff(xs[: len(candidates) + 1])
    pressure = solution["normal_force"] / (0.5 * (left + right))
    fit = (x < 0.8 * A) & (pressure > 0.0)
    slope, intercept = np.polyfit(x[fit] ** 2, pressure[fit] ** 2, 1)
    p0 = math.sqrt(intercept)
    a = math.sqrt(-intercept / slope)
    return {
        "n": n,
        "nodes": mesh.num_nodes,
        "a": a,
        "p0": p0,
        "error_a": a / A - 1.0,
        "error_p0": p0 / P0 - 1.0,
        "force_balance": float(solution["normal_force"].sum() / (0.5 * LOAD) - 1.0),
    }


def figure(results, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axis = plt.subplots(figsize=(6, 4.5))
    n = [r["n"] for r in results]
    axis.loglog(n, [abs(r["error_a"]) for r in results], "o-", label="half-width $a$")
    axis.loglog(n, [abs(r["error_p0"]) for r in results], "s--", label="peak pressure $p_0$")
    axis.set_xticks(n, [str(k) for k in n])
    axis.minorticks_off()
    axis.set_xlabel("elements across Hertz's half-width, $n = a / h$")
    axis.set_ylabel("relative error against Hertz (-)")
    axis.set_title("Hertz contact on a rigid flat (plane strain), static")
    axis.grid(alpha=0.3, which="both")
    axis.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/hertz_convergence")
    parser.add_argument("--sizes", type=int, nargs="+", default=[5, 10, 20, 40])
    options = parser.parse_args()
    out = pathlib.Path(options.out)
    out.mkdir(parents=True, exist_ok=True)
    results = c2d.sweep(hertz, [{"n": n} for n in options.sizes])
    with open(out / "hertz_convergence.csv", "w", newline="") as file:
        writer = csv.DictWriter(file, fieldnames=list(results[0]))
        writer.writeheader()
        writer.writerows(results)
    figure(results, out / "hertz_convergence.png")
    print("Hertz on a rigid flat: a = 0.05 R, p0 = %.6g" % P0)
    for r in results:
        print(f"  n = {r['n']:3d} ({r['nodes']:6d} nodes): a error {r['error_a']:+.4%}, p0 error {r['error_p0']:+.4%}, force balance {r['force_balance']:+.1e}")
    print(f"figure: {out / 'hertz_convergence.png'}")


if __name__ == "__main__":
    main()
