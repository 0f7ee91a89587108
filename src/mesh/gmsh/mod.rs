//! Reading Gmsh `.msh` files (format 2.2, 4.0 or 4.1, ASCII or binary): see
//! [`Mesh::from_gmsh`] for what is read and how.
//!
//! The reader (in `parse.rs`) is this crate's own, about 400 lines:
//! the `mshio` crate (0.4.2) parses the same format but not
//! `$PhysicalNames`, which the node-set names need, and panics on some
//! malformed headers, where a reader must return an error.

use std::collections::{BTreeMap, HashMap};

mod parse;

use super::{Element, Mesh, MeshError};
use crate::element::{ElementKind, MAX_NODES};
use parse::{element_dimension, element_type, parse, MshFile, LINE, POINT, QUADRATIC_LINE};

/// What the reader takes and how to get it out of Gmsh, appended to the
/// refusal of other element types.
const ORDER_HINT: &str = "contact2d reads 3- and 6-node triangles and 4-, 8- and 9-node \
quadrilaterals (Gmsh types 2, 9, 3, 16 and 10; lines and points are allowed for physical \
groups). Mesh with elements of order 1 or 2: in the .geo file `Mesh.ElementOrder = 1;` (or 2), \
on the command line `-order 1` (or 2), in the Python API `gmsh.model.mesh.setOrder(1)` (or 2) \
after `gmsh.model.mesh.generate(2)`; for third-order and higher elements, or incomplete \
elements other than the 8-node quadrilateral, lower the order (`Mesh.SecondOrderIncomplete` \
only matters for quadrilaterals)";

/// Why a Gmsh file could not be read, or why its mesh is not one this
/// crate accepts.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum GmshError {
    /// The file could not be read.
    #[error("cannot read {path}: {message}")]
    Io {
        /// The path given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The content is not a well-formed MSH file (truncated, a wrong
    /// number, a missing section end...).
    #[error("malformed .msh file at byte {offset}: {message}")]
    Malformed {
        /// Where the problem was found, in bytes from the start.
        offset: usize,
        /// What was expected.
        message: String,
    },
    /// A format version other than 2.2, 4.0 and 4.1.
    #[error("MSH format version {version} is not supported: save the mesh as MSH 4.1, 4.0 or 2.2 (`Mesh.MshFileVersion = 4.1;`, or `-format msh41` on the command line)")]
    UnsupportedVersion {
        /// The version in the file's header.
        version: String,
    },
    /// The file has elements of a type the crate cannot use (anything but
    /// triangles and quadrilaterals of order 1 or 2, lines and points). The
    /// message says which element kinds are read and how to get them from
    /// Gmsh.
    #[error("the file has {count} {name} elements (Gmsh element type {gmsh_type}; its surface elements: {found}). {hint}", hint = ORDER_HINT)]
    UnsupportedElements {
        /// Gmsh's name of the element type, e.g. `"3-node triangle"`.
        name: &'static str,
        /// Gmsh's number of the element type.
        gmsh_type: i32,
        /// How many elements of that type the file has.
        count: usize,
        /// Every type of surface element in the file with its count, e.g.
        /// `"120 10-node third-order triangles and 8 4-node
        /// quadrilaterals"`: what the user has to convert.
        found: String,
    },
    /// Surface elements of both orders, e.g. linear triangles with
    /// quadratic ones: their shared edges would not be compatible.
    #[error("the file mixes element orders: it has {found}; a mesh may mix triangles and quadrilaterals of one order only (3-node triangles with 4-node quadrilaterals, or 6-node triangles with 8- and 9-node quadrilaterals): mesh the whole model with one `Mesh.ElementOrder`")]
    MixedOrders {
        /// Every type of surface element in the file with its count.
        found: String,
    },
    /// A three-dimensional model: volume entities or elements, or a node
    /// with `z != 0`.
    #[error("the mesh is three-dimensional ({reason}); contact2d reads plane meshes in z = 0")]
    ThreeDimensional {
        /// What was found.
        reason: String,
    },
    /// Never returned any more: a file without surface elements is
    /// [`GmshError::NoSurfaceElements`].
    #[deprecated(note = "a file without surface elements is GmshError::NoSurfaceElements")]
    #[error("the file has no 4-node quadrilaterals")]
    NoQuadrilaterals,
    /// The file has no triangles or quadrilaterals.
    #[error("the file has no triangles or quadrilaterals (with physical groups, Gmsh saves only the elements of physical groups: add a `Physical Surface`, or set `Mesh.SaveAll = 1;`)")]
    NoSurfaceElements,
    /// A physical group has a node, or a line whose end nodes are not an
    /// edge of an element, outside the mesh of surface elements.
    #[error("physical group {group:?} has a node or line outside the mesh of triangles and quadrilaterals (Gmsh node {node_tag})")]
    GroupOutsideMesh {
        /// The node set name the group would have had.
        group: String,
        /// Gmsh's tag of an offending node.
        node_tag: u64,
    },
}

/// The node set name of a physical group.
fn group_name(file: &MshFile, dimension: i32, tag: i32) -> String {
    match file.physical_names.get(&(dimension, tag)) {
        Some(name) => name.clone(),
        None => {
            let kind = ["point", "curve", "surface", "volume"][dimension.clamp(0, 3) as usize];
            format!("physical {kind} {tag}")
        }
    }
}

/// Refuse what the crate does not model: element types other than
/// triangles and quadrilaterals of order 1 or 2, lines and points, and
/// anything three-dimensional.
fn check_supported(file: &MshFile) -> Result<(), GmshError> {
    if file.volumes > 0 {
        return Err(GmshError::ThreeDimensional {
            reason: format!("{} volume entities", file.volumes),
        });
    }
    if let Some(block) = file
        .blocks
        .iter()
        .find(|b| b.dimension == 3 || element_dimension(b.gmsh_type) == 3)
    {
        let (name, _) = element_type(block.gmsh_type).unwrap_or(("volume", 0));
        return Err(GmshError::ThreeDimensional {
            reason: format!("{name} elements"),
        });
    }
    // The surface elements are named before the lines of their boundary:
    // they are what the user meshed and has to change.
    if let Some(block) = file
        .blocks
        .iter()
        .filter(|b| {
            ElementKind::from_gmsh_type(b.gmsh_type).is_none()
                && ![LINE, QUADRATIC_LINE, POINT].contains(&b.gmsh_type)
        })
        .max_by_key(|b| {
            (
                element_dimension(b.gmsh_type),
                std::cmp::Reverse(b.gmsh_type),
            )
        })
    {
        let (name, per_element) = element_type(block.gmsh_type).unwrap_or(("unknown", 1));
        let count = file
            .blocks
            .iter()
            .filter(|b| b.gmsh_type == block.gmsh_type)
            .map(|b| b.nodes.len() / per_element)
            .sum();
        return Err(GmshError::UnsupportedElements {
            name,
            gmsh_type: block.gmsh_type,
            count,
            found: surface_elements(file),
        });
    }
    let mut orders = file
        .blocks
        .iter()
        .filter_map(|b| ElementKind::from_gmsh_type(b.gmsh_type))
        .map(ElementKind::order);
    if let Some(first) = orders.next() {
        if orders.any(|order| order != first) {
            return Err(GmshError::MixedOrders {
                found: surface_elements(file),
            });
        }
    }
    if let Some(p) = file.coordinates.iter().find(|p| p[2] != 0.0) {
        return Err(GmshError::ThreeDimensional {
            reason: format!("a node at z = {}", p[2]),
        });
    }
    Ok(())
}

/// The surface element types of a file with their counts, in order of
/// Gmsh type: `"40 3-node triangles and 1 4-node quadrilateral"`.
fn surface_elements(file: &MshFile) -> String {
    let mut counts: Vec<(i32, usize)> = Vec::new();
    for block in file
        .blocks
        .iter()
        .filter(|b| element_dimension(b.gmsh_type) == 2)
    {
        let per_element = element_type(block.gmsh_type).map_or(1, |(_, n)| n);
        let count = block.nodes.len() / per_element;
        match counts.iter_mut().find(|(t, _)| *t == block.gmsh_type) {
            Some((_, total)) => *total += count,
            None => counts.push((block.gmsh_type, count)),
        }
    }
    counts.sort_unstable();
    let items: Vec<String> = counts
        .iter()
        .map(|&(gmsh_type, count)| {
            let name = element_type(gmsh_type).map_or("unknown", |(name, _)| name);
            let plural = if count == 1 { "" } else { "s" };
            format!("{count} {name}{plural}")
        })
        .collect();
    match items.as_slice() {
        [] => "none".to_string(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Twice the signed area of the polygon of an element's corners (positive
/// counter-clockwise).
fn twice_signed_area(p: &[[f64; 2]]) -> f64 {
    (0..p.len())
        .map(|a| {
            let (q, r) = (p[a], p[(a + 1) % p.len()]);
            q[0] * r[1] - r[0] * q[1]
        })
        .sum()
}

fn build(file: &MshFile) -> Result<Mesh, MeshError> {
    check_supported(file)?;
    let mut position: HashMap<u64, usize> = HashMap::with_capacity(file.node_tags.len());
    for (k, &tag) in file.node_tags.iter().enumerate() {
        if position.insert(tag, k).is_some() {
            return Err(GmshError::Malformed {
                offset: 0,
                message: format!("node tag {tag} appears twice in $Nodes"),
            }
            .into());
        }
    }
    let file_index = |tag: u64| {
        position
            .get(&tag)
            .copied()
            .ok_or_else(|| GmshError::Malformed {
                offset: 0,
                message: format!(
                    "an element refers to node tag {tag}, which $Nodes does not define"
                ),
            })
    };
    // Surface elements with file node indices, then the used nodes
    // renumbered in file order.
    let mut surface = Vec::new();
    for block in &file.blocks {
        let Some(kind) = ElementKind::from_gmsh_type(block.gmsh_type) else {
            continue;
        };
        for tags in block.nodes.chunks_exact(kind.node_count()) {
            let mut element = [0; MAX_NODES];
            for (node, &tag) in element.iter_mut().zip(tags) {
                *node = file_index(tag)?;
            }
            surface.push((kind, element));
        }
    }
    if surface.is_empty() {
        return Err(GmshError::NoSurfaceElements.into());
    }
    let mut number = vec![usize::MAX; file.node_tags.len()];
    for (kind, element) in &surface {
        for &k in &element[..kind.node_count()] {
            number[k] = 0;
        }
    }
    let mut nodes = Vec::new();
    for (k, n) in number.iter_mut().enumerate() {
        if *n == 0 {
            *n = nodes.len();
            let p = file.coordinates[k];
            nodes.push([p[0], p[1]]);
        }
    }
    let mut elements = Vec::with_capacity(surface.len());
    for (kind, element) in &surface {
        let local: Vec<usize> = element[..kind.node_count()]
            .iter()
            .map(|&k| number[k])
            .collect();
        let element = Element::new(*kind, &local)?;
        let corners: Vec<[f64; 2]> = element.corners().iter().map(|&n| nodes[n]).collect();
        elements.push(if twice_signed_area(&corners) < 0.0 {
            element.reversed()
        } else {
            element
        });
    }
    let mut mesh = Mesh::from_elements(nodes, elements)?;
    add_groups(file, &mut mesh, &position, &number)?;
    Ok(mesh)
}

/// A physical group being collected: its nodes (surfaces, points) and its
/// curves, each a list of edges.
#[derive(Default)]
struct Group {
    nodes: Vec<usize>,
    curves: Vec<Vec<[usize; 2]>>,
}

/// The edges of a group's curves in one list, the curves ordered so that
/// each starts where the previous one ends wherever the curves allow it:
/// first a curve whose start ends no other curve (the first curve if they
/// form a loop), then the curve that starts at its end, and so on; the
/// next unused curve in file order where the chain breaks.
fn joined(curves: Vec<Vec<[usize; 2]>>) -> Vec<[usize; 2]> {
    let start = |c: &[[usize; 2]]| c[0][0];
    let end = |c: &[[usize; 2]]| c[c.len() - 1][1];
    let is_head: Vec<bool> = curves
        .iter()
        .map(|c| !curves.iter().any(|d| end(d) == start(c)))
        .collect();
    let mut used = vec![false; curves.len()];
    let mut edges = Vec::with_capacity(curves.iter().map(Vec::len).sum());
    let mut last: Option<usize> = None;
    for _ in 0..curves.len() {
        let unused = |k: &usize| !used[*k];
        let next = last
            .and_then(|node| {
                (0..curves.len())
                    .filter(unused)
                    .find(|&k| start(&curves[k]) == node)
            })
            .or_else(|| (0..curves.len()).filter(unused).find(|&k| is_head[k]))
            .or_else(|| (0..curves.len()).find(unused));
        let Some(k) = next else { break };
        used[k] = true;
        last = Some(end(&curves[k]));
        edges.extend_from_slice(&curves[k]);
    }
    edges
}

/// The physical groups of the file as node sets and, for curves, edge sets.
fn add_groups(
    file: &MshFile,
    mesh: &mut Mesh,
    position: &HashMap<u64, usize>,
    number: &[usize],
) -> Result<(), MeshError> {
    // Undirected element edge -> (oriented edge, number of elements using it).
    let mut edges: HashMap<(usize, usize), ([usize; 2], usize)> = HashMap::new();
    for e in mesh.elements() {
        for k in 0..e.corners().len() {
            let [p, q] = e.edge(k).ends();
            edges.entry((p.min(q), p.max(q))).or_insert(([p, q], 0)).1 += 1;
        }
    }
    // Per group: its node set and, for curves, its edges curve by curve.
    let mut groups: BTreeMap<(i32, i32), Group> = BTreeMap::new();
    for block in &file.blocks {
        let tags = match &block.groups {
            Some(tags) => tags,
            None => match file.entity_groups.get(&(block.dimension, block.entity)) {
                Some(tags) => tags,
                None => continue,
            },
        };
        for &tag in tags {
            let key = (block.dimension, tag);
            let outside = |node_tag| GmshError::GroupOutsideMesh {
                group: group_name(file, key.0, key.1),
                node_tag,
            };
            let mesh_node = |node_tag: u64| {
                position
                    .get(&node_tag)
                    .map(|&k| number[k])
                    .filter(|&n| n != usize::MAX)
                    .ok_or_else(|| outside(node_tag))
            };
            let group = groups.entry(key).or_default();
            let per_line = match block.gmsh_type {
                LINE => 2,
                QUADRATIC_LINE => 3,
                _ => {
                    for &node_tag in &block.nodes {
                        group.nodes.push(mesh_node(node_tag)?);
                    }
                    continue;
                }
            };
            let mut curve = Vec::with_capacity(block.nodes.len() / per_line);
            let mut reverse = None;
            for pair in block.nodes.chunks_exact(per_line) {
                let (p, q) = (mesh_node(pair[0])?, mesh_node(pair[1])?);
                let Some(&(oriented, uses)) = edges.get(&(p.min(q), p.max(q))) else {
                    return Err(outside(pair[1]).into());
                };
                if uses == 1 {
                    reverse.get_or_insert(oriented != [p, q]);
                    curve.push(oriented);
                } else {
                    curve.push([p, q]);
                }
            }
            if reverse == Some(true) {
                curve.reverse();
                for edge in curve
                    .iter_mut()
                    .filter(|e| edges[&(e[0].min(e[1]), e[0].max(e[1]))].1 > 1)
                {
                    edge.reverse();
                }
            }
            if !curve.is_empty() {
                group.curves.push(curve);
            }
        }
    }
    for ((dimension, tag), group) in groups {
        let name = group_name(file, dimension, tag);
        if dimension == 1 {
            let edges = joined(group.curves);
            let mut seen = vec![false; mesh.node_count()];
            let mut nodes = Vec::new();
            for &[p, q] in &edges {
                // A quadratic edge's middle node lies between its ends.
                for n in [Some(p), mesh.edge_middle(p, q), Some(q)]
                    .into_iter()
                    .flatten()
                {
                    if !std::mem::replace(&mut seen[n], true) {
                        nodes.push(n);
                    }
                }
            }
            mesh.add_edge_set(&name, edges)?;
            mesh.add_node_set(&name, nodes)?;
        } else {
            let mut nodes = group.nodes;
            nodes.sort_unstable();
            nodes.dedup();
            mesh.add_node_set(&name, nodes)?;
        }
    }
    Ok(())
}

impl Mesh {
    /// The mesh of a Gmsh `.msh` file (format 2.2, 4.0 or 4.1, ASCII or
    /// binary), with its physical groups as node sets and its physical
    /// curves also as edge sets. [`Mesh::from_gmsh_bytes`] reads the same
    /// content from memory. What is read:
    ///
    /// - **Elements.** All triangles and quadrilaterals of the file, linear
    ///   or quadratic (Gmsh types 2, 3, 9, 16 and 10: T3, Q4, T6, Q8 and Q9,
    ///   see [`ElementKind`]), in file order, form one mesh; kinds of one
    ///   order may be mixed; both orders in one file are refused with
    ///   [`GmshError::MixedOrders`], which lists the element types found.
    ///   Gmsh numbers a surface's elements clockwise when
    ///   the surface's normal points along `-z` (a curve loop given
    ///   clockwise): such elements are reversed ([`Element::reversed`]), not
    ///   rejected. Lines (types 1 and 8) and points (type 15) are read for the
    ///   physical groups only. Any other element type is refused with
    ///   [`GmshError::UnsupportedElements`], naming the surface elements
    ///   before the lines of their boundary, whose message lists every
    ///   surface element type of the file with its count and says how to
    ///   make Gmsh produce elements of order 1 or 2; volume elements, volume
    ///   entities and nodes off the plane `z = 0` with
    ///   [`GmshError::ThreeDimensional`].
    /// - **Nodes.** Those used by an element, renumbered `0, 1, ...` in
    ///   the order of the file's `$Nodes` section; nodes used by no
    ///   element (the centre of a circle, say) are dropped.
    /// - **Physical groups**, as node sets ([`Mesh::node_set`]). A group named
    ///   in `$PhysicalNames` goes under its name; an unnamed one under
    ///   `"physical point N"`, `"physical curve N"` or `"physical surface N"`
    ///   for its dimension and tag `N`. A physical surface holds the nodes of its
    ///   elements and a physical point its nodes, both in increasing node
    ///   number. A physical curve holds the nodes of its edges in the order of
    ///   its edge set, each quadratic edge's middle node between its ends.
    ///   (MSH 2.2 files give an element's physical group as its first tag.)
    /// - **Physical curves**, also as edge sets ([`Mesh::edge_set`], same name):
    ///   the group's line elements as `[first, second]` node pairs, along each
    ///   curve in Gmsh's order. An edge on the boundary of the mesh is oriented
    ///   like its element, counter-clockwise, so the body is on its left
    ///   and the outward normal on its right; if that reverses a curve's first
    ///   boundary edge, the whole curve's list is reversed too, so it stays an
    ///   ordered chain (edges inside the mesh keep Gmsh's direction otherwise).
    ///   The curves of a group follow one another where one starts at the end
    ///   of another (two arcs of a circle make one chain), and in file order
    ///   otherwise.
    ///
    /// A physical group with a node or line that is not part of the
    /// mesh is refused ([`GmshError::GroupOutsideMesh`]). Other
    /// sections (`$Periodic`, `$NodeData`, ...) are skipped. Partitioned files
    /// are not read.
    ///
    /// A recombined mesh comes from a `.geo` script such as
    ///
    /// ```text
    /// Rectangle(1) = {0, 0, 0, 2, 1};
    /// Recombine Surface{1};
    /// Physical Curve("bottom") = {1};
    /// Physical Surface("body") = {1};
    /// ```
    ///
    /// meshed with `gmsh -2 -format msh41 plate.geo`.
    ///
    /// # Errors
    /// [`MeshError::Gmsh`] with a [`GmshError`] for a file that cannot be
    /// read, is malformed or truncated, or holds third-order (or higher) or
    /// three-dimensional elements; any other [`MeshError`] if the
    /// elements do not form a valid mesh (a degenerate element, say),
    /// or if two physical groups have the same name.
    pub fn from_gmsh(path: impl AsRef<std::path::Path>) -> Result<Mesh, MeshError> {
        let path = path.as_ref();
        let data = std::fs::read(path).map_err(|e| GmshError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Mesh::from_gmsh_bytes(&data)
    }

    /// [`Mesh::from_gmsh`] for the content of a `.msh` file in memory.
    ///
    /// # Errors
    /// As [`Mesh::from_gmsh`].
    ///
    /// ```
    /// use contact2d::mesh::{GmshError, Mesh, MeshError};
    /// let truncated = b"$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 4 1 4\n";
    /// assert!(matches!(
    ///     Mesh::from_gmsh_bytes(truncated),
    ///     Err(MeshError::Gmsh(GmshError::Malformed { .. }))
    /// ));
    /// ```
    pub fn from_gmsh_bytes(data: &[u8]) -> Result<Mesh, MeshError> {
        build(&parse(data)?)
    }
}
