//! The condensation of several leg sets at once (the poses of a block of batch rows), so that
//! the lanes of [`condense_each`] are filled across poses: the Tripteron has three legs, and
//! one pose alone leaves a fourth lane idle.

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use nalgebra::Matrix6;

use super::condense::{BeamPieces, condense_each};
use super::sink::LegSink;
use crate::error::{Error, Result};
use crate::structure::leg::PosedLeg;

/// Sets condensed together, one per lane of the sums ([`LaneSums`]); more are taken this many
/// at a time, so that the bookkeeping below has fixed sizes and lives on the stack. Four sets
/// of three legs (Tripteron) or six (hexapod) fill the kernel's lanes exactly.
const SETS: usize = 4;

/// Legs listed on the stack (four hexapods); more are listed on the heap.
const STACK_LEGS: usize = 24;

/// The sums of the [`SETS`] sets in lanes, as the kernel hands them over
/// ([`LegSink::lanes`]): entry `(r, c)` of set `l` is `sums[6r + c][l]`. A group of four
/// legs of the four sets (the common case, listed leg-major) is then added with four entries
/// per operation, where summing each leg into its own matrix took one. (1152 bytes: zeroing
/// more at once costs a `rep stosb` of one instruction per byte.)
type LaneSums = [[f64; 4]; 36];

/// Each set's `K = Σ K_c` (6×6) into `out[j]` (sets that are `None` are left as they are),
/// the same bits and the same error as [`super::condense_legs`] of the set alone.
///
/// A set's legs are used up to its first leg failing `precheck`; that leg's error is the set's
/// unless an earlier leg fails to condense (whose error, through `rename`, is the set's: the
/// first failing leg in leg order). The legs are condensed leg-major (leg 0 of every set, then
/// leg 1, …), so that legs sharing the lanes have the same structure; each set's sum is still
/// taken in its leg order, from `0`, which is what makes the bits equal.
pub(crate) fn condense_sets(
    sets: &[Option<&[PosedLeg]>],
    rule: impl BeamPieces,
    precheck: impl Fn(&PosedLeg) -> Result<()>,
    rename: impl Fn(Error) -> Error,
    out: &mut [Result<Matrix6<f64>>],
) {
    for (sets, out) in sets.chunks(SETS).zip(out.chunks_mut(SETS)) {
        condense_few(sets, rule, &precheck, &rename, out);
    }
}

/// [`condense_sets`] of at most [`SETS`] sets.
fn condense_few(
    sets: &[Option<&[PosedLeg]>],
    rule: impl BeamPieces,
    precheck: impl Fn(&PosedLeg) -> Result<()>,
    rename: impl Fn(Error) -> Error,
    out: &mut [Result<Matrix6<f64>>],
) {
    // Usable legs of each set and the precheck's error that ends them.
    let mut usable: [&[PosedLeg]; SETS] = [&[]; SETS];
    let mut cut: [Option<Error>; SETS] = [const { None }; SETS];
    let (mut total, mut depth) = (0, 0);
    for (j, set) in sets.iter().enumerate() {
        let legs = set.unwrap_or(&[]);
        let mut end = legs.len();
        for (i, leg) in legs.iter().enumerate() {
            if let Err(e) = precheck(leg) {
                (end, cut[j]) = (i, Some(e));
                break;
            }
        }
        usable[j] = &legs[..end];
        total += end;
        depth = usize::max(depth, end);
    }
    // The legs listed leg-major, with the set of each (the sink is made first, so that its
    // sums are zeroed where they lie rather than moved in).
    let (mut stack_legs, mut stack_owner);
    let (mut heap_legs, mut heap_owner): (Vec<&PosedLeg>, Vec<u8>);
    let mut sink = Sums {
        owner: &[],
        sums: [[0.0; 4]; 36],
        failed: [const { None }; SETS],
        rename,
    };
    let legs: &[&PosedLeg] = match usable.iter().find_map(|l| l.first()) {
        None => &[],
        Some(fill) if total <= STACK_LEGS => {
            (stack_legs, stack_owner) = ([fill; STACK_LEGS], [0u8; STACK_LEGS]);
            list(&usable, depth, &mut stack_legs, &mut stack_owner);
            sink.owner = &stack_owner[..total];
            &stack_legs[..total]
        }
        Some(fill) => {
            (heap_legs, heap_owner) = (vec![fill; total], vec![0u8; total]);
            list(&usable, depth, &mut heap_legs, &mut heap_owner);
            sink.owner = &heap_owner;
            &heap_legs
        }
    };
    if !legs.is_empty() {
        condense_each(legs, rule, &mut sink);
    }
    let clean =
        sets.iter().all(Option::is_some) && sink.failed.iter().chain(&cut).all(Option::is_none);
    #[cfg(target_arch = "x86_64")]
    if clean
        && let [Ok(k0), Ok(k1), Ok(k2), Ok(k3)] = out
        && let Some(simd) = pulp::x86::V3::try_new()
    {
        // Four sets, all summed, into matrices that lie ready: transposed in registers.
        return pulp::Simd::vectorize(
            simd,
            WriteFour {
                simd,
                sums: &sink.sums,
                k: [k0, k1, k2, k3],
            },
        );
    }
    for (j, (set, k)) in sets.iter().zip(out.iter_mut()).enumerate() {
        if set.is_none() {
            continue;
        }
        // A leg that failed to condense comes before the one the precheck refused (only
        // looked for if there is one: moving an `Option<Error>` out costs a copy of it).
        if !clean {
            if let Some(e) = sink.failed[j].take() {
                *k = Err(e);
                continue;
            }
            if let Some(e) = cut[j].take() {
                *k = Err(e);
                continue;
            }
        }
        // Written where it lies (a row that held a matrix is not zeroed first).
        if k.is_err() {
            *k = Ok(Matrix6::zeros());
        }
        if let Ok(k) = k {
            for c in 0..6 {
                for r in 0..6 {
                    k.data.0[c][r] = sink.sums[6 * r + c][j];
                }
            }
        }
    }
}

/// The four sets' sums (lane `l` of [`LaneSums`] into `k[l]`, by columns), by 4×4 transposes
/// in AVX2 registers (rows 0..4 of a column) and pairs (rows 4, 5).
#[cfg(target_arch = "x86_64")]
struct WriteFour<'a> {
    simd: pulp::x86::V3,
    sums: &'a LaneSums,
    k: [&'a mut Matrix6<f64>; 4],
}

#[cfg(target_arch = "x86_64")]
impl pulp::WithSimd for WriteFour<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) {
        use crate::stiffness::verify::columns::transpose as transpose4;
        use pulp::bytemuck::cast;
        use std::arch::x86_64::{__m128d, __m256d};
        let avx = self.simd.avx;
        let [k0, k1, k2, k3] = self.k;
        let s = self.sums;
        for c in 0..6 {
            // `v[r]` = entry `(r, c)` of the four sets.
            let v: [__m256d; 6] = [
                cast(s[c]),
                cast(s[6 + c]),
                cast(s[12 + c]),
                cast(s[18 + c]),
                cast(s[24 + c]),
                cast(s[30 + c]),
            ];
            // Rows 0..4: lane `l` of the four registers is set `l`'s column.
            let r = transpose4(self.simd, [v[0], v[1], v[2], v[3]]);
            // (rows 4, 5 of set 0, of set 2) and (of set 1, of set 3).
            let (u0, u1) = (
                avx._mm256_unpacklo_pd(v[4], v[5]),
                avx._mm256_unpackhi_pd(v[4], v[5]),
            );
            let u = [
                avx._mm256_castpd256_pd128(u0),
                avx._mm256_castpd256_pd128(u1),
                avx._mm256_extractf128_pd::<1>(u0),
                avx._mm256_extractf128_pd::<1>(u1),
            ];
            // Whole registers stored (building each column entry by entry did not).
            for (l, k) in [&mut *k0, &mut *k1, &mut *k2, &mut *k3]
                .into_iter()
                .enumerate()
            {
                let (head, tail) = k.data.0[c].split_at_mut(4);
                head.copy_from_slice(&cast::<__m256d, [f64; 4]>(r[l]));
                tail.copy_from_slice(&cast::<__m128d, [f64; 2]>(u[l]));
            }
        }
    }
}

/// Lists the usable legs leg-major into `legs` (leg 0 of every set, then leg 1, …) and the
/// set of each into `owner`.
fn list<'a>(usable: &[&'a [PosedLeg]], depth: usize, legs: &mut [&'a PosedLeg], owner: &mut [u8]) {
    let mut n = 0;
    for l in 0..depth {
        for (j, set) in usable.iter().enumerate() {
            if let Some(leg) = set.get(l) {
                (legs[n], owner[n]) = (leg, j as u8);
                n += 1;
            }
        }
    }
}

/// Each leg's `K_c` added to its set's sum (in lanes, [`LaneSums`]), in leg order, or the
/// set's first error (renamed). A failed set's sum is never read, so it may go on adding.
struct Sums<'a, F> {
    owner: &'a [u8],
    sums: LaneSums,
    failed: [Option<Error>; SETS],
    rename: F,
}

impl<F: Fn(Error) -> Error> LegSink for Sums<'_, F> {
    fn leg(&mut self, i: usize, k: Result<Matrix6<f64>>) {
        let o = usize::from(self.owner[i]);
        if self.failed[o].is_some() {
            return;
        }
        match k {
            Ok(k) => {
                for r in 0..6 {
                    for c in 0..6 {
                        self.sums[6 * r + c][o] += k[(r, c)];
                    }
                }
            }
            Err(e) => self.failed[o] = Some((self.rename)(e)),
        }
    }

    // Inlined into the kernel's dispatched code, so that the lane sums are compiled with its
    // CPU features (four entries per addition in AVX2).
    #[inline(always)]
    fn lanes(&mut self, first: usize, count: usize, k: &[[f64; 4]; 36]) {
        let owner = &self.owner[first..first + count];
        if owner == [0, 1, 2, 3] {
            // Lane `l` is set `l`'s leg: the group adds lane by lane as it stands.
            for e in 0..36 {
                for l in 0..4 {
                    self.sums[e][l] += k[e][l];
                }
            }
            return;
        }
        for (j, &o) in owner.iter().enumerate() {
            for e in 0..36 {
                self.sums[e][usize::from(o)] += k[e][j];
            }
        }
    }
}
