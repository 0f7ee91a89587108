"""Meshes from numpy arrays and from Gmsh files."""

import numpy as np
import pytest

import contact2d as c2d
from conftest import REPOSITORY

HALF_DISK = REPOSITORY / "examples" / "data" / "half_disk.msh"


def test_a_mesh_from_numpy_arrays_round_trips():
    x, y = np.meshgrid(np.linspace(0.0, 2.0, 3), np.linspace(0.0, 1.0, 2))
    nodes = np.column_stack([x.ravel(), y.ravel()])
    elements = np.array([[0, 1, 4, 3], [1, 2, 5, 4]], dtype=np.int32)
    mesh = c2d.Mesh(nodes, elements, node_sets={"bottom": [0, 1, 2]})
    assert mesh.nodes.dtype == np.float64 and mesh.nodes.shape == (6, 2)
    assert mesh.elements.dtype == np.int64 and mesh.elements.shape == (2, 4)
    assert np.array_equal(mesh.nodes, nodes)
    assert np.array_equal(mesh.elements, elements)
    assert list(mesh.node_set("bottom")) == [0, 1, 2]
    assert mesh.structured_size is None
    # Array-likes: lists, non-contiguous views, other dtypes.
    same = c2d.Mesh(nodes.tolist(), elements.astype(np.uint64))
    assert np.array_equal(same.nodes, mesh.nodes)
    view = np.asfortranarray(nodes)[:, :]
    assert np.array_equal(c2d.Mesh(view, elements).nodes, nodes)


def test_rectangle_edges_and_transforms():
    mesh = c2d.Mesh.rectangle((0.0, 0.0), (0.08, 0.04), 16, 8)
    assert (mesh.node_count, mesh.element_count) == (153, 128)
    assert mesh.structured_size == (16, 8)
    assert list(mesh.edge_nodes("bottom")) == list(range(17))
    assert list(mesh.edge_nodes("left")) == [17 * j for j in range(9)]
    assert list(mesh.node_set("top")) == list(mesh.edge_nodes("top"))
    assert mesh.nodes[8].tolist() == [0.04, 0.0]  # point A
    moved = mesh.translated((1.0, 2.0))
    np.testing.assert_allclose(moved.nodes, mesh.nodes + [1.0, 2.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(mesh.scaled(2.0).nodes, 2.0 * mesh.nodes, rtol=1e-15)
    turned = mesh.rotated(np.pi / 2)
    np.testing.assert_allclose(turned.nodes[:, 0], -mesh.nodes[:, 1], atol=1e-15)
    np.testing.assert_allclose(turned.nodes[:, 1], mesh.nodes[:, 0], atol=1e-15)
    around = mesh.rotated(np.pi, centre=(0.04, 0.02))
    np.testing.assert_allclose(around.nodes, mesh.nodes[::-1], atol=1e-15)
    mirrored = mesh.mirrored((0.0, 0.0), (0.0, 1.0))
    assert mirrored.structured_size is None
    np.testing.assert_allclose(mesh.stretched((2.0, 0.5)).nodes, mesh.nodes * [2.0, 0.5])
    assert len(mesh.boundary_nodes()) == 2 * (16 + 8)
    assert mesh.closest_node((0.041, 0.001)) == 8


def test_structured_from_a_function():
    mesh = c2d.Mesh.structured(4, 2, lambda i, j: (0.1 * i, 0.05 * j + 0.01 * i))
    assert mesh.structured_size == (4, 2)
    assert mesh.nodes[14].tolist() == pytest.approx([0.4, 0.14])

    def broken(i, j):
        if i == 3:
            raise ArithmeticError("no such point")
        return (i, j)

    with pytest.raises(ArithmeticError, match="no such point"):
        c2d.Mesh.structured(4, 2, broken)


def test_a_gmsh_mesh():
    mesh = c2d.Mesh.from_gmsh(HALF_DISK)
    assert mesh.node_count > 0 and mesh.element_count > 0
    assert mesh.node_set_names  # the physical groups
    same = c2d.Mesh.from_gmsh_bytes(HALF_DISK.read_bytes())
    assert np.array_equal(same.nodes, mesh.nodes)
    assert np.array_equal(same.elements, mesh.elements)
    for name in mesh.edge_set_names:
        edges = mesh.edge_set(name)
        assert edges.shape[1] == 2
        assert set(edges.ravel()) <= set(mesh.boundary_nodes())


def test_a_gmsh_mesh_drops_on_a_floor():
    """The README's model: the half disk, scaled to 5 cm, dropped on a floor."""
    mesh = c2d.Mesh.from_gmsh(HALF_DISK).scaled(0.05)
    lowest = mesh.nodes[:, 1].min()
    mesh = mesh.translated((0.0, 1e-4 - lowest))
    rubber = c2d.Material.plane_strain(
        youngs_modulus=1.0e6, poissons_ratio=0.45, density=1100.0, thickness=1.0
    )
    problem = c2d.Problem(time_step=1e-4, gravity=(0.0, -9.81))
    body = problem.add_body(c2d.Body(mesh, rubber))
    problem.rigid_obstacle(c2d.Obstacle.floor(0.0), body, mesh.boundary_nodes(), friction=0.3)
    simulation = problem.build()
    touched = []
    simulation.run_until(
        0.02, callback=lambda s: touched.append(s.last_step()["normal_force"].sum() > 0.0)
    )
    # Free fall for 0.1 mm (4.5 ms), then contact.
    first = touched.index(True)
    assert 40 <= first <= 50



def test_meshio_reads_the_same_gmsh_mesh():
    meshio = pytest.importorskip("meshio")
    data = meshio.read(HALF_DISK)
    quads = np.vstack([block.data for block in data.cells if block.type == "quad"])
    used = np.unique(quads)
    mesh = c2d.Mesh.from_gmsh(HALF_DISK)
    assert len(quads) == mesh.element_count
    assert len(used) == mesh.node_count
