//! Closed-form starting points of the IK for legs of a recognised shape: planar legs
//! ([`planar_start`](super::planar_start)) and strut legs
//! ([`strut_start`](super::strut_start)). A start is a guess on the seed's branch that the
//! corrector must close; any other leg starts from its seed.

use nalgebra::Isometry3;

use super::planar_start::PlanarStart;
use super::strut_start::StrutStart;
use crate::mechanism::kinematics::leg_model::LegModel;

/// The closed-form start of a leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Start {
    /// Three revolutes about one axis, at most one prismatic along it.
    Planar(PlanarStart),
    /// Universal, prismatic strut, spherical.
    Strut(StrutStart),
}

impl Start {
    /// The start of `leg`, if its shape is recognised.
    pub fn recognise(leg: &LegModel) -> Option<Self> {
        PlanarStart::recognise(leg)
            .map(Start::Planar)
            .or_else(|| StrutStart::recognise(leg).map(Start::Strut))
    }

    /// The joint values (chain order) for the end frame `goal`, if the closed form has them.
    pub fn guess<const N: usize>(&self, goal: &Isometry3<f64>) -> Option<[f64; N]> {
        match self {
            Start::Planar(s) => s.guess(goal),
            Start::Strut(s) => s.guess(goal),
        }
    }
}

/// `y.round()` (the whole turns between a closed-form angle and the seed's): `±0` with the
/// sign of `y` when `|y| < 1/2` (the usual case, exactly what `round` gives) without the
/// library call `round` is on x86-64 without SSE4.1.
#[inline]
pub(super) fn whole_turns(y: f64) -> f64 {
    if y.abs() < 0.5 {
        0.0f64.copysign(y)
    } else {
        y.round()
    }
}

#[cfg(test)]
mod tests {
    use super::whole_turns;

    #[test]
    fn whole_turns_is_round_bit_for_bit() {
        let mut values = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            0.5f64.next_down(),
            (-0.5f64).next_up(),
            1.5,
            -2.5,
            1e300,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        values.extend((-4000..=4000).map(|i| f64::from(i) * 1.37e-3));
        values.extend((0..200).map(|e| 2f64.powi(-e) * 0.3));
        for y in values {
            assert_eq!(whole_turns(y).to_bits(), y.round().to_bits(), "{y:e}");
        }
    }
}
