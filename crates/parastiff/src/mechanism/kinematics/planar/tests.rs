//! Tests of the planar solve's several-target path.

use super::*;

/// The bits of a solution (`None` out of reach).
fn bits(reach: TwoLinkReach) -> Option<[u64; 4]> {
    match reach {
        TwoLinkReach::Reached(s) => {
            Some([s.cos_q1, s.sin_q1, s.cos_q2, s.sin_q2].map(f64::to_bits))
        }
        TwoLinkReach::OutOfReach => None,
    }
}

/// Several targets at once (in AVX2 lanes where the CPU has them) are bit for bit the
/// one-target solutions, out of reach, near the folds, at extreme and signed-zero
/// coordinates, on both branches and for unequal links.
#[test]
fn targets_solved_together_are_solved_alone() {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let special = [
        0.0,
        -0.0,
        1e-300,
        -1e-160,
        1e-9,
        0.75,
        1.5,
        1.5 - 1e-12,
        2.0,
        1e200,
    ];
    for (l1, l2) in [(0.75, 0.75), (0.9, 0.7), (0.4, 0.9), (1e-2, 3.0)] {
        for elbow in [Elbow::Positive, Elbow::Negative] {
            let chain = TwoLinkChain::new(l1, l2, elbow);
            let mut targets = Vec::new();
            for &x in &special {
                for &y in &special {
                    targets.push((x, -y));
                }
            }
            for _ in 0..300 {
                let (r, t) = ((l1 + l2) * 1.2 * next(), 7.0 * next());
                targets.push((r * t.cos(), r * t.sin()));
            }
            for chunk in targets.chunks_exact(5) {
                let alone: Vec<_> = chunk
                    .iter()
                    .map(|&(x, y)| bits(solve_two_link(x, y, l1, l2, elbow)))
                    .collect();
                let three = chain.solve_each([chunk[0], chunk[1], chunk[2]]).map(bits);
                let five = chain
                    .solve_each([chunk[0], chunk[1], chunk[2], chunk[3], chunk[4]])
                    .map(bits);
                assert_eq!(three[..], alone[..3], "{chunk:?}");
                assert_eq!(five[..], alone[..], "{chunk:?}");
            }
        }
    }
}
