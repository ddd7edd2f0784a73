//! A beam's part of the condensation, four legs at a time: each lane's beam placed (its frame,
//! its arm to the platform point and its tip compliance, computed in the lanes from the beam's
//! raw numbers) and its pieces added to the restricted compliance `G = Nᵀ C N`
//! ([`add_beam`]; the formulas are in the docs of [`super::condense`]).

// Index loops over the small fixed arrays read as the formulas they compute.
#![allow(clippy::needless_range_loop)]

use super::condense::{BeamPieces, cross, dot6, transpose};
use super::passive::{Fault, Vec6};
use crate::error::Error;
use crate::numeric::lane::Lane;
use crate::structure::beam::{
    Beam, PosedBeam, apply_terms, terms_positive_definite, tip_compliance_terms,
};
use crate::structure::leg::{Element, PosedLeg};

/// What [`add_beam`] needs of each lane's beam: `Rᵀ` by rows, the arm `P − start`, the piece
/// `Rᵀ(end − start)/pieces` in the local frame, the compliance and the piece count.
pub(super) struct PlacedBeam<L> {
    rt: [[L; 3]; 3],
    arm: [L; 3],
    h: [L; 3],
    c: [L; 8],
    pieces: usize,
}

/// Lane `i` of the beam at element `index` of every leg, cut into the pieces of `rule`;
/// `Fault::Lanes` if the legs' elements there are not all beams or their piece counts differ.
#[inline(always)]
pub(super) fn place_beam<L: Lane>(
    t: L::Token,
    legs: &[&PosedLeg],
    index: usize,
    p: &[L; 3],
    rule: &impl BeamPieces,
) -> std::result::Result<PlacedBeam<L>, Fault> {
    let mut beams = [None; 4];
    for (b, leg) in beams.iter_mut().zip(legs) {
        let Element::Beam(posed) = &leg.elements[index] else {
            return Err(Fault::Lanes);
        };
        *b = Some(posed);
    }
    let Some(first) = beams[0] else {
        return Err(Fault::Lanes); // no leg: never
    };
    let pieces = rule.pieces(first.elements);
    if beams
        .iter()
        .flatten()
        .any(|b| rule.pieces(b.elements) != pieces)
    {
        return Err(Fault::Lanes);
    }
    // Built lane by lane, not zeroed first and overwritten (a `memset` per beam);
    // written out, since `array::from_fn`'s closure is not inlined into the kernel.
    let geometry = [
        beam_numbers(beams[0]),
        beam_numbers(beams[1]),
        beam_numbers(beams[2]),
        beam_numbers(beams[3]),
    ];
    let beams = beams.map(|b| b.map(|b| &b.beam));
    let [length, ea, ei_y, ei_z, gj]: [L; 5] = transpose(
        t,
        &[
            beam_rigidity(beams[0]),
            beam_rigidity(beams[1]),
            beam_rigidity(beams[2]),
            beam_rigidity(beams[3]),
        ],
    );
    let geometry: [L; 15] = transpose(t, &geometry);
    // One piece's length: `L/1 = L` exactly for VJM's single piece.
    let piece = length / L::splat(t, pieces as f64);
    let c = tip_compliance_terms(piece, ea, ei_y, ei_z, gj);
    // `Beam`'s fields are public, so `Beam::new`'s checks may have been bypassed: a
    // compliance that is not positive definite is refused here, for every caller (in lanes,
    // any lane's failure sends the legs one by one, where each gets its own error).
    if !terms_positive_definite(&c) {
        return Err(Fault::Failed(Error::SingularSystem {
            method: Some(crate::method::Method::Vjm),
            detail: "beam element block K22 is not positive definite",
        }));
    }
    let rt = [
        [geometry[0], geometry[1], geometry[2]],
        [geometry[3], geometry[4], geometry[5]],
        [geometry[6], geometry[7], geometry[8]],
    ];
    let inv = L::splat(t, 1.0 / pieces as f64);
    Ok(PlacedBeam {
        rt,
        arm: [p[0] - geometry[9], p[1] - geometry[10], p[2] - geometry[11]],
        h: rotate(
            &rt,
            [geometry[12] * inv, geometry[13] * inv, geometry[14] * inv],
        ),
        c,
        pieces,
    })
}

/// What [`place_beam`] takes from one lane's beam: `R` by columns, the start and
/// `end − start` (zeros for a lane without a leg).
#[inline(always)]
fn beam_numbers(b: Option<&PosedBeam>) -> [f64; 15] {
    let Some(b) = b else {
        return [0.0; 15];
    };
    let r = b.rotation.matrix();
    let (s, e) = (b.start, b.end);
    [
        r[(0, 0)],
        r[(1, 0)],
        r[(2, 0)],
        r[(0, 1)],
        r[(1, 1)],
        r[(2, 1)],
        r[(0, 2)],
        r[(1, 2)],
        r[(2, 2)],
        s.x,
        s.y,
        s.z,
        e.x - s.x,
        e.y - s.y,
        e.z - s.z,
    ]
}

/// The length and rigidities `EA, EI_y, EI_z, GJ` of one lane's beam (zeros for a lane
/// without a leg). Apart from [`beam_numbers`], so that neither lanes array is large enough
/// to be zeroed by a `memset` call.
#[inline(always)]
fn beam_rigidity(b: Option<&Beam>) -> [f64; 5] {
    b.map_or([0.0; 5], |b| {
        let k = &b.rigidity;
        [b.length, k.ea, k.ei_y, k.ei_z, k.gj]
    })
}

/// `G += Σ_k Y_kᵀ c Y_k` over the pieces of a beam (lower triangle; see the module docs).
#[inline(always)]
pub(super) fn add_beam<L: Lane, const M: usize>(
    g: &mut [[L; M]; M],
    n: &[Vec6<L>; M],
    b: &PlacedBeam<L>,
) {
    let t = b.arm[0].token();
    let zero = L::splat(t, 0.0);
    let mut f = [[zero; 3]; M];
    let mut u = [[zero; 3]; M];
    let mut d = [[zero; 3]; M];
    for (a, na) in n.iter().enumerate() {
        let fa = [na[0], na[1], na[2]];
        let am = cross(&b.arm, &fa);
        f[a] = rotate(&b.rt, fa);
        u[a] = rotate(&b.rt, [na[3] + am[0], na[4] + am[1], na[5] + am[2]]);
        d[a] = cross(&b.h, &f[a]);
    }
    let m = M;
    let mut y = [[zero; 6]; M];
    let mut cy = [[zero; 6]; M];
    for k in 1..=b.pieces {
        let kf = L::splat(t, k as f64);
        for a in 0..m {
            let (fa, ua, da) = (f[a], u[a], d[a]);
            y[a] = [
                fa[0],
                fa[1],
                fa[2],
                kf.neg_mul_add(da[0], ua[0]),
                kf.neg_mul_add(da[1], ua[1]),
                kf.neg_mul_add(da[2], ua[2]),
            ];
            cy[a] = apply_terms(&b.c, &y[a]);
            for bb in 0..=a {
                g[a][bb] += dot6(&y[bb], &cy[a]);
            }
        }
    }
}

/// `m x` for a 3×3 matrix `m` by rows (the kernels pass `Rᵀ`), by fused multiply-adds. A function, not a closure:
/// closures do not inherit the dispatched kernel's CPU features, so the lanes' instructions
/// would not be inlined into them.
#[inline(always)]
fn rotate<L: Lane>(m: &[[L; 3]; 3], x: [L; 3]) -> [L; 3] {
    [
        m[0][2].mul_add(x[2], m[0][1].mul_add(x[1], m[0][0] * x[0])),
        m[1][2].mul_add(x[2], m[1][1].mul_add(x[1], m[1][0] * x[0])),
        m[2][2].mul_add(x[2], m[2][1].mul_add(x[1], m[2][0] * x[0])),
    ]
}
