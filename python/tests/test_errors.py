"""Every error kind of the library reaches Python as its exception, with the
library's message; no bad input reaches Python as a Rust panic."""

import numpy as np
import pytest

import contact2d as c2d

SQUARE = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]


def plate_problem(**kwargs):
    problem = c2d.paper.oblique_plate(0.4)
    for key, value in kwargs.items():
        setattr(problem, key, value)
    return problem


def expect(kind, base, function, match=None):
    with pytest.raises(kind, match=match) as caught:
        function()
    error = caught.value
    assert isinstance(error, c2d.Error)
    assert isinstance(error, base)
    assert type(error).__name__ == kind.__name__
    assert str(error)  # a message
    return error


def test_mesh_error():
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh(SQUARE, [[0, 3, 2, 1]]), "inverted")
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh(SQUARE, [[0, 1, 2, 4]]), "node 4")
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh.rectangle((0, 0), (1, 1), 0, 1))
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh(SQUARE, [[0, 1, 2, 3]]).edge_nodes("top"))
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh.from_gmsh("/nonexistent.msh"))
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh.from_gmsh_bytes(b"$MeshFormat\n9 0 8\n"))
    expect(c2d.MeshError, ValueError, lambda: c2d.Mesh.rectangle((0, 0), (1, 1), 2, 2).scaled(0.0))


def test_material_error():
    expect(
        c2d.MaterialError,
        ValueError,
        lambda: c2d.Material.plane_stress(
            youngs_modulus=-1.0, poissons_ratio=0.3, density=1.0, thickness=1.0
        ),
    )
    expect(
        c2d.MaterialError,
        ValueError,
        lambda: c2d.Material.plane_strain(
            youngs_modulus=1.0, poissons_ratio=0.5, density=1.0, thickness=1.0
        ),
    )


def test_contact_error():
    expect(c2d.ContactError, ValueError, lambda: c2d.Obstacle.half_plane((0, 0), (0, 0)))
    expect(c2d.ContactError, ValueError, lambda: c2d.Obstacle.polyline([[0, 0]]))
    problem = c2d.paper.oblique_plate(-0.5)
    expect(c2d.ProblemError, ValueError, problem.build, "friction coefficient")


def test_integrator_error():
    expect(c2d.IntegratorError, ValueError, lambda: c2d.KimKwak(beta=0.2, gamma=0.5))
    expect(c2d.IntegratorError, ValueError, lambda: c2d.KimKwak.numerically_damped(0.4))
    expect(c2d.IntegratorError, ValueError, plate_problem(time_step=-1.0).build)


def test_problem_error():
    expect(c2d.ProblemError, ValueError, c2d.Problem(time_step=1e-3).build, "no body")
    # Without a time step a problem is for static solves only: starting its
    # dynamics from equilibrium needs one.
    problem = c2d.paper.oblique_plate(0.4)
    problem.time_step = None
    assert problem.build().is_static_only

    def from_equilibrium():
        return problem.build(start_from_equilibrium=True)

    expect(c2d.ProblemError, ValueError, from_equilibrium, "with_time_step")
    # A pair on a body that does not exist.
    problem = c2d.paper.oblique_plate(0.4)
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), 3, [0, 1], friction=0.1)
    error = expect(c2d.ProblemError, ValueError, problem.build)
    assert "3" in str(error)
    # An initial penetration.
    mesh = c2d.Mesh.rectangle((0.0, -0.01), (0.08, 0.04), 4, 2)
    problem = c2d.Problem(time_step=1e-3)
    body = problem.add_body(c2d.Body(mesh, plate_material()))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), body, mesh.edge_nodes("bottom"))
    expect(c2d.ProblemError, ValueError, problem.build, "penetrat")


def plate_material():
    return c2d.Material.plane_stress(
        youngs_modulus=1.0e4, poissons_ratio=0.0, density=1.0e4, thickness=0.01
    )


def test_simulation_error():
    simulation = c2d.paper.oblique_plate(0.4).build()
    simulation.run_until(0.05)
    expect(c2d.SimulationError, ValueError, lambda: simulation.run_until(0.01), "before")
    expect(c2d.SimulationError, ValueError, lambda: simulation.run_until(float("nan")))
    other = c2d.paper.rod_impact().build()
    expect(c2d.SimulationError, ValueError, lambda: simulation.restore(other.checkpoint()))


def test_lcp_errors():
    expect(c2d.LcpSettingError, ValueError, lambda: c2d.Lemke(tolerance=2.0))
    expect(c2d.LcpSettingError, ValueError, lambda: c2d.Pgs(relaxation=3.0))
    expect(c2d.LcpSettingError, RuntimeError, lambda: c2d.Lemke(covering_vector=[-1.0]))
    assert issubclass(c2d.LcpSettingError, c2d.LcpError)


def test_step_error():
    problem = c2d.paper.oblique_plate(0.4).solver(c2d.Lemke(pivot_limit=1))
    simulation = problem.build()
    error = expect(c2d.StepError, RuntimeError, simulation.step, "step 1")
    assert "pivot limit" in str(error)
    problem = c2d.paper.oblique_plate(0.4).solver(c2d.Pgs(max_iterations=1))
    expect(c2d.StepError, RuntimeError, problem.build().step, "PGS")


def test_static_error(steel):
    """A free body with no support and a load: no static equilibrium."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 2, 1)
    problem = c2d.Problem(time_step=1e-4)
    problem.add_body(c2d.Body(mesh, steel, loads=[c2d.Load.body_force((1.0, 0.0))]))
    simulation = problem.build()
    expect(c2d.StaticError, RuntimeError, simulation.solve_static)


def test_factorization_error(steel):
    """A time step so large that (2/dt^2) M vanishes against 2 beta K: M* of
    a free body is singular."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (1.0, 1.0), 2, 2)
    problem = c2d.Problem(time_step=1e200)
    problem.add_body(c2d.Body(mesh, steel))
    expect(c2d.FactorizationError, RuntimeError, problem.build, "not positive definite")


def test_assembly_error(steel):
    """The redistributed mass of an element whose four nodes are all contact nodes."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (1.0, 1.0), 1, 1)
    problem = c2d.Problem(time_step=1e-3, integrator=c2d.KimKwak.trapezoidal(mass_matrix="redistributed"))
    body = problem.add_body(c2d.Body(mesh, steel))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), body, [0, 1, 2, 3])
    expect(c2d.AssemblyError, ValueError, problem.build, "all four nodes")


def test_output_error(tmp_path):
    simulation = c2d.paper.oblique_plate(0.4).build()
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    expect(c2d.OutputError, OSError, lambda: c2d.Recorder(blocker / "out", simulation))


def test_input_errors_name_the_argument():
    bad = [
        (lambda: c2d.Mesh([[0, 0, 0]], [[0, 1, 2, 3]]), "nodes"),
        (lambda: c2d.Mesh(SQUARE, [[0, 1, 2, 3, 0]]), "elements"),
        (lambda: c2d.Mesh(SQUARE, [[0.0, 1.5, 2.0, 3.0]]), "integers"),
        (lambda: c2d.Mesh(SQUARE, [[0, -1, 2, 3]]), "elements"),
        (lambda: c2d.Mesh([[0, 0], [1, 0], [1, np.inf], [0, 1]], [[0, 1, 2, 3]]), "finite"),
        (lambda: c2d.Mesh("abc", [[0, 1, 2, 3]]), "nodes"),
        (lambda: c2d.Mesh.rectangle((0, 0), (1, 1), -2, 1), "nx"),
        (lambda: c2d.Mesh.rectangle((0, 0), (1, 1), 2, 2).edge_nodes("middle"), "middle"),
        (lambda: c2d.Mesh.rectangle((0, 0), (1, 1), 2, 2).node_set("nothing"), "nothing"),
        (lambda: c2d.Body(c2d.Mesh.rectangle((0, 0), (1, 1), 1, 1), plate_material(),
                          initial_velocity=[[1, 2, 3]]), "initial_velocity"),
        (lambda: c2d.Body(c2d.Mesh.rectangle((0, 0), (1, 1), 1, 1), plate_material(),
                          fixed_nodes=[7]), "fixed_nodes"),
        (lambda: c2d.Load.pressure("top", float("nan")), "value"),
        (lambda: c2d.Load.pressure("top", 1.0, ramp=(0.0,)), "ramp"),
        (lambda: c2d.Motion.velocity("top", (1, 0), components="z"), "components"),
        (lambda: c2d.Obstacle.floor(0).half_plane((0,), (0, 1)), "point"),
        (lambda: c2d.Surface.edge(0, "diagonal"), "diagonal"),
        (lambda: c2d.KimKwak.trapezoidal(impact_correction="magic"), "impact_correction"),
        (lambda: c2d.KimKwak.trapezoidal(mass_matrix="heavy"), "mass_matrix"),
        (lambda: c2d.Lemke(variant="fast"), "variant"),
        (lambda: c2d.Lemke(pivot_limit=-1), "pivot_limit"),
        (lambda: c2d.paper.oblique_plate(0.4).solver("lemke"), "solver"),
        (lambda: c2d.paper.oblique_plate(0.4).surface_contact(
            c2d.Surface.edge(0, "top"), c2d.Surface.edge(0, "top"), method="glue"), "method"),
        (lambda: c2d.paper.oblique_plate(0.4).rigid_obstacle(
            c2d.Obstacle.floor(0), 0, [999]), "nodes"),
        (lambda: c2d.paper.oblique_plate(0.4).build().displacement(5), "body 5"),
        (lambda: c2d.paper.oblique_plate(0.4).build().run_until(0.1, every=0), "every"),
    ]
    for function, word in bad:
        with pytest.raises(c2d.InputError, match=word):
            function()


def test_bad_problems_raise_errors_not_panics(steel):
    """A sweep of odd but well-typed inputs: each is accepted or raises a
    contact2d.Error; a Rust panic would be a pyo3 PanicException (a
    BaseException, not an Exception), which this test lets through."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.1, 0.05), 2, 1)
    cases = [
        dict(time_step=0.0),
        dict(time_step=float("inf")),
        dict(time_step=1e300),
        dict(time_step=1e-300),
        dict(gravity=(1e308, 1e308)),
        dict(rayleigh=(-1.0, 0.0)),
        dict(rayleigh=(float("nan"), 0.0)),
        dict(velocity=(1e300, 0.0)),
        dict(friction=float("nan")),
        dict(friction=1e9),
        dict(nodes=[]),
        dict(nodes=[0, 0]),
        dict(nodes=[4]),
        dict(pressure=1e308),
        dict(ramp=(1.0, 0.0)),
        dict(ramp=(0.0, 0.0)),
    ]
    for case in cases:
        problem = c2d.Problem(time_step=case.get("time_step", 1e-4))
        if "gravity" in case:
            problem.gravity(case["gravity"])
        if "rayleigh" in case:
            problem.rayleigh_damping(*case["rayleigh"])
        loads = [c2d.Load.pressure("top", case.get("pressure", 1.0), ramp=case.get("ramp"))]
        body = problem.add_body(
            c2d.Body(mesh, steel, initial_velocity=case.get("velocity", (0.0, 0.0)), loads=loads)
        )
        problem.rigid_obstacle(
            c2d.Obstacle.floor(0.0), body, case.get("nodes", [0, 1, 2]),
            friction=case.get("friction", 0.1),
        )
        try:
            simulation = problem.build()
            simulation.run_until(10 * simulation.time_step)
        except c2d.Error:
            pass


def pressed_rubber_block(pressure):
    """A 1 cm rubber block on a floor, its top pressed by ``pressure`` (Pa)."""
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.01, 0.01), 4, 4)
    rubber = c2d.Material.plane_strain(
        youngs_modulus=5e6, poissons_ratio=0.45, density=1100.0, thickness=0.01
    )
    problem = c2d.Problem(time_step=1e-5)
    block = problem.add_body(c2d.Body(mesh, rubber, loads=[c2d.Load.pressure("top", pressure)]))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), block, mesh.edge_nodes("bottom"), friction=0.5)
    return problem


def test_inverted_element_errors():
    # 1e9 Pa meant as 1e9 of something smaller: a linear strain of 200.
    simulation = pressed_rubber_block(1e9).build()
    error = expect(
        c2d.InvertedElementStepError, c2d.StepError, simulation.step, "body 0 inside out"
    )
    assert isinstance(error, c2d.InvertedElementError) and isinstance(error, RuntimeError)
    assert "wrong units" in str(error) and "step 1 " in str(error)
    assert simulation.step_count == 0
    error = expect(
        c2d.InvertedElementStaticError, c2d.StaticError, simulation.solve_static, "wrong units"
    )
    assert isinstance(error, c2d.InvertedElementError)
    assert not isinstance(error, c2d.StepError)
    # The physical load (1e5 Pa) runs.
    fine = pressed_rubber_block(1e5).build()
    fine.run_until(1e-4)
    fine.solve_static()
