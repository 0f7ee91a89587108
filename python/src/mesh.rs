//! `contact2d.Mesh`: a validated mesh of bilinear quadrilaterals.

use std::path::PathBuf;

use contact2d::element::ElementKind;
use contact2d::mesh::{Edge, Element, Mesh};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::{input_error, OrRaise};

/// An edge of a structured mesh from its name.
pub fn edge(name: &str) -> PyResult<Edge> {
    Edge::ALL
        .into_iter()
        .find(|edge| edge.name() == name)
        .ok_or_else(|| {
            input_error(format!(
                "unknown edge {name:?}: expected \"bottom\", \"right\", \"top\" or \"left\""
            ))
        })
}

/// A validated mesh: node coordinates, counter-clockwise elements of any
/// kind of one order (linear triangles T3 and quadrilaterals Q4, or
/// quadratic T6, Q8, Q9), named node sets and edge sets.
///
/// Mesh(nodes, elements, node_sets=None)
///
/// ``nodes`` is an (n, 2) array of coordinates, ``elements`` an (m, k)
/// array of node numbers (from 0), counter-clockwise, in Gmsh's (and
/// VTK's) node order, where k = 3 (T3), 4 (Q4), 6 (T6), 8 (Q8) or 9 (Q9);
/// for a mixed mesh, a list of rows of those lengths. ``node_sets`` is an
/// optional dict of name -> node numbers. The mesh is checked (finite
/// coordinates, nodes in range, no inverted, collapsed or overlapping
/// element, no unused node); a bad one raises ``contact2d.MeshError``.
/// Meshes are values: the transforms return new meshes.
#[pyclass(name = "Mesh", module = "contact2d", frozen)]
#[derive(Clone)]
pub struct PyMesh {
    pub inner: Mesh,
}

#[pymethods]
impl PyMesh {
    #[new]
    #[pyo3(signature = (nodes, elements, node_sets = None))]
    fn new(
        nodes: &Bound<'_, PyAny>,
        elements: &Bound<'_, PyAny>,
        node_sets: Option<&Bound<'_, pyo3::types::PyDict>>,
    ) -> PyResult<Self> {
        let nodes = arrays::points(nodes, "Mesh: nodes")?;
        let rows = arrays::element_rows(elements, "Mesh: elements")?;
        let mut elements = Vec::with_capacity(rows.len());
        for (e, row) in rows.iter().enumerate() {
            let kind = kind_of(row.len()).ok_or_else(|| {
                input_error(format!(
                    "Mesh: elements: element {e} has {} nodes; an element has 3 (T3), 4 (Q4), 6 (T6), \
                     8 (Q8) or 9 (Q9)",
                    row.len()
                ))
            })?;
            elements.push(Element::new(kind, row).or_raise()?);
        }
        let mut mesh = Mesh::from_elements(nodes, elements).or_raise()?;
        if let Some(sets) = node_sets {
            for (name, nodes) in sets.iter() {
                let name: String = name
                    .extract()
                    .map_err(|_| input_error("Mesh: node set names must be strings"))?;
                let what = format!("Mesh: node set {name:?}");
                let nodes = arrays::indices(&nodes, Some(mesh.node_count()), &what)?;
                mesh.add_node_set(&name, nodes).or_raise()?;
            }
        }
        Ok(PyMesh { inner: mesh })
    }

    /// Mesh.rectangle(origin, size, nx, ny) -> Mesh
    ///
    /// The structured mesh of the rectangle with lower-left corner
    /// ``origin`` and ``size`` (width, height), ``nx`` by ``ny`` elements;
    /// node (i, j) is number ``j * (nx + 1) + i``. It has the node sets
    /// "bottom", "right", "top" and "left".
    #[staticmethod]
    fn rectangle(
        origin: &Bound<'_, PyAny>,
        size: &Bound<'_, PyAny>,
        nx: i64,
        ny: i64,
    ) -> PyResult<Self> {
        let origin = arrays::pair(origin, "Mesh.rectangle: origin")?;
        let size = arrays::pair(size, "Mesh.rectangle: size")?;
        let nx = arrays::natural(nx, "Mesh.rectangle: nx")?;
        let ny = arrays::natural(ny, "Mesh.rectangle: ny")?;
        Ok(PyMesh {
            inner: Mesh::rectangle(origin, size, nx, ny).or_raise()?,
        })
    }

    /// Mesh.structured(nx, ny, position) -> Mesh
    ///
    /// A structured mesh of ``nx`` by ``ny`` elements whose node (i, j)
    /// is at ``position(i, j)`` (a function returning (x, y)).
    #[staticmethod]
    fn structured(nx: i64, ny: i64, position: &Bound<'_, PyAny>) -> PyResult<Self> {
        let nx = arrays::natural(nx, "Mesh.structured: nx")?;
        let ny = arrays::natural(ny, "Mesh.structured: ny")?;
        let mut failure: Option<PyErr> = None;
        let failed = std::cell::RefCell::new(&mut failure);
        let result = Mesh::structured(nx, ny, |i, j| {
            let point = position
                .call1((i, j))
                .and_then(|p| arrays::pair(&p, "Mesh.structured: position(i, j)"));
            match point {
                Ok(p) => p,
                Err(error) => {
                    failed.borrow_mut().get_or_insert(error);
                    [f64::NAN, f64::NAN]
                }
            }
        });
        if let Some(error) = failure {
            return Err(error);
        }
        Ok(PyMesh {
            inner: result.or_raise()?,
        })
    }

    /// Mesh.from_gmsh(path) -> Mesh
    ///
    /// Read a Gmsh ``.msh`` file (format 4.1, ASCII or binary) of
    /// quadrilaterals; physical groups become node sets (and, for
    /// curves, edge sets) under their names.
    #[staticmethod]
    fn from_gmsh(path: PathBuf) -> PyResult<Self> {
        Ok(PyMesh {
            inner: Mesh::from_gmsh(path).or_raise()?,
        })
    }

    /// Mesh.from_gmsh_bytes(data) -> Mesh
    ///
    /// The same as ``from_gmsh``, from the file's content.
    #[staticmethod]
    fn from_gmsh_bytes(data: &[u8]) -> PyResult<Self> {
        Ok(PyMesh {
            inner: Mesh::from_gmsh_bytes(data).or_raise()?,
        })
    }

    /// The node coordinates, an (n, 2) float64 array (a copy).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        arrays::points_array(py, self.inner.nodes())
    }

    /// The elements' node numbers, an (m, k) int64 array (a copy),
    /// counter-clockwise in Gmsh's node order, k the nodes per element; in a
    /// mixed mesh k is the largest count and shorter rows end in -1 (see
    /// ``element_kinds``).
    #[getter]
    fn elements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let elements = self.inner.elements();
        let width = elements.iter().map(|e| e.nodes().len()).max().unwrap_or(4);
        let flat: Vec<i64> = elements
            .iter()
            .flat_map(|e| {
                let nodes = e.nodes();
                (0..width).map(move |k| nodes.get(k).map_or(-1, |&n| n as i64))
            })
            .collect();
        numpy::ndarray::Array2::from_shape_vec((elements.len(), width), flat)
            .expect("width entries per row")
            .into_pyarray(py)
    }

    /// The number of nodes.
    #[getter]
    fn node_count(&self) -> usize {
        self.inner.node_count()
    }

    /// The kind of every element: "T3", "Q4", "T6", "Q8" or "Q9".
    #[getter]
    fn element_kinds(&self) -> Vec<&'static str> {
        self.inner
            .elements()
            .iter()
            .map(|e| match e.kind() {
                ElementKind::Triangle3 => "T3",
                ElementKind::Quadrilateral4 => "Q4",
                ElementKind::Triangle6 => "T6",
                ElementKind::Quadrilateral8 => "Q8",
                ElementKind::Quadrilateral9 => "Q9",
            })
            .collect()
    }

    /// The number of elements.
    #[getter]
    fn element_count(&self) -> usize {
        self.inner.element_count()
    }

    /// (nx, ny) for a structured mesh, else None.
    #[getter]
    fn structured_size(&self) -> Option<(usize, usize)> {
        self.inner.structured_size()
    }

    /// A length typical of the elements (used by relative tolerances).
    #[getter]
    fn characteristic_length(&self) -> f64 {
        self.inner.characteristic_length()
    }

    /// edge_nodes(edge) -> int64 array
    ///
    /// The nodes of an edge of a structured mesh, ``"bottom"``, ``"top"``
    /// (left to right), ``"left"`` or ``"right"`` (bottom to top).
    fn edge_nodes<'py>(&self, py: Python<'py>, edge: &str) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let nodes = self.inner.edge_nodes(self::edge(edge)?).or_raise()?;
        Ok(arrays::index_array(py, &nodes))
    }

    /// node_set(name) -> int64 array
    ///
    /// The nodes of a named node set (a Gmsh physical group, or an edge of
    /// a structured mesh), in their stored order.
    fn node_set<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<i64>>> {
        match self.inner.node_set(name) {
            Some(nodes) => Ok(arrays::index_array(py, nodes)),
            None => Err(input_error(format!(
                "the mesh has no node set {name:?}; it has {:?}",
                self.inner.node_set_names().collect::<Vec<_>>()
            ))),
        }
    }

    /// The names of the node sets.
    #[getter]
    fn node_set_names(&self) -> Vec<String> {
        self.inner.node_set_names().map(str::to_owned).collect()
    }

    /// edge_set(name) -> (k, 2) int64 array
    ///
    /// A named chain of boundary edges (a Gmsh physical curve), each
    /// (first, second) with the body on its left.
    fn edge_set<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray2<i64>>> {
        match self.inner.edge_set(name) {
            Some(edges) => Ok(arrays::rows_array(py, edges)),
            None => Err(input_error(format!(
                "the mesh has no edge set {name:?}; it has {:?}",
                self.inner.edge_set_names().collect::<Vec<_>>()
            ))),
        }
    }

    /// The names of the edge sets.
    #[getter]
    fn edge_set_names(&self) -> Vec<String> {
        self.inner.edge_set_names().map(str::to_owned).collect()
    }

    /// with_node_set(name, nodes) -> Mesh
    ///
    /// A copy of the mesh with one more named node set.
    fn with_node_set(&self, name: &str, nodes: &Bound<'_, PyAny>) -> PyResult<Self> {
        let what = format!("with_node_set: {name:?}");
        let nodes = arrays::indices(nodes, Some(self.inner.node_count()), &what)?;
        let mut mesh = self.inner.clone();
        mesh.add_node_set(name, nodes).or_raise()?;
        Ok(PyMesh { inner: mesh })
    }

    /// The boundary nodes, sorted.
    fn boundary_nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        arrays::index_array(py, &self.inner.boundary_nodes())
    }

    /// The boundary edges, (k, 2), each with the body on its left.
    fn boundary_edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        arrays::rows_array(py, &self.inner.boundary_edges())
    }

    /// closest_node(point) -> int: the node nearest to ``point``.
    fn closest_node(&self, point: &Bound<'_, PyAny>) -> PyResult<usize> {
        let point = arrays::pair(point, "closest_node: point")?;
        Ok(self.inner.closest_node(point))
    }

    /// scaled(factor) -> Mesh: the mesh scaled by ``factor`` about the origin.
    fn scaled(&self, factor: f64) -> PyResult<Self> {
        Ok(PyMesh {
            inner: self.inner.scaled(factor).or_raise()?,
        })
    }

    /// translated(offset) -> Mesh: the mesh moved by ``offset`` (dx, dy).
    fn translated(&self, offset: &Bound<'_, PyAny>) -> PyResult<Self> {
        let offset = arrays::pair(offset, "translated: offset")?;
        Ok(PyMesh {
            inner: self.inner.translated(offset).or_raise()?,
        })
    }

    /// rotated(angle, centre=(0, 0)) -> Mesh: the mesh turned
    /// counter-clockwise by ``angle`` radians about ``centre``.
    #[pyo3(signature = (angle, centre = None))]
    fn rotated(&self, angle: f64, centre: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let centre = match centre {
            Some(c) => arrays::pair(c, "rotated: centre")?,
            None => [0.0, 0.0],
        };
        Ok(PyMesh {
            inner: self.inner.rotated(angle, centre).or_raise()?,
        })
    }

    /// stretched(factors) -> Mesh: the mesh scaled by (sx, sy) about the origin.
    fn stretched(&self, factors: &Bound<'_, PyAny>) -> PyResult<Self> {
        let factors = arrays::pair(factors, "stretched: factors")?;
        Ok(PyMesh {
            inner: self.inner.stretched(factors).or_raise()?,
        })
    }

    /// mirrored(point, direction) -> Mesh: the mirror image in the line
    /// through ``point`` along ``direction`` (elements kept counter-clockwise).
    fn mirrored(&self, point: &Bound<'_, PyAny>, direction: &Bound<'_, PyAny>) -> PyResult<Self> {
        let point = arrays::pair(point, "mirrored: point")?;
        let direction = arrays::pair(direction, "mirrored: direction")?;
        Ok(PyMesh {
            inner: self.inner.mirrored(point, direction).or_raise()?,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh({} nodes, {} elements{})",
            self.inner.node_count(),
            self.inner.element_count(),
            match self.inner.structured_size() {
                Some((nx, ny)) => format!(", structured {nx} x {ny}"),
                None => String::new(),
            }
        )
    }
}

/// The element kind with `nodes` nodes.
fn kind_of(nodes: usize) -> Option<ElementKind> {
    match nodes {
        3 => Some(ElementKind::Triangle3),
        4 => Some(ElementKind::Quadrilateral4),
        6 => Some(ElementKind::Triangle6),
        8 => Some(ElementKind::Quadrilateral8),
        9 => Some(ElementKind::Quadrilateral9),
        _ => None,
    }
}
