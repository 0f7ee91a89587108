//! Numbering of degrees of freedom across bodies, and prescribed displacements.

use std::sync::OnceLock;

use super::AssemblyError;

const PRESCRIBED: usize = usize::MAX;

/// The free numbering, computed on first use after the last `prescribe`.
#[derive(Clone, Debug)]
struct Numbering {
    /// Free index of each global DOF, `PRESCRIBED` for prescribed ones.
    free_of_global: Vec<usize>,
    /// Global DOF of each free index, increasing.
    global_of_free: Vec<usize>,
    /// Prescribed `(global DOF, value)`, by increasing DOF.
    prescribed: Vec<(usize, f64)>,
}

/// The global numbering of the degrees of freedom of one or several bodies,
/// and the prescribed (Dirichlet) displacements.
///
/// # Global numbering
///
/// The nodes of all bodies are numbered one after the other: node `i` of
/// body `b` is global node `offset_b + i`, with `offset_0 = 0` and
/// `offset_{b+1} = offset_b + (nodes of body b)`, and global node `n` has
/// the DOFs `2 n` (x) and `2 n + 1` (y).
///
/// # Free numbering
///
/// Some DOFs have a prescribed displacement `u_p` (zero for a clamp, or any
/// constant value). The remaining *free* DOFs are numbered `0..free_dof_count()`
/// in increasing global order, and all global matrices act on free DOFs
/// only: partitioning `U = (u_f, u_p)`,
///
/// ```text
/// | K_ff  K_fp | | u_f |   | f_f |
/// |            | |     | = |     |     =>    K_ff u_f = f_f - K_fp u_p ,
/// | K_pf  K_pp | | u_p |   | f_p |
/// ```
///
/// so a static or dynamic problem is solved for `u_f` with the constant
/// extra load `-K_fp u_p`
/// ([`SystemMatrices::prescribed_load`](super::SystemMatrices::prescribed_load)),
/// and [`DofMap::scatter`] puts `u_f` and `u_p` back together. Velocities,
/// accelerations and forces on prescribed DOFs are zero
/// ([`DofMap::scatter_homogeneous`]).
///
/// ```
/// use contact2d::assembly::DofMap;
/// # fn main() -> Result<(), contact2d::assembly::AssemblyError> {
/// let mut dofs = DofMap::new(&[4, 3]);       // two bodies, 4 and 3 nodes
/// assert_eq!(dofs.dof_count(), 14);
/// assert_eq!(dofs.global_dof(1, 0, 1)?, 9);   // body 1, node 0, y
/// dofs.prescribe(1, 0, 1, 0.5)?;
/// assert_eq!((dofs.free_dof_count(), dofs.free_index(9), dofs.free_index(10)), (13, None, Some(9)));
/// let mut all = vec![0.0; 14];
/// dofs.scatter(&[1.0; 13], &mut all);
/// assert_eq!((all[8], all[9], all[10]), (1.0, 0.5, 1.0));
/// # Ok(()) }
/// ```
#[derive(Clone, Debug)]
pub struct DofMap {
    /// Node offsets of the bodies, `body_count + 1` entries.
    offsets: Vec<usize>,
    /// Prescribed value of each global DOF.
    values: Vec<Option<f64>>,
    prescribed_count: usize,
    numbering: OnceLock<Numbering>,
}

impl DofMap {
    /// A map for bodies with the given node counts, all DOFs free.
    pub fn new(nodes_per_body: &[usize]) -> DofMap {
        let mut offsets = Vec::with_capacity(nodes_per_body.len() + 1);
        offsets.push(0);
        let mut total = 0usize;
        for &n in nodes_per_body {
            total += n;
            offsets.push(total);
        }
        DofMap {
            offsets,
            values: vec![None; 2 * total],
            prescribed_count: 0,
            numbering: OnceLock::new(),
        }
    }

    fn numbering(&self) -> &Numbering {
        self.numbering.get_or_init(|| {
            let n = self.values.len();
            let mut free_of_global = vec![PRESCRIBED; n];
            let mut global_of_free = Vec::with_capacity(n - self.prescribed_count);
            let mut prescribed = Vec::with_capacity(self.prescribed_count);
            for (g, v) in self.values.iter().enumerate() {
                match v {
                    Some(value) => prescribed.push((g, *value)),
                    None => {
                        free_of_global[g] = global_of_free.len();
                        global_of_free.push(g);
                    }
                }
            }
            Numbering {
                free_of_global,
                global_of_free,
                prescribed,
            }
        })
    }

    /// Free index of every global DOF, `usize::MAX` for prescribed ones.
    pub(crate) fn free_of_global(&self) -> &[usize] {
        &self.numbering().free_of_global
    }

    /// Prescribe the displacement of one DOF: `component` 0 is x, 1 is y.
    /// The value may be nonzero and is constant in time; prescribing a DOF
    /// again replaces its value.
    ///
    /// # Errors
    /// [`AssemblyError::UnknownBody`], [`AssemblyError::UnknownNode`],
    /// [`AssemblyError::BadComponent`], or [`AssemblyError::NonFinite`] for a
    /// non-finite value.
    pub fn prescribe(
        &mut self,
        body: usize,
        node: usize,
        component: usize,
        value: f64,
    ) -> Result<(), AssemblyError> {
        let g = self.global_dof(body, node, component)?;
        if !value.is_finite() {
            return Err(AssemblyError::NonFinite {
                what: "prescribed displacement",
            });
        }
        if self.values[g].replace(value).is_none() {
            self.prescribed_count += 1;
        }
        self.numbering = OnceLock::new();
        Ok(())
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of nodes of body `body` (0 for a body that does not exist).
    pub fn node_count(&self, body: usize) -> usize {
        match (self.offsets.get(body), self.offsets.get(body + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => 0,
        }
    }

    /// Number of DOFs of all bodies, free and prescribed.
    pub fn dof_count(&self) -> usize {
        self.values.len()
    }

    /// Number of free DOFs.
    pub fn free_dof_count(&self) -> usize {
        self.values.len() - self.prescribed_count
    }

    /// The global DOF `2 (offset_body + node) + component`.
    ///
    /// # Errors
    /// [`AssemblyError::UnknownBody`], [`AssemblyError::UnknownNode`] or
    /// [`AssemblyError::BadComponent`].
    pub fn global_dof(
        &self,
        body: usize,
        node: usize,
        component: usize,
    ) -> Result<usize, AssemblyError> {
        let body_count = self.body_count();
        if body >= body_count {
            return Err(AssemblyError::UnknownBody { body, body_count });
        }
        let node_count = self.node_count(body);
        if node >= node_count {
            return Err(AssemblyError::UnknownNode {
                body,
                node,
                node_count,
            });
        }
        if component > 1 {
            return Err(AssemblyError::BadComponent { component });
        }
        Ok(2 * (self.offsets[body] + node) + component)
    }

    /// The global DOFs of body `body`, `2 offset_b .. 2 offset_{b+1}`
    /// (empty for a body that does not exist).
    pub fn body_dof_range(&self, body: usize) -> std::ops::Range<usize> {
        match (self.offsets.get(body), self.offsets.get(body + 1)) {
            (Some(&a), Some(&b)) => 2 * a..2 * b,
            _ => 0..0,
        }
    }

    /// The free index of a global DOF; `None` if it is prescribed or does
    /// not exist.
    pub fn free_index(&self, global_dof: usize) -> Option<usize> {
        match self.numbering().free_of_global.get(global_dof) {
            Some(&f) if f != PRESCRIBED => Some(f),
            _ => None,
        }
    }

    /// The global DOF of free index `free`.
    ///
    /// # Panics
    /// If `free >= self.free_dof_count()`.
    pub fn global_of_free(&self, free: usize) -> usize {
        self.numbering().global_of_free[free]
    }

    /// The prescribed value of a global DOF, `None` if it is free.
    pub fn prescribed_value(&self, global_dof: usize) -> Option<f64> {
        self.values.get(global_dof).copied().flatten()
    }

    /// The prescribed DOFs and their values, by increasing global DOF.
    pub fn prescribed(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.numbering().prescribed.iter().copied()
    }

    fn check_lengths(&self, free: usize, all: usize) {
        assert_eq!(
            free,
            self.free_dof_count(),
            "free-DOF vector has the wrong length"
        );
        assert_eq!(all, self.dof_count(), "all-DOF vector has the wrong length");
    }

    /// Fill `all_values` (length `dof_count()`) from `free_values` (length
    /// `free_dof_count()`), prescribed entries receiving their prescribed values:
    /// use it for displacements.
    ///
    /// # Panics
    /// If a length is wrong.
    pub fn scatter(&self, free_values: &[f64], all_values: &mut [f64]) {
        self.check_lengths(free_values.len(), all_values.len());
        let numbering = self.numbering();
        for (&g, &v) in numbering.global_of_free.iter().zip(free_values) {
            all_values[g] = v;
        }
        for &(g, v) in &numbering.prescribed {
            all_values[g] = v;
        }
    }

    /// As [`DofMap::scatter`], prescribed entries receiving zero: use it for
    /// velocities, accelerations and forces.
    ///
    /// # Panics
    /// If a length is wrong.
    pub fn scatter_homogeneous(&self, free_values: &[f64], all_values: &mut [f64]) {
        self.check_lengths(free_values.len(), all_values.len());
        let numbering = self.numbering();
        for (&g, &v) in numbering.global_of_free.iter().zip(free_values) {
            all_values[g] = v;
        }
        for &(g, _) in &numbering.prescribed {
            all_values[g] = 0.0;
        }
    }

    /// Extract the free entries of `all_values` (length `dof_count()`) into
    /// `free_values` (length `free_dof_count()`).
    ///
    /// # Panics
    /// If a length is wrong.
    pub fn gather(&self, all_values: &[f64], free_values: &mut [f64]) {
        self.check_lengths(free_values.len(), all_values.len());
        for (f, &g) in free_values.iter_mut().zip(&self.numbering().global_of_free) {
            *f = all_values[g];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbering_round_trip() {
        let mut d = DofMap::new(&[3, 2]);
        assert_eq!(d.body_count(), 2);
        assert_eq!(d.body_dof_range(1), 6..10);
        assert_eq!(d.body_dof_range(2), 0..0);
        d.prescribe(0, 1, 0, 0.0).unwrap();
        d.prescribe(1, 1, 1, -2.0).unwrap();
        d.prescribe(1, 1, 1, 3.0).unwrap(); // replaces
        assert_eq!(d.free_dof_count(), 8);
        assert_eq!(d.prescribed().collect::<Vec<_>>(), vec![(2, 0.0), (9, 3.0)]);
        assert_eq!(d.prescribed_value(9), Some(3.0));
        for f in 0..d.free_dof_count() {
            assert_eq!(d.free_index(d.global_of_free(f)), Some(f));
        }
        assert_eq!(d.free_index(2), None);
        assert_eq!(d.free_index(100), None);
        let free: Vec<f64> = (0..8).map(f64::from).collect();
        let mut all = vec![f64::NAN; 10];
        d.scatter_homogeneous(&free, &mut all);
        assert_eq!(all[2], 0.0);
        d.scatter(&free, &mut all);
        assert_eq!(all, vec![0.0, 1.0, 0.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 3.0]);
        let mut back = vec![0.0; 8];
        d.gather(&all, &mut back);
        assert_eq!(back, free);
    }

    #[test]
    fn invalid_prescriptions() {
        let mut d = DofMap::new(&[3]);
        assert_eq!(
            d.prescribe(1, 0, 0, 0.0),
            Err(AssemblyError::UnknownBody {
                body: 1,
                body_count: 1
            })
        );
        assert_eq!(
            d.prescribe(0, 3, 0, 0.0),
            Err(AssemblyError::UnknownNode {
                body: 0,
                node: 3,
                node_count: 3
            })
        );
        assert_eq!(
            d.prescribe(0, 0, 2, 0.0),
            Err(AssemblyError::BadComponent { component: 2 })
        );
        assert!(matches!(
            d.prescribe(0, 0, 0, f64::NAN),
            Err(AssemblyError::NonFinite { .. })
        ));
        assert_eq!(d.free_dof_count(), 6);
    }
}
