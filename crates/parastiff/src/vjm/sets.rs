//! The condensation of several leg sets at once (the poses of a block of batch rows), so that
//! the lanes of [`condense_each`] are filled across poses: the Tripteron has three legs, and
//! one pose alone leaves a fourth lane idle.

use nalgebra::Matrix6;

use super::condense::{BeamPieces, condense_each};
use super::sink::{LegSink, add_lane};
use crate::error::{Error, Result};
use crate::leg::PosedLeg;

/// Each set's `K = Σ K_c` (6×6) into `out[j]` (sets that are `None` are left as they are),
/// the same bits and the same error as [`super::condense_legs`] of the set alone.
///
/// A set's legs are used up to its first leg failing `precheck`; that leg's error is the set's
/// unless an earlier leg fails to condense (whose error, through `rename`, is the set's: the
/// first failing leg in leg order). The legs are condensed leg-major (leg 0 of every set, then
/// leg 1, …), so that legs sharing the lanes have the same structure; each set's sum is still
/// taken in its leg order, which is what makes the bits equal.
pub(crate) fn condense_sets(
    sets: &[Option<&[PosedLeg]>],
    rule: impl BeamPieces,
    precheck: impl Fn(&PosedLeg) -> Result<()>,
    rename: impl Fn(Error) -> Error,
    out: &mut [Result<Matrix6<f64>>],
) {
    // Usable legs of each set and the precheck's error that ends them.
    let mut usable = Vec::with_capacity(sets.len());
    for set in sets {
        let legs = set.unwrap_or(&[]);
        let first_refused = legs
            .iter()
            .enumerate()
            .find_map(|(i, leg)| precheck(leg).err().map(|e| (i, e)));
        let (cut, error) = match first_refused {
            Some((i, e)) => (i, Some(e)),
            None => (legs.len(), None),
        };
        usable.push((&legs[..cut], error));
    }
    let depth = usable.iter().map(|(legs, _)| legs.len()).max().unwrap_or(0);
    let mut legs: Vec<&PosedLeg> = Vec::with_capacity(depth * sets.len());
    let mut owner = Vec::with_capacity(depth * sets.len());
    for l in 0..depth {
        for (j, (set, _)) in usable.iter().enumerate() {
            if let Some(leg) = set.get(l) {
                legs.push(leg);
                owner.push(j);
            }
        }
    }
    for (set, k) in sets.iter().zip(out.iter_mut()) {
        if set.is_some() {
            *k = Ok(Matrix6::zeros());
        }
    }
    condense_each(
        &legs,
        rule,
        &mut Sums {
            owner: &owner,
            out,
            rename,
        },
    );
    for (k, (_, cut)) in out.iter_mut().zip(usable) {
        if let (Ok(_), Some(e)) = (&k, cut) {
            *k = Err(e);
        }
    }
}

/// Each leg's `K_c` added to its set's sum (`out[owner[i]]`), in leg order, or the set's
/// first error (renamed).
struct Sums<'a, F> {
    owner: &'a [usize],
    out: &'a mut [Result<Matrix6<f64>>],
    rename: F,
}

impl<F: Fn(Error) -> Error> LegSink for Sums<'_, F> {
    fn leg(&mut self, i: usize, k: Result<Matrix6<f64>>) {
        let sum = &mut self.out[self.owner[i]];
        if let Ok(s) = sum {
            match k {
                Ok(k) => *s += k,
                Err(e) => *sum = Err((self.rename)(e)),
            }
        }
    }

    fn lanes(&mut self, first: usize, count: usize, k: &[[f64; 4]; 36]) {
        for j in 0..count {
            if let Ok(s) = &mut self.out[self.owner[first + j]] {
                add_lane(s, k, j);
            }
        }
    }
}
