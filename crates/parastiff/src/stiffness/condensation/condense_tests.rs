//! Tests of the lanes of [`super`]: one leg or four at once, bit for bit.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

use super::*;
use crate::mechanism::kinematics::Mechanism;
use crate::method::Method;
use crate::numeric::test_rng::Lcg;
use crate::{Model, Tripteron};

/// A beam callback as a plain function.
type Spring = fn(usize) -> usize;

/// Analytic VJM's beam spring and MSA's chain pieces (2 per beam).
fn springs() -> [Spring; 2] {
    [|_| 1, |_| 2]
}

/// Posed legs of the paper's Tripteron, its model and the hexapod preset at a few poses.
fn leg_sets() -> Vec<Vec<PosedLeg>> {
    let robot = Tripteron::default();
    let model = robot.to_model();
    let hexapod = Model::preset("gough-stewart").expect("preset");
    let mut sets = Vec::new();
    for i in 0..8 {
        let t = i as f64 / 8.0;
        let point = Point3::new(0.1 + 0.3 * t, 0.45 - 0.2 * t, 0.2 + 0.25 * t);
        sets.push(
            robot
                .pose_legs(&Isometry3::translation(point.x, point.y, point.z))
                .unwrap(),
        );
        sets.push(
            model
                .pose_legs(&Isometry3::translation(point.x, point.y, point.z))
                .unwrap(),
        );
        let tilt = UnitQuaternion::from_euler_angles(0.05 * t, -0.04, 0.1 * t);
        let home = Translation3::from(Vector3::new(0.02 * t, -0.01, 1.0));
        if let Ok(legs) = hexapod.pose_legs(&Isometry3::from_parts(home, tilt)) {
            sets.push(legs);
        }
    }
    assert!(sets.len() > 20, "the hexapod poses are reachable");
    sets
}

/// The AVX2 token [`Lanes4`] needs (outside a dispatched kernel its code is merely slow).
fn simd() -> pulp::x86::V3 {
    pulp::x86::V3::try_new().expect("these tests need AVX2 (the lanes are what they test)")
}

/// Each lane of a four-leg run equals that leg's one-leg run bit for bit, and the
/// mechanism's sum equals the one-leg sums taken in order.
#[test]
fn lanes_equal_one_leg_at_a_time_bit_for_bit() {
    for legs in leg_sets() {
        for spring in springs() {
            for group in legs.chunks(4) {
                let lanes: [&PosedLeg; 4] =
                    std::array::from_fn(|i| group.get(i).unwrap_or(&group[0]));
                let (mut k4, mut k1) = ([[0.0; 4]; 36], [[0.0; 4]; 36]);
                condense::<Lanes4>(simd(), &lanes, &spring, &mut k4).expect("lanes agree");
                for (lane, leg) in group.iter().enumerate() {
                    condense::<f64>((), &[leg], &spring, &mut k1).expect("one leg");
                    for (e4, e1) in k4.iter().zip(&k1) {
                        assert_eq!(e4[lane].to_bits(), e1[0].to_bits());
                    }
                }
            }
            let mut sum = Matrix6::zeros();
            for leg in &legs {
                sum += condense_serial(leg, spring).unwrap();
            }
            assert_eq!(condense_legs(&legs, spring).unwrap(), sum);
        }
    }
}

/// Legs of different structure cannot share lanes: they are condensed one by one, with
/// the same result; a failing leg gives its own error, the first in leg order.
#[test]
fn mixed_and_failing_legs_fall_back_to_one_at_a_time() {
    let robot = Tripteron::default();
    let hexapod = Model::preset("gough-stewart").expect("preset");
    let mut legs = robot
        .pose_legs(&Isometry3::translation(0.3, 0.3, 0.3))
        .unwrap();
    let strut = hexapod
        .pose_legs(&Isometry3::translation(0.0, 0.0, 1.0))
        .unwrap()
        .remove(0);
    legs.insert(1, strut);
    let spring = springs()[0];
    let lanes: [&PosedLeg; 4] = std::array::from_fn(|i| &legs[i]);
    assert!(matches!(
        condense::<Lanes4>(simd(), &lanes, &spring, &mut [[0.0; 4]; 36]),
        Err(Fault::Lanes)
    ));
    let mut sum = Matrix6::zeros();
    for leg in &legs {
        sum += condense_serial(leg, spring).unwrap();
    }
    assert_eq!(condense_legs(&legs, spring).unwrap(), sum);

    // Leg 2's beam made indefinite: its error, whatever the lanes did.
    let mut broken = robot
        .pose_legs(&Isometry3::translation(0.3, 0.3, 0.3))
        .unwrap();
    for e in &mut broken[2].elements {
        if let Element::Beam(b) = e {
            b.beam.rigidity.ei_y = -1.0;
        }
    }
    let err = condense_legs(&broken, spring).unwrap_err();
    assert_eq!(err, condense_serial(&broken[2], spring).unwrap_err());
    assert!(
        matches!(
            err,
            Error::SingularSystem {
                method: Some(Method::Vjm),
                ..
            }
        ),
        "{err:?}"
    );
}

/// One random change to `leg`: an element removed, duplicated or swapped with its
/// neighbour, a joint made elastic or passive or of the other kind, a beam subdivided, or a
/// number made NaN, ∞, zero or negative (what a hand-built `PosedLeg` may hold).
fn mutate(leg: &mut PosedLeg, s: &mut Lcg) {
    let n = leg.elements.len();
    let i = ((s.next_f64() * n as f64) as usize).min(n - 1);
    let bad = [f64::NAN, f64::INFINITY, 0.0, -1.0, 1e300][(s.next_f64() * 5.0) as usize % 5];
    match (s.next_f64() * 7.0) as usize {
        0 if n > 1 => {
            leg.elements.remove(i);
        }
        1 => {
            let e = leg.elements[i];
            leg.elements.insert(i, e);
        }
        2 if i + 1 < n => leg.elements.swap(i, i + 1),
        3 => {
            if let Element::Joint(j) = &mut leg.elements[i] {
                j.stiffness = if j.stiffness.is_some() {
                    None
                } else {
                    Some(1e4)
                };
            }
        }
        4 => {
            if let Element::Joint(j) = &mut leg.elements[i] {
                j.kind = match j.kind {
                    crate::JointKind::Revolute => crate::JointKind::Prismatic,
                    crate::JointKind::Prismatic => crate::JointKind::Revolute,
                };
            }
        }
        5 => {
            if let Element::Beam(b) = &mut leg.elements[i] {
                b.elements = 1 + (s.next_f64() * 3.0) as usize;
            }
        }
        _ => match &mut leg.elements[i] {
            Element::Joint(j) => j.point.y = bad,
            Element::Beam(b) => b.beam.rigidity.ei_z = bad,
            Element::Rigid { to, .. } => to.z = bad,
        },
    }
}

/// The legs the randomized tests mutate: a Tripteron pose's three and a hexapod pose's six.
fn mutation_sources() -> [Vec<PosedLeg>; 2] {
    let robot = Tripteron::default();
    let hexapod = Model::preset("gough-stewart").expect("preset");
    [
        robot
            .pose_legs(&Isometry3::translation(0.3, 0.4, 0.5))
            .unwrap(),
        hexapod
            .pose_legs(&Isometry3::translation(0.0, 0.0, 1.0))
            .unwrap(),
    ]
}

/// Randomly mutated legs, in groups of one to six: the lanes give what one leg at a time
/// gives, the same bits or the same first error, and never panic.
#[test]
fn mutated_legs_agree_with_one_leg_at_a_time() {
    let sources = mutation_sources();
    let chain: Spring = |elements| elements.max(1);
    let mut s = Lcg(11);
    let mut compared = [0usize; 2];
    for _ in 0..3000 {
        let source = &sources[(s.next_f64() * 2.0) as usize % 2];
        let count = 1 + (s.next_f64() * 6.0) as usize;
        let mut legs: Vec<PosedLeg> = (0..count)
            .map(|i| source[i % source.len()].clone())
            .collect();
        for _ in 0..(s.next_f64() * 3.0) as usize {
            let k = (s.next_f64() * count as f64) as usize % count;
            mutate(&mut legs[k], &mut s);
        }
        for spring in [springs()[0], chain] {
            let one_by_one = legs.iter().try_fold(Matrix6::zeros(), |sum, leg| {
                Ok(sum + condense_serial(leg, spring)?)
            });
            let together = condense_legs(&legs, spring);
            match (&together, &one_by_one) {
                (Ok(a), Ok(b)) => {
                    assert!(
                        a.iter()
                            .zip(b.iter())
                            .all(|(x, y)| x.to_bits() == y.to_bits())
                    );
                    compared[0] += 1;
                }
                (Err(a), Err(b)) => {
                    assert_eq!(a, b);
                    compared[1] += 1;
                }
                _ => panic!("lanes {together:?} against one by one {one_by_one:?}"),
            }
        }
    }
    // Both outcomes were exercised.
    assert!(compared[0] > 1000 && compared[1] > 200, "{compared:?}");
}

/// What the output of an absent set holds before and after.
fn absent() -> Error {
    Error::InvalidParameter {
        name: "absent",
        value: 0.0,
        reason: "not a set",
    }
}

/// Blocks of mutated leg sets (some absent) condensed together, leg-major: each set gets what
/// its legs give one at a time in leg order, the same bits or the same first error, with a
/// precheck that ends a set's legs at its first failing leg (as msa-chain's subdivision
/// check does) and a renaming of the condensation's errors only.
#[test]
fn sets_condensed_together_agree_with_each_set_alone() {
    let sources = mutation_sources();
    // Refuses a leg whose element count was changed by a mutation.
    let precheck = |leg: &PosedLeg| {
        if leg.elements.len() % 2 == 1 {
            Err(Error::InvalidParameter {
                name: "elements",
                value: leg.elements.len() as f64,
                reason: "odd",
            })
        } else {
            Ok(())
        }
    };
    // Renamed to a method the condensation never reports itself.
    let rename = |e: Error| crate::stiffness::msa::for_method(e, Method::VjmFiniteDifference);
    let spring = springs()[1];
    let mut s = Lcg(5);
    let mut compared = [0usize; 3];
    for _ in 0..400 {
        let source = &sources[(s.next_f64() * 2.0) as usize % 2];
        let rows = 1 + (s.next_f64() * 9.0) as usize;
        let mut block: Vec<Option<Vec<PosedLeg>>> = Vec::new();
        for _ in 0..rows {
            let mut legs = source.clone();
            for _ in 0..(s.next_f64() * 1.6) as usize {
                let k = (s.next_f64() * legs.len() as f64) as usize % legs.len();
                mutate(&mut legs[k], &mut s);
            }
            block.push((s.next_f64() > 0.15).then_some(legs));
        }
        let sets: Vec<Option<&[PosedLeg]>> = block.iter().map(|b| b.as_deref()).collect();
        let mut out: Vec<Result<Matrix6<f64>>> = vec![Err(absent()); rows];
        crate::stiffness::condensation::condense_sets(&sets, spring, precheck, rename, &mut out);
        for (set, got) in sets.iter().zip(&out) {
            let Some(legs) = set else {
                assert_eq!(got, &Err(absent()), "an absent set is left as it was");
                compared[2] += 1;
                continue;
            };
            let alone: Result<Matrix6<f64>> = legs.iter().try_fold(Matrix6::zeros(), |sum, leg| {
                precheck(leg)?;
                Ok(sum + condense_serial(leg, spring).map_err(rename)?)
            });
            match (got, &alone) {
                (Ok(a), Ok(b)) => {
                    assert!(
                        a.iter()
                            .zip(b.iter())
                            .all(|(x, y)| x.to_bits() == y.to_bits())
                    );
                    compared[0] += 1;
                }
                (Err(a), Err(b)) => {
                    assert_eq!(format!("{a:?}"), format!("{b:?}"));
                    compared[1] += 1;
                }
                _ => panic!("together {got:?} against alone {alone:?}"),
            }
        }
    }
    assert!(compared.iter().all(|&c| c > 100), "{compared:?}");
}

/// The sum verified where it is summed is the sum verified afterwards: the same bits and the
/// same errors, for whole mechanisms, subsets of their legs (a lone leg or two: semi-definite
/// sums that the verification refuses) and a leg whose beam is made indefinite.
#[test]
fn verified_sum_is_the_sum_verified_after() {
    use crate::method::Method;
    let mut sets = leg_sets();
    let mut broken = sets[0].clone();
    for e in &mut broken[1].elements {
        if let Element::Beam(b) = e {
            b.beam.rigidity.ei_y = -1.0;
        }
    }
    sets.push(broken);
    let (mut refused, mut accepted) = (0, 0);
    for legs in &sets {
        for n in [1, 2, legs.len()] {
            for spring in springs() {
                for method in [Method::Vjm, Method::Msa(crate::MsaSolver::Chain)] {
                    let together = condense_legs_verified(&legs[..n], spring, method);
                    let mut after = condense_legs(&legs[..n], spring);
                    crate::stiffness::verify::stiffness_in_place(&mut after, 0.0, method);
                    assert_eq!(format!("{together:?}"), format!("{after:?}"));
                    if let (Ok(a), Ok(b)) = (&together, &after) {
                        assert!(
                            a.iter()
                                .zip(b.iter())
                                .all(|(x, y)| x.to_bits() == y.to_bits())
                        );
                        accepted += 1;
                    } else {
                        refused += 1;
                    }
                }
            }
        }
    }
    assert!(
        accepted > 50 && refused > 50,
        "{accepted} accepted, {refused} refused"
    );
}
