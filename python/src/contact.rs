//! `contact2d.Obstacle` and `contact2d.Surface`.

use contact2d::contact::{Obstacle, Surface};
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::OrRaise;
use crate::mesh::edge;

/// A rigid obstacle: ``Obstacle.floor(y)``, ``Obstacle.half_plane(point,
/// outward_normal)`` or ``Obstacle.polyline(points)``. Nodes meet it
/// through ``Problem.rigid_obstacle``.
#[pyclass(name = "Obstacle", module = "contact2d", frozen)]
#[derive(Clone)]
pub struct PyObstacle {
    pub inner: Obstacle,
}

#[pymethods]
impl PyObstacle {
    /// Obstacle.floor(y) -> Obstacle: the half-plane below the line ``y`` (normal +y).
    #[staticmethod]
    fn floor(y: f64) -> PyResult<Self> {
        Ok(PyObstacle {
            inner: Obstacle::floor(y).or_raise()?,
        })
    }

    /// Obstacle.half_plane(point, outward_normal) -> Obstacle
    ///
    /// The rigid half-plane whose boundary passes through ``point``, with
    /// ``outward_normal`` (any nonzero length) pointing out of it, toward the bodies.
    #[staticmethod]
    fn half_plane(point: &Bound<'_, PyAny>, outward_normal: &Bound<'_, PyAny>) -> PyResult<Self> {
        let point = arrays::pair(point, "Obstacle.half_plane: point")?;
        let normal = arrays::pair(outward_normal, "Obstacle.half_plane: outward_normal")?;
        Ok(PyObstacle {
            inner: Obstacle::half_plane(point, normal).or_raise()?,
        })
    }

    /// Obstacle.polyline(points) -> Obstacle
    ///
    /// A rigid polyline through ``points`` ((k, 2), k >= 2); the solid is
    /// to the right of the direction of travel.
    #[staticmethod]
    fn polyline(points: &Bound<'_, PyAny>) -> PyResult<Self> {
        let points = arrays::points(points, "Obstacle.polyline: points")?;
        Ok(PyObstacle {
            inner: Obstacle::polyline(points).or_raise()?,
        })
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}

/// A contact surface: an open chain of boundary nodes of one body, for
/// ``Problem.surface_contact``. ``body`` is the number returned by
/// ``Problem.add_body``.
#[pyclass(name = "Surface", module = "contact2d", frozen)]
#[derive(Clone)]
pub struct PySurface {
    pub inner: Surface,
}

#[pymethods]
impl PySurface {
    /// Surface.edge(body, edge) -> Surface: an edge ("bottom", "right",
    /// "top", "left") of a structured mesh.
    #[staticmethod]
    fn edge(body: i64, edge: &str) -> PyResult<Self> {
        let body = arrays::natural(body, "Surface.edge: body")?;
        Ok(PySurface {
            inner: Surface::edge(body, self::edge(edge)?),
        })
    }

    /// Surface.nodes(body, nodes) -> Surface: the chain of the given
    /// boundary nodes (checked when the problem is built).
    #[staticmethod]
    fn nodes(body: i64, nodes: &Bound<'_, PyAny>) -> PyResult<Self> {
        let body = arrays::natural(body, "Surface.nodes: body")?;
        let nodes = arrays::indices(nodes, None, "Surface.nodes: nodes")?;
        Ok(PySurface {
            inner: Surface::nodes(body, nodes),
        })
    }

    /// Surface.node_set(body, name) -> Surface: a named node or edge set
    /// of the body's mesh.
    #[staticmethod]
    fn node_set(body: i64, name: &str) -> PyResult<Self> {
        let body = arrays::natural(body, "Surface.node_set: body")?;
        Ok(PySurface {
            inner: Surface::node_set(body, name),
        })
    }

    /// The body's number.
    #[getter]
    fn body(&self) -> usize {
        self.inner.body().index()
    }

    fn __repr__(&self) -> String {
        format!("{:?}", self.inner)
    }
}
