//! The check that a static solution turns no element inside out
//! (`docs/theory.md`, "Limits of the small-strain theory").

use super::Simulation;
use crate::problem::statics::{StaticError, StaticSolver};

impl Simulation {
    /// Refuse the increment `solver` has just solved (under the loads at
    /// `time`) if its displacement turns an element inside out; the solver
    /// then goes on as if it had not been tried. The degrees of freedom
    /// the solve does not move (prescribed, or driven by a motion) are
    /// where the simulation holds them.
    pub(in crate::problem) fn check_static_deformation(
        &self,
        solver: &mut StaticSolver,
        time: f64,
    ) -> Result<(), StaticError> {
        // The free DOFs from the solution, the others where the
        // simulation holds them (without gathering: an increment of a
        // quasi-static run allocates nothing).
        let free_of_global = self.dof_map.free_of_global();
        let (free, held) = (&solver.increment.state, &self.displacement);
        let check = self.integrator.matrices().deformation();
        let at = |dof: usize| match free_of_global[dof] {
            usize::MAX => held[dof],
            index => free[index],
        };
        match check.first_inversion_by(at) {
            None => Ok(()),
            Some(inverted) => {
                solver.forget_increment(&self.contact);
                Err(StaticError::InvertedElement {
                    time,
                    body: inverted.body,
                    element: inverted.element,
                    kind: inverted.kind,
                    point: inverted.point,
                    determinant: inverted.determinant,
                    centroid: inverted.centroid,
                    inverted_elements: inverted.inverted_elements,
                })
            }
        }
    }
}
