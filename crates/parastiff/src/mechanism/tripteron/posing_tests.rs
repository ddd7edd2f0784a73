//! Tests of the posing kernel: its lane frame transforms are nalgebra's, bit for bit.

use nalgebra::{Point3, Vector3};

use super::{FrameLanes, places, rotate, to_local};
use crate::mechanism::tripteron::TripteronLeg;
use crate::numeric::test_rng::Lcg;

/// Coordinates that exercise every sign of zero and rounding: ±0, tiny, huge, random.
fn coordinates(rng: &mut Lcg) -> Vec<f64> {
    let mut v = vec![0.0, -0.0, 1.0, -1.0, 0.5, 1e-300, -1e-300, 1e200, -3.75];
    v.extend((0..6).map(|_| 2.0 * rng.next_signed()));
    v
}

/// The lane formulas are nalgebra's base-frame transforms bit for bit (signs of zero
/// included), for every leg, both at width 1 and in AVX2 lanes.
#[test]
fn frames_are_nalgebras_bit_for_bit() {
    let bases = TripteronLeg::ALL.map(TripteronLeg::base);
    let lanes = FrameLanes::new([&bases[0], &bases[1], &bases[2]]);
    let bits = |v: [f64; 3]| v.map(f64::to_bits);
    let mut rng = Lcg(11);
    let c = coordinates(&mut rng);
    let mut count = 0;
    for &a in &c {
        for &b in &c {
            for &z in &c {
                for (i, base) in bases.iter().enumerate() {
                    let (q, t) = (lanes.quaternion(i), lanes.origin(i));
                    let p = Point3::new(a, b, z);
                    let want = base.inverse_transform_point(&p);
                    assert_eq!(bits(to_local(q, t, &[a, b, z])), bits(want.into()));
                    let want = base.rotation * Vector3::new(a, b, z);
                    assert_eq!(bits(rotate(q, [a, b, z])), bits(want.into()));
                    // The carriage and elbow as posing formed them from nalgebra.
                    let carriage = base * Point3::new(0.0, 0.0, z);
                    let elbow = carriage + base.rotation * Vector3::new(0.7 * a, 0.7 * b, 0.0);
                    let [pc, pe] = places(q, t, z, [a, b], 0.7);
                    assert_eq!(bits(pc), bits(carriage.into()));
                    assert_eq!(bits(pe), bits(elbow.into()));
                    count += 1;
                }
                #[cfg(target_arch = "x86_64")]
                lanes_agree(&lanes, [a, b, z]);
            }
        }
    }
    assert_eq!(count, 3 * c.len().pow(3));
}

/// Lane `i` of the AVX2 transforms is leg `i`'s width-1 transform.
#[cfg(target_arch = "x86_64")]
fn lanes_agree(lanes: &FrameLanes, [a, b, z]: [f64; 3]) {
    use crate::numeric::lane::{Lane, Lanes4};
    let Some(simd) = pulp::x86::V3::try_new() else {
        return;
    };
    let ld = |v: [f64; 4]| Lanes4::from_lanes(simd, v);
    let q = [ld(lanes.w), ld(lanes.x), ld(lanes.y), ld(lanes.z)];
    let t = lanes.origin.map(ld);
    let p = [a, b, z].map(|v| Lanes4::splat(simd, v));
    let local = to_local(q, t, &p).map(Lanes4::to_lanes);
    let [pc, pe] = places(q, t, p[2], [p[0], p[1]], Lanes4::splat(simd, 0.7));
    let (pc, pe) = (pc.map(Lanes4::to_lanes), pe.map(Lanes4::to_lanes));
    for i in 0..3 {
        let (qi, ti) = (lanes.quaternion(i), lanes.origin(i));
        let lane = |v: &[[f64; 4]; 3]| [v[0][i], v[1][i], v[2][i]].map(f64::to_bits);
        assert_eq!(lane(&local), to_local(qi, ti, &[a, b, z]).map(f64::to_bits));
        let [c1, e1] = places(qi, ti, z, [a, b], 0.7);
        assert_eq!(lane(&pc), c1.map(f64::to_bits));
        assert_eq!(lane(&pe), e1.map(f64::to_bits));
    }
}

/// The lanes hold [`TripteronLeg::base`] exactly, the identity in the spare lane.
#[test]
fn frame_lanes_hold_the_bases() {
    let bases = TripteronLeg::ALL.map(TripteronLeg::base);
    let lanes = FrameLanes::new([&bases[0], &bases[1], &bases[2]]);
    for (i, base) in bases.iter().enumerate() {
        let q = base.rotation.quaternion();
        assert_eq!(lanes.quaternion(i), [q.w, q.i, q.j, q.k]);
        assert_eq!(lanes.origin(i), <[f64; 3]>::from(base.translation.vector));
    }
    assert_eq!(lanes.quaternion(3), [1.0, 0.0, 0.0, 0.0]);
}
