//! MSA with a dense faer LU (partial pivoting) of the aggregated system.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use nalgebra::Matrix6;

use super::assembly::{Sink, assemble, balancing_wrench_unit, node_count};
use crate::error::{Error, Result};
use crate::interop::to_matrix6;
use crate::leg::PosedLeg;

/// Largest system the dense path accepts (8000² doubles ≈ 0.5 GB), so that a huge
/// `elements_per_link` gives an error instead of an aborted allocation.
const DENSE_LIMIT: usize = 8000;

struct DenseSink<'a>(&'a mut Mat<f64>);

impl Sink for DenseSink<'_> {
    fn add(&mut self, row: usize, col: usize, value: f64) {
        self.0[(row, col)] += value;
    }
}

/// `K = D − C A⁻¹ B` of one leg by a dense LU of `A` (sequential: parallelism belongs to the
/// batch over poses).
pub(crate) fn leg_stiffness(leg: &PosedLeg) -> Result<Matrix6<f64>> {
    let n = 12 * node_count(leg);
    let m = n - 6;
    if m > DENSE_LIMIT {
        return Err(Error::InvalidParameter {
            name: "elements_per_link",
            value: m as f64,
            reason: "makes the dense MSA system larger than 8000 unknowns; use the sparse or chain solver",
        });
    }
    let mut full = Mat::<f64>::zeros(n, n);
    assemble(leg, &mut DenseSink(&mut full), balancing_wrench_unit(leg));
    let a0 = full.as_ref().submatrix(0, 0, m, m);
    let b = full.as_ref().submatrix(0, m, m, 6);
    let mut a = a0.to_owned();
    let mut x = b.to_owned();
    let (mut fwd, mut bwd) = (vec![0usize; m], vec![0usize; m]);
    let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default())
        .or(solve::solve_in_place_scratch::<usize, f64>(m, 6, Par::Seq));
    let mut buf = MemBuffer::new(req);
    let stack = MemStack::new(&mut buf);
    let (_, perm) = factor::lu_in_place(
        a.as_mut(),
        &mut fwd,
        &mut bwd,
        Par::Seq,
        stack,
        Default::default(),
    );
    if (0..m).any(|i| a[(i, i)] == 0.0 || !a[(i, i)].is_finite()) {
        return Err(Error::SingularSystem {
            method: "msa-dense",
            detail: "zero pivot in the LU of A",
        });
    }
    solve::solve_in_place(a.as_ref(), a.as_ref(), perm, x.as_mut(), Par::Seq, stack);
    let entries = (0..m)
        .flat_map(|col| (0..m).map(move |row| (row, col, a0[(row, col)])))
        .filter(|e| e.2 != 0.0);
    let mut r = super::refine::residual(entries, x.as_ref(), b);
    solve::solve_in_place(a.as_ref(), a.as_ref(), perm, r.as_mut(), Par::Seq, stack);
    x += r;
    let c = full.as_ref().submatrix(m, 0, 6, m);
    let d = full.as_ref().submatrix(m, m, 6, 6);
    let k = d - c * &x;
    super::finite_or_singular(to_matrix6(k.as_ref()), "msa-dense")
}
