//! The contact LCP of a step (eq. 61) restricted to the pairs that can
//! close (the pair filter, [`KimKwak::with_pair_filter`](super::KimKwak::with_pair_filter)), extended and
//! solved again while an excluded pair would penetrate, so that the result
//! is a solution of the LCP over all pairs.

use faer::{ColRef, Mat};

use crate::contact::{ContactSolution, FrictionalContactLcp, PairStatus};
use crate::lcp::{Lcp, LcpError, LcpSolution, LcpSolver};

use super::context::StepContext;
use super::error::Failure;
use super::{IntegratorError, StepOutcome};

/// Which of a step's two LCPs is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Solve {
    /// The LCP of the free motion (step 1).
    First,
    /// The LCP after the impulses (step 3): it starts from the first one's
    /// pairs and solution.
    Second,
}

/// The pairs of the LCP being solved, the LCP restricted to them, and its
/// solution.
#[derive(Clone, Debug)]
pub(crate) struct ActiveSet {
    /// The pairs of the LCP being solved, ascending, and a mask of them.
    active: Vec<usize>,
    in_active: Vec<bool>,
    /// Pairs closed at the end of the previous step.
    was_closed: Vec<bool>,
    /// The LCP data restricted to the active pairs.
    active_q: Mat<f64>,
    /// `r = (Rn, Rt)` of the active pairs.
    active_r: Vec<f64>,
    active_mu: Vec<f64>,
    active_solution: ContactSolution,
    lcp: Option<FrictionalContactLcp>,
    /// Whether `lcp`'s matrix is that of the current rows and of
    /// `assembled`, the pairs it was assembled for.
    lcp_matrix_current: bool,
    assembled: Vec<usize>,
    solution: LcpSolution,
    /// The first LCP's solution for all pairs.
    first: ContactSolution,
}

impl ActiveSet {
    /// Storage for `nc` pairs (all of them active), so that steps never
    /// allocate; `q` is the operator `Q` of the pairs.
    pub(crate) fn new(nc: usize, q: &Mat<f64>) -> Result<ActiveSet, IntegratorError> {
        let mut set = ActiveSet {
            active: Vec::with_capacity(nc),
            in_active: vec![false; nc],
            was_closed: vec![false; nc],
            active_q: Mat::zeros(2 * nc, 2 * nc),
            active_r: Vec::with_capacity(2 * nc),
            active_mu: Vec::with_capacity(nc),
            active_solution: ContactSolution::default(),
            lcp: None,
            lcp_matrix_current: false,
            assembled: Vec::with_capacity(nc),
            solution: LcpSolution::new(),
            first: ContactSolution::default(),
        };
        set.reserve(nc, q)?;
        Ok(set)
    }

    fn reserve(&mut self, nc: usize, q: &Mat<f64>) -> Result<(), IntegratorError> {
        if nc == 0 {
            return Ok(());
        }
        let zeros = vec![0.0; 2 * nc];
        let lcp = FrictionalContactLcp::new(
            q.as_ref().submatrix(0, 0, 2 * nc, 2 * nc),
            ColRef::from_slice(&zeros),
            &zeros[..nc],
        )
        .map_err(|source| IntegratorError::ContactLcp {
            lcp: "contact LCP",
            operator: "Q",
            source,
        })?;
        self.lcp = Some(lcp);
        self.lcp_matrix_current = false;
        self.solution.reserve(3 * nc);
        for v in [
            &mut self.active_solution.normal_force,
            &mut self.active_solution.tangential_force,
            &mut self.active_solution.gap,
            &mut self.active_solution.slip,
            &mut self.first.normal_force,
            &mut self.first.tangential_force,
            &mut self.first.gap,
            &mut self.first.slip,
        ] {
            v.reserve(nc);
        }
        self.active_solution.status.reserve(nc);
        self.first.status.reserve(nc);
        Ok(())
    }

    /// `Q` changed: the LCP's matrix is assembled afresh at the next solve.
    pub(crate) fn matrix_changed(&mut self) {
        self.lcp_matrix_current = false;
    }

    /// The first LCP's solution (after [`Solve::First`]).
    pub(crate) fn first(&self) -> &ContactSolution {
        &self.first
    }

    /// The last LCP solved, if any.
    pub(crate) fn last_lcp(&self) -> Option<&Lcp> {
        self.lcp.as_ref().map(|l| l.lcp())
    }

    /// Whether a pair that was open at the end of the previous step is
    /// closed in `status` (an impact).
    pub(crate) fn any_closing(&self, status: &[PairStatus]) -> bool {
        status
            .iter()
            .zip(&self.was_closed)
            .any(|(status, &closed)| *status != PairStatus::Open && !closed)
    }

    /// At the end of a step: the pairs closed by its final solution.
    pub(crate) fn record_closed(&mut self, status: &[PairStatus]) {
        for (closed, status) in self.was_closed.iter_mut().zip(status) {
            *closed = *status != PairStatus::Open;
        }
    }

    /// Solve the first LCP of a step (the free motion's `rn`, `rt`) and
    /// write the result for all pairs into [`first`](Self::first). With the
    /// pair filter, the LCP is solved for the pairs that can close and
    /// extended (and checked) as described at [`KimKwak::with_pair_filter`](super::KimKwak::with_pair_filter).
    pub(crate) fn solve_first(
        &mut self,
        ctx: &StepContext<'_>,
        rhs: [&[f64]; 2],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), Failure> {
        let mut first = std::mem::take(&mut self.first);
        let solved = self.solve_into(Solve::First, ctx, rhs, solver, outcome, &mut first);
        self.first = first;
        solved
    }

    /// Solve the second LCP of a step (after the impulses), starting from
    /// the first one's pairs and solution, into `out`.
    pub(crate) fn solve_second(
        &mut self,
        ctx: &StepContext<'_>,
        rhs: [&[f64]; 2],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
        out: &mut ContactSolution,
    ) -> Result<(), Failure> {
        self.solve_into(Solve::Second, ctx, rhs, solver, outcome, out)
    }

    /// Solve the LCP for `rhs = [Rn, Rt]` and write the result for all
    /// pairs into `out`.
    fn solve_into(
        &mut self,
        which: Solve,
        ctx: &StepContext<'_>,
        rhs: [&[f64]; 2],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
        out: &mut ContactSolution,
    ) -> Result<(), Failure> {
        let (contact, q, params) = (ctx.contact, &ctx.pairs.q, ctx.params);
        let [rn, rt] = rhs;
        let nc = contact.len();
        if which == Solve::First {
            // The pairs that can close; within a contact episode the set only
            // grows (it keeps the previous step's pairs), so that the LCP's
            // matrix, and what the solver derived from it, stays the same
            // while pairs open and close at its edge.
            // A pair that is not active (a slave node with no master
            // point) is not in contact and never enters the LCP.
            let pair_filter = params.pair_filter();
            let can_close = |j: usize| contact.is_active(j) && (rn[j] <= 0.0 || self.was_closed[j]);
            let any = (0..nc).any(can_close);
            for j in 0..nc {
                let keep = pair_filter && any && self.in_active[j];
                self.in_active[j] = contact.is_active(j) && (!pair_filter || can_close(j) || keep);
            }
            self.active.clear();
            self.active.extend((0..nc).filter(|&j| self.in_active[j]));
        }
        out.normal_force.resize(nc, 0.0);
        out.tangential_force.resize(nc, 0.0);
        out.gap.resize(nc, 0.0);
        out.slip.resize(nc, 0.0);
        out.status.resize(nc, PairStatus::Open);
        loop {
            self.in_active.iter_mut().for_each(|a| *a = false);
            for &j in &self.active {
                self.in_active[j] = true;
            }
            if self.active.is_empty() {
                // No pair can close: nothing to solve.
                for j in 0..nc {
                    out.normal_force[j] = 0.0;
                    out.tangential_force[j] = 0.0;
                    out.gap[j] = rn[j];
                    out.slip[j] = rt[j];
                    out.status[j] = PairStatus::Open;
                }
                return Ok(());
            }
            self.solve_active(which, ctx, rhs, solver, outcome)?;
            let lcp = self.lcp.as_ref().expect("solved above");
            lcp.contact_solution(&self.solution, &mut self.active_solution);
            let reduced = &self.active_solution;
            for (k, &j) in self.active.iter().enumerate() {
                out.normal_force[j] = reduced.normal_force[k];
                out.tangential_force[j] = reduced.tangential_force[k];
                out.gap[j] = reduced.gap[k];
                out.slip[j] = reduced.slip[k];
                out.status[j] = reduced.status[k];
            }
            if self.active.len() == nc {
                return Ok(());
            }
            // The excluded pairs under the forces of the active ones.
            let tolerance = 1e-12 * lcp.length_scale();
            let mut violated = false;
            for j in 0..nc {
                if self.in_active[j] {
                    continue;
                }
                let (mut gap, mut slip) = (rn[j], rt[j]);
                for &i in &self.active {
                    let (pn, pt) = (out.normal_force[i], out.tangential_force[i]);
                    gap += q[(j, i)] * pn + q[(j, nc + i)] * pt;
                    slip += q[(nc + j, i)] * pn + q[(nc + j, nc + i)] * pt;
                }
                out.normal_force[j] = 0.0;
                out.tangential_force[j] = 0.0;
                out.gap[j] = gap;
                out.slip[j] = slip;
                out.status[j] = PairStatus::Open;
                if gap < -tolerance && contact.is_active(j) {
                    violated = true;
                    self.in_active[j] = true;
                }
            }
            if !violated {
                return Ok(());
            }
            // Solve again with the pairs that would penetrate.
            self.active.clear();
            self.active.extend((0..nc).filter(|&j| self.in_active[j]));
        }
    }

    /// Assemble (or update the right-hand side of) the LCP of the active
    /// pairs and solve it.
    fn solve_active(
        &mut self,
        which: Solve,
        ctx: &StepContext<'_>,
        rhs: [&[f64]; 2],
        solver: &mut dyn LcpSolver,
        outcome: &mut StepOutcome,
    ) -> Result<(), Failure> {
        let (contact, q, params) = (ctx.contact, &ctx.pairs.q, ctx.params);
        let [rn, rt] = rhs;
        let na = self.active.len();
        self.active_r.clear();
        self.active_r.extend(self.active.iter().map(|&j| rn[j]));
        self.active_r.extend(self.active.iter().map(|&j| rt[j]));
        let active_r = ColRef::from_slice(&self.active_r);
        let invalid = |source: LcpError| Failure::InvalidLcp { source };
        if self.lcp_matrix_current && self.assembled == self.active {
            self.lcp
                .as_mut()
                .expect("assembled before")
                .set_rhs(active_r)
                .map_err(invalid)?;
        } else {
            gather_pairs(
                q,
                contact.friction(),
                &self.active,
                &mut self.active_q,
                &mut self.active_mu,
            );
            let active_q = self.active_q.as_ref().submatrix(0, 0, 2 * na, 2 * na);
            // The same pairs with new rows (surface contact: the rows move
            // with the sliding at every step): a continuation of the LCP
            // solved last, which Lemke refines from the factor it kept.
            let continued = self.assembled == self.active;
            match self.lcp.as_mut() {
                Some(lcp) if continued => lcp
                    .reassemble(active_q, active_r, &self.active_mu)
                    .map_err(invalid)?,
                Some(lcp) => lcp
                    .assemble(active_q, active_r, &self.active_mu)
                    .map_err(invalid)?,
                None => {
                    self.lcp = Some(
                        FrictionalContactLcp::new(active_q, active_r, &self.active_mu)
                            .map_err(invalid)?,
                    )
                }
            }
            self.assembled.clone_from(&self.active);
            self.lcp_matrix_current = true;
        }
        let lcp = self.lcp.as_ref().expect("assembled above");
        let warm = which == Solve::Second || params.warm_start();
        solver
            .solve_into(lcp.lcp(), &mut self.solution, warm)
            .map_err(|source| Failure::Lcp {
                source,
                lcp: Box::new(lcp.lcp().clone()),
            })?;
        check_solution(solver.name(), lcp.lcp().dim(), &self.solution)?;
        outcome.lcp_solves += 1;
        outcome.lcp_dimension = lcp.lcp().dim();
        outcome.lcp_pivots += self.solution.pivots();
        outcome.factorizations += self.solution.factorizations();
        outcome.lcp_iterations += self.solution.iterations();
        outcome.lcp_residual = outcome.lcp_residual.max(lcp.residual(&self.solution));
        Ok(())
    }
}

/// A solver's `Ok` is a promise that `solution` solves the LCP of
/// dimension `dim`; a solver from outside the crate may break it, and the
/// step reads the solution by index and into the state, so its dimension
/// and finiteness are checked (`3 nc` values each for `z` and `w`).
/// The blocks of the pairs `pairs` of a `2 nc x 2 nc` operator (`Q` or
/// `W`, normal rows then tangent rows) into the leading `2 p x 2 p` of
/// `out`, with their friction coefficients into `mu`. Only the upper
/// blocks are written: the frictional LCP reads `Qtn = Qnt^T` from `Qnt`.
pub(crate) fn gather_pairs(
    full: &Mat<f64>,
    friction: &[f64],
    pairs: &[usize],
    out: &mut Mat<f64>,
    mu: &mut Vec<f64>,
) {
    let (nc, p) = (friction.len(), pairs.len());
    mu.clear();
    for (k, &j) in pairs.iter().enumerate() {
        mu.push(friction[j]);
        for (l, &i) in pairs.iter().enumerate() {
            out[(k, l)] = full[(j, i)];
            out[(k, p + l)] = full[(j, nc + i)];
            out[(p + k, p + l)] = full[(nc + j, nc + i)];
        }
    }
}

pub(crate) fn check_solution(
    solver: &'static str,
    dim: usize,
    solution: &LcpSolution,
) -> Result<(), Failure> {
    let invalid = |problem: String| Failure::InvalidSolution {
        solver,
        problem,
        expected: dim,
    };
    if solution.z().len() != dim || solution.w().len() != dim {
        return Err(invalid(format!(
            "with {} values of z and {} of w",
            solution.z().len(),
            solution.w().len()
        )));
    }
    for (name, values) in [("z", solution.z()), ("w", solution.w())] {
        if let Some(i) = values.iter().position(|x| !x.is_finite()) {
            return Err(invalid(format!(
                "with a value that is not finite ({name}[{i}] = {})",
                values[i]
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solution of the right dimension with a value that is not finite
    /// is refused (a solver of the crate cannot return one, so this is
    /// tested here, with the solution built by hand).
    #[test]
    fn a_non_finite_solution_is_refused() {
        let mut solution = LcpSolution::new();
        solution.resize(3);
        assert!(check_solution("test", 3, &solution).is_ok());
        solution.w[2] = f64::NAN;
        let Err(Failure::InvalidSolution { problem, .. }) = check_solution("test", 3, &solution)
        else {
            panic!("a NaN in w is refused")
        };
        assert!(problem.contains("w[2] = NaN"), "{problem}");
        assert!(check_solution("test", 6, &LcpSolution::new()).is_err());
    }
}
