//! MSA with a dense faer LU (partial pivoting) of the aggregated system.

use crate::method::{Method, MsaSolver};
use faer::dyn_stack::MemStack;
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::{Mat, Par};
use nalgebra::Matrix6;

use super::assembly::{Sink, assemble, balancing_wrench_unit, node_count};
use crate::error::{Error, Result};
use crate::numeric::interop::to_matrix6;
use crate::numeric::memory;
use crate::structure::leg::PosedLeg;

/// [`DENSE_LIMIT`] as a literal, so that [`TOO_LARGE`] can `concat!` it.
macro_rules! dense_limit {
    () => {
        8000
    };
}

/// Largest system the dense path accepts (8000² doubles ≈ 0.5 GB), so that a huge
/// `elements_per_link` gives an error at once instead of asking for the memory (below it, an
/// allocation that fails is an [`Error::OutOfMemory`]).
const DENSE_LIMIT: usize = dense_limit!();

/// The reason of a system beyond [`DENSE_LIMIT`].
const TOO_LARGE: &str = concat!(
    "makes the dense MSA system larger than ",
    dense_limit!(),
    " unknowns; use the sparse or chain solver"
);

struct DenseSink<'a>(&'a mut Mat<f64>);

impl Sink for DenseSink<'_> {
    fn add(&mut self, row: usize, col: usize, value: f64) {
        self.0[(row, col)] += value;
    }
}

/// `K = D − C A⁻¹ B` of one leg by a dense LU of `A` (sequential: parallelism belongs to the
/// batch over poses).
///
/// `equilibrated` balances `A` first ([`equilibrate`]): more robust for extreme stiffness
/// ratios, but it doubles the cost of a pose, so the caller retries with it only when the
/// plain solve fails its check.
pub(crate) fn leg_stiffness(leg: &PosedLeg, equilibrated: bool) -> Result<Matrix6<f64>> {
    let n = 12 * node_count(leg);
    let m = n - 6;
    if m > DENSE_LIMIT {
        return Err(Error::InvalidParameter {
            name: "elements_per_link",
            value: m as f64,
            reason: TOO_LARGE,
        });
    }
    // Every buffer that grows with the system is allocated fallibly (`memory`): a failure is
    // an `Error::OutOfMemory`, not an abort (or a panic of `Mat::zeros`).
    let mut full = memory::zeros(n, n, purpose("the dense aggregated system of a leg"))?;
    assemble(leg, &mut DenseSink(&mut full), balancing_wrench_unit(leg));
    if equilibrated {
        equilibrate(&mut full, m)?;
    }
    let a0 = full.as_ref().submatrix(0, 0, m, m);
    let b = full.as_ref().submatrix(0, m, m, 6);
    let mut a = memory::copy(a0, purpose("the copy of block A that the LU factors"))?;
    let mut x = memory::copy(b, purpose("the right-hand sides B"))?;
    let permutation = purpose("the row permutations of the LU");
    let (mut fwd, mut bwd) = (
        memory::filled(m, 0usize, permutation)?,
        memory::filled(m, 0usize, permutation)?,
    );
    let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default())
        .or(solve::solve_in_place_scratch::<usize, f64>(m, 6, Par::Seq));
    let mut buf = memory::buffer(req, purpose("the scratch of the LU"))?;
    memory::reserve_matmul_workspace(purpose("the workspace of the matrix-product kernels"))?;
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
            method: Some(crate::method::Method::Msa(crate::method::MsaSolver::Dense)),
            detail: "zero pivot in the LU of A",
        });
    }
    solve::solve_in_place(a.as_ref(), a.as_ref(), perm, x.as_mut(), Par::Seq, stack);
    // The non-zeros of A, gathered once: the residual walks them once per column of B, and
    // A is sparse (same entries in the same order as the filtered walk of A: same bits).
    // Counted first, so that the list is allocated once, fallibly.
    let column = |col: usize| &full.col_as_slice(col)[..m];
    let nonzeros = (0..m)
        .map(|col| column(col).iter().filter(|v| **v != 0.0).count())
        .sum();
    let mut entries: Vec<(usize, usize, f64)> =
        memory::with_capacity(nonzeros, purpose("the non-zeros of A for the refinement"))?;
    entries.extend(
        (0..m)
            .flat_map(|col| {
                column(col)
                    .iter()
                    .enumerate()
                    .map(move |(row, v)| (row, col, *v))
            })
            .filter(|e| e.2 != 0.0),
    );
    let mut r = super::refine::residual(entries.iter().copied(), x.as_ref(), b, METHOD)?;
    solve::solve_in_place(a.as_ref(), a.as_ref(), perm, r.as_mut(), Par::Seq, stack);
    x += &r;
    let c = full.as_ref().submatrix(m, 0, 6, m);
    let d = full.as_ref().submatrix(m, m, 6, 6);
    let k = d - c * &x;
    super::finite_or_singular(to_matrix6(k.as_ref()), METHOD)
}

/// The method this solver runs as.
const METHOD: Method = Method::Msa(MsaSolver::Dense);

/// An allocation of this solver for `what`.
fn purpose(what: &'static str) -> memory::Purpose {
    memory::Purpose {
        method: METHOD,
        what,
    }
}

/// Ruiz equilibration of the block `A` (leading `m×m`) of the full system, in place: rows
/// `0..m` (of `A` and `B`) and columns `0..m` (of `A` and `C`) are scaled by powers of two
/// until every row and column of `A` has its largest entry within a factor 2 of 1. Exact in
/// binary arithmetic, and `K = D − (C S)(R A S)⁻¹(R B)` is unchanged; the LU then pivots on a
/// balanced matrix (without it, `E = 7e20`, `k_a = 1e16` gave a zero pivot; with it the
/// result is within 6e-14 of the chain path).
fn equilibrate(full: &mut Mat<f64>, m: usize) -> Result<()> {
    let n = full.nrows();
    let scales = purpose("the scales of the equilibration");
    let (mut row, mut col) = (
        memory::filled(m, 0.0f64, scales)?,
        memory::filled(m, 0.0f64, scales)?,
    );
    for _ in 0..EQUILIBRATION_PASSES {
        row.fill(0.0);
        for (j, c) in col.iter_mut().enumerate() {
            let column = &full.col_as_slice(j)[..m];
            *c = column.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (r, v) in row.iter_mut().zip(column) {
                *r = r.max(v.abs());
            }
        }
        row.iter_mut()
            .for_each(|v| *v = inverse_sqrt_power_of_two(*v));
        col.iter_mut()
            .for_each(|v| *v = inverse_sqrt_power_of_two(*v));
        if row.iter().chain(&col).all(|s| *s == 1.0) {
            break;
        }
        for j in 0..n {
            let c = col.get(j).copied().unwrap_or(1.0);
            let column = full.col_as_slice_mut(j);
            for (v, r) in column[..m].iter_mut().zip(&row) {
                *v *= r * c;
            }
            for v in &mut column[m..] {
                *v *= c;
            }
        }
    }
    Ok(())
}

/// Ruiz passes: each halves the logarithmic spread of the row and column norms; a few
/// suffice to balance the mix of unit, stiffness and wrench-unit entries.
const EQUILIBRATION_PASSES: usize = 4;

/// The power of two nearest to `1/√v` (1 for zero or non-finite `v`).
fn inverse_sqrt_power_of_two(v: f64) -> f64 {
    if v > 0.0 && v.is_finite() {
        (-(v.log2() / 2.0).round()).exp2()
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_size_message_names_the_limit() {
        assert!(
            TOO_LARGE.contains(&format!(" {DENSE_LIMIT} ")),
            "{TOO_LARGE}"
        );
    }
}
