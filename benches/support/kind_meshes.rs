//! Rectangle meshes of every element kind for the benchmarks, with the
//! node sets "bottom", "right", "top" and "left" of `Mesh::rectangle`.

use contact2d::element::ElementKind;
use contact2d::mesh::{Element, Mesh};

/// The rectangle `[0, width] x [0, height]` on `nx x ny` cells of `kind`
/// (a triangle kind: each cell split along its diagonal from its lower
/// left corner; a quadratic kind: nodes on the lattice of half the cell
/// size, the centres of Q8 cells left out).
pub fn rectangle_of(kind: ElementKind, width: f64, height: f64, nx: usize, ny: usize) -> Mesh {
    let r = kind.order();
    let (mx, my) = (r * nx, r * ny);
    let lattice = |i: usize, j: usize| j * (mx + 1) + i;
    let mut elements: Vec<Vec<usize>> = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (i0, j0) = (r * i, r * j);
            let c = [
                lattice(i0, j0),
                lattice(i0 + r, j0),
                lattice(i0 + r, j0 + r),
                lattice(i0, j0 + r),
            ];
            match kind {
                ElementKind::Quadrilateral4 => elements.push(c.to_vec()),
                ElementKind::Triangle3 => {
                    elements.push(vec![c[0], c[1], c[2]]);
                    elements.push(vec![c[0], c[2], c[3]]);
                }
                _ => {
                    let mid = [
                        lattice(i0 + 1, j0),
                        lattice(i0 + 2, j0 + 1),
                        lattice(i0 + 1, j0 + 2),
                        lattice(i0, j0 + 1),
                    ];
                    let centre = lattice(i0 + 1, j0 + 1);
                    match kind {
                        ElementKind::Quadrilateral9 => {
                            let mut nodes = c.to_vec();
                            nodes.extend(mid);
                            nodes.push(centre);
                            elements.push(nodes);
                        }
                        ElementKind::Quadrilateral8 => {
                            let mut nodes = c.to_vec();
                            nodes.extend(mid);
                            elements.push(nodes);
                        }
                        _ => {
                            elements.push(vec![c[0], c[1], c[2], mid[0], mid[1], centre]);
                            elements.push(vec![c[0], c[2], c[3], centre, mid[2], mid[3]]);
                        }
                    }
                }
            }
        }
    }
    let mut used = vec![false; (mx + 1) * (my + 1)];
    for e in &elements {
        for &k in e {
            used[k] = true;
        }
    }
    let mut number = vec![usize::MAX; used.len()];
    let mut nodes = Vec::new();
    for j in 0..=my {
        for i in 0..=mx {
            let k = lattice(i, j);
            if used[k] {
                number[k] = nodes.len();
                nodes.push([width * i as f64 / mx as f64, height * j as f64 / my as f64]);
            }
        }
    }
    let elements = elements
        .iter()
        .map(|e| {
            let local: Vec<usize> = e.iter().map(|&k| number[k]).collect();
            Element::new(kind, &local).unwrap()
        })
        .collect();
    let mut mesh = Mesh::from_elements(nodes, elements).unwrap();
    // Which lattice points (i, j) lie on each side.
    let sides = [
        ("bottom", [None, Some(0)]),
        ("right", [Some(mx), None]),
        ("top", [None, Some(my)]),
        ("left", [Some(0), None]),
    ];
    for (name, on) in sides {
        let mut set: Vec<(usize, usize)> = Vec::new();
        for j in 0..=my {
            for i in 0..=mx {
                let k = lattice(i, j);
                if used[k] && on[0].is_none_or(|v| v == i) && on[1].is_none_or(|v| v == j) {
                    set.push((i + j, number[k]));
                }
            }
        }
        set.sort_unstable();
        mesh.add_node_set(name, set.into_iter().map(|(_, n)| n).collect())
            .unwrap();
    }
    mesh
}
