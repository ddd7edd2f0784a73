//! The one place that turns the rows of a batch into posed legs of a mechanism.

use nalgebra::{Matrix6, UnitQuaternion, Vector6};

use super::{PoseRows, Wrenches};
use crate::error::Result;
use crate::evaluation::analysis::{self, stiffness_of_leg_sets, stiffness_of_legs};
use crate::mechanism::kinematics::Mechanism;
use crate::method::Method;
use crate::stiffness::verify::Solves;
use crate::structure::leg::PosedLeg;

/// A mechanism with the rows of one batch, its method (and, for a deflection, its wrenches):
/// row `i` posed, or its stiffness, or its twist.
///
/// The mechanism's [`default_orientation`](Mechanism::default_orientation) (what a bare point
/// stands for) is asked once per batch, not once per row: for a model it is a roll–pitch–yaw
/// conversion, and a mechanism may compute it however it likes.
pub(crate) struct Posing<'a, M: ?Sized, R: ?Sized> {
    mechanism: &'a M,
    rows: &'a R,
    orientation: UnitQuaternion<f64>,
    method: Method,
    /// The wrenches the twists of [`Posing::deflection_in_block`] are for (`None`: none).
    wrenches: Option<Wrenches<'a>>,
    /// What the method's `K` of this mechanism is accurate to, for the twists' bounds
    /// ([`analysis::resolution_of`]), taken once per batch.
    resolution: crate::stiffness::verify::held::Resolution,
}

impl<'a, M: Mechanism + ?Sized, R: PoseRows + ?Sized> Posing<'a, M, R> {
    /// `rows` of `mechanism` by `method`, its default orientation taken now.
    pub(crate) fn new(mechanism: &'a M, rows: &'a R, method: Method) -> Self {
        Posing {
            mechanism,
            rows,
            orientation: mechanism.default_orientation(),
            method,
            wrenches: None,
            resolution: analysis::resolution_of(mechanism, method),
        }
    }

    /// `rows` of `mechanism` by `method` under `wrenches` (for
    /// [`deflection_in_block`](Self::deflection_in_block)).
    pub(crate) fn loaded(
        mechanism: &'a M,
        rows: &'a R,
        method: Method,
        wrenches: Wrenches<'a>,
    ) -> Self {
        Posing {
            wrenches: Some(wrenches),
            ..Posing::new(mechanism, rows, method)
        }
    }

    /// The number of rows.
    pub(crate) fn rows(&self) -> usize {
        self.rows.rows()
    }

    /// Poses the legs of row `i` into `legs`.
    pub(crate) fn pose(&self, i: usize, legs: &mut Vec<PosedLeg>) -> Result<()> {
        let pose = self.rows.pose(i, &self.orientation);
        self.mechanism.pose_legs_into(&pose, legs)
    }

    /// Row `i`'s stiffness (verified, see [`stiffness_of_legs`]); `legs` is scratch.
    pub(crate) fn stiffness(&self, i: usize, legs: &mut Vec<PosedLeg>) -> Result<Matrix6<f64>> {
        self.pose(i, legs)?;
        stiffness_of_legs(legs, self.method)
    }
}

/// Rows posed together and their legs condensed together: a block of [`BLOCK_ROWS`] fills
/// the lanes of the condensation across poses (leg 0 of every row, then leg 1, …), where one
/// Tripteron pose leaves one of four lanes idle. Row `i`'s block starts at the multiple of
/// [`BLOCK_ROWS`] below it, so blocks never straddle the batch's chunks.
pub(crate) const BLOCK_ROWS: usize = 8;

// A block inside one chunk: otherwise two workers would evaluate its rows (the results would
// be the same, the work doubled).
const _: () = assert!(super::CHUNK_ROWS.is_multiple_of(BLOCK_ROWS));

/// The per-thread scratch of [`Posing::stiffness_in_block`]: the legs of one block of rows
/// and their stiffnesses (the same bits and errors as [`Posing::stiffness`] row by row), and
/// for [`Posing::deflection_in_block`] the twists its verification solved. Its buffers are
/// reused from block to block. The rows of a batch are asked in order, block by block (a
/// chunk's rows in order, a chunk a whole number of blocks), so a block is filled when its
/// first row is asked, by the posing asking: a block's results are never another posing's
/// (no record of who filled it is needed), and a row asked out of order refills its block.
#[derive(Debug, Default)]
pub(crate) struct Block {
    /// The first row of the block; `k` is empty until it is filled.
    start: usize,
    legs: Vec<Vec<PosedLeg>>,
    k: Vec<Result<Matrix6<f64>>>,
    twists: Vec<Option<crate::stiffness::verify::Solved>>,
}

impl<M: Mechanism + ?Sized, R: PoseRows + ?Sized> Posing<'_, M, R> {
    /// Row `i`'s stiffness, as [`stiffness`](Self::stiffness), from `block`: its whole
    /// block of rows is evaluated the first time one of them is asked.
    pub(crate) fn stiffness_in_block<'b>(
        &self,
        i: usize,
        block: &'b mut Block,
    ) -> Result<&'b Matrix6<f64>> {
        let start = self.filled(i, block);
        block.k[i - start].as_ref().map_err(Clone::clone)
    }

    /// Row `i`'s twist under its wrench: [`analysis::deflection`] of
    /// [`stiffness_in_block`](Self::stiffness_in_block), the same bits and errors, with the
    /// factor of the verification where it is the deflection's (so `K` is factorised once).
    /// A posing made by [`Posing::new`] has no wrench: every row whose `K` is found is then
    /// [`Error::InvalidParameter`](crate::Error::InvalidParameter) (a row whose `K` failed
    /// gives that error first).
    pub(crate) fn deflection_in_block(&self, i: usize, block: &mut Block) -> Result<Vector6<f64>> {
        let start = self.filled(i, block);
        let k = block.k[i - start].as_ref().map_err(Clone::clone)?;
        let wrench = Vector6::from(match self.wrenches {
            Some(Wrenches::One(w)) => w,
            Some(Wrenches::PerRow(ws)) => ws[i],
            None => return Err(no_wrench()),
        });
        let resolution = self.resolution;
        match &block.twists[i - start] {
            Some(t) => analysis::deflection_solved(t, k, &wrench, resolution),
            None => analysis::deflection_resolved(k, &wrench, resolution),
        }
    }

    /// The first row of row `i`'s block, `block` filled with it by this posing when `i` is
    /// that first row (or the block holds other rows). Inlined into every row's call, the filling not: the check is
    /// a few instructions, the call of a function as large as `fill` (its saved registers and
    /// frame) some forty.
    #[inline(always)]
    fn filled(&self, i: usize, block: &mut Block) -> usize {
        let start = i - i % BLOCK_ROWS;
        if i == start || block.start != start || block.k.is_empty() {
            self.fill(start, block);
        }
        start
    }

    /// Poses rows `start..start + BLOCK_ROWS` (or to the last row) and condenses their legs,
    /// and solves their twists under the posing's wrenches where the verification's factor
    /// allows.
    #[inline(never)]
    fn fill(&self, start: usize, block: &mut Block) {
        let rows = BLOCK_ROWS.min(self.rows() - start);
        block.start = start;
        block.legs.resize_with(rows, Vec::new);
        // A row's stiffness is overwritten where it lies (`Ok` with any matrix stands for a
        // posed row), rather than zeroed and moved in.
        block.k.resize_with(rows, || Ok(Matrix6::zeros()));
        for (j, (legs, k)) in block.legs.iter_mut().zip(block.k.iter_mut()).enumerate() {
            match self.pose(start + j, legs) {
                Ok(()) if k.is_err() => *k = Ok(Matrix6::zeros()),
                Ok(()) => {}
                Err(e) => *k = Err(e),
            }
        }
        let mut sets: [Option<&[PosedLeg]>; BLOCK_ROWS] = [None; BLOCK_ROWS];
        for ((set, legs), k) in sets.iter_mut().zip(&block.legs).zip(&block.k) {
            *set = k.is_ok().then_some(legs.as_slice());
        }
        block.twists.clear();
        block.twists.resize(rows, None);
        let one;
        let mut solves = match &self.wrenches {
            None => None,
            Some(Wrenches::One(w)) => {
                one = [*w];
                Some(Solves {
                    wrenches: &one,
                    twists: &mut block.twists,
                })
            }
            Some(Wrenches::PerRow(ws)) => Some(Solves {
                wrenches: &ws[start..start + rows],
                twists: &mut block.twists,
            }),
        };
        stiffness_of_leg_sets(&sets[..rows], self.method, &mut block.k, solves.as_mut());
    }
}

/// The error of a deflection asked of a posing without wrenches (a bug of the caller, inside
/// the crate).
fn no_wrench() -> crate::Error {
    crate::Error::Internal {
        detail: "a deflection was asked of a batch without wrenches",
    }
}

#[cfg(test)]
mod tests {
    //! A block reused by another posing (the batches give each one a block of its own; here
    //! one block serves several): its results must not leak into the new one's, which fills
    //! it again from the first row of the block it asks.
    use nalgebra::Vector6;

    use super::{BLOCK_ROWS, Block, Posing};
    use crate::Tripteron;
    use crate::evaluation::analysis::{self, Method};
    use crate::evaluation::batch::Wrenches;

    /// A whole block of regular poses (the verification solves twists only for whole groups
    /// of lanes).
    const POINTS: [[f64; 3]; BLOCK_ROWS] = [
        [0.5, 0.5, 0.5],
        [0.3, 0.7, 0.2],
        [0.9, 0.1, 0.9],
        [0.2, 0.4, 0.6],
        [0.6, 0.3, 0.4],
        [0.7, 0.8, 0.3],
        [0.1, 0.5, 0.8],
        [0.4, 0.2, 0.7],
    ];

    /// The same rows under another wrench: the first posing's solved twists (the same first
    /// row) must not be taken for the second's; each row is `K⁻¹ w` of its own wrench.
    #[test]
    fn a_block_keeps_no_twist_of_another_wrench() {
        let robot = Tripteron::default();
        let (a, b) = (
            [1000.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, -500.0, 20.0, 1.0, 0.0, 3.0],
        );
        let mut block = Block::default();
        let first = Posing::loaded(&robot, &POINTS, Method::Vjm, Wrenches::One(a));
        let ta = first.deflection_in_block(1, &mut block).unwrap();
        let second = Posing::loaded(&robot, &POINTS, Method::Vjm, Wrenches::One(b));
        for (i, &point) in POINTS.iter().enumerate() {
            let k = analysis::stiffness(&robot, point, Method::Vjm).unwrap();
            let want = analysis::deflection(&k, &Vector6::from(b)).unwrap();
            assert_eq!(second.deflection_in_block(i, &mut block).unwrap(), want);
        }
        assert_ne!(ta, second.deflection_in_block(1, &mut block).unwrap());
    }

    /// The same rows by another method: the block's stiffnesses must be the new method's.
    #[test]
    fn a_block_keeps_no_stiffness_of_another_method() {
        let robot = Tripteron::default();
        let mut block = Block::default();
        let vjm = Posing::new(&robot, &POINTS, Method::Vjm);
        let k_vjm = *vjm.stiffness_in_block(0, &mut block).unwrap();
        // Finite differences: not the analytic VJM's bits (MSA of one element per link is).
        let fd = Method::VjmFiniteDifference;
        let posing = Posing::new(&robot, &POINTS, fd);
        for (i, &point) in POINTS.iter().enumerate() {
            let want = analysis::stiffness(&robot, point, fd).unwrap();
            assert_eq!(*posing.stiffness_in_block(i, &mut block).unwrap(), want);
        }
        assert_ne!(k_vjm, *posing.stiffness_in_block(0, &mut block).unwrap());
    }

    /// Other rows of the same length: the block must pose the new rows.
    #[test]
    fn a_block_keeps_no_stiffness_of_other_rows() {
        let robot = Tripteron::default();
        let mut block = Block::default();
        let other = POINTS.map(|[x, y, z]| [y, z, x]);
        let first = Posing::new(&robot, &other, Method::Vjm);
        first.stiffness_in_block(0, &mut block).unwrap();
        let posing = Posing::new(&robot, &POINTS, Method::Vjm);
        for (i, &point) in POINTS.iter().enumerate() {
            let want = analysis::stiffness(&robot, point, Method::Vjm).unwrap();
            assert_eq!(*posing.stiffness_in_block(i, &mut block).unwrap(), want);
        }
    }
}
