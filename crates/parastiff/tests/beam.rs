//! `docs/conventions.md`, 'What "correct" means', beam element: rigid-body null space,
//! symmetry, closed-form cantilever compliance.

use nalgebra::{Matrix6, Point3, Rotation3, SVector, Vector3};
use parastiff::spatial::twist_transport;
use parastiff::{Beam, Material, PosedBeam, Section};

fn paper_beam() -> Beam {
    Beam::new(0.75, &Section::default(), &Material::ALUMINIUM).unwrap()
}

/// Nodal displacements `[Δt₁; Δt₂]` of a rigid motion `[δ; φ]` at node 1, beam along local x.
fn rigid_motion(delta: Vector3<f64>, phi: Vector3<f64>, length: f64) -> SVector<f64, 12> {
    let t1 = nalgebra::Vector6::new(delta.x, delta.y, delta.z, phi.x, phi.y, phi.z);
    let t2 = twist_transport(&Vector3::new(length, 0.0, 0.0)) * t1;
    let mut v = SVector::<f64, 12>::zeros();
    v.fixed_rows_mut::<6>(0).copy_from(&t1);
    v.fixed_rows_mut::<6>(6).copy_from(&t2);
    v
}

#[test]
fn beam_rigid_body_motions_are_in_the_null_space() {
    let beam = paper_beam();
    let k = beam.local_stiffness();
    let scale = k.amax();
    for i in 0..6 {
        let mut basis = [Vector3::zeros(), Vector3::zeros()];
        basis[i / 3][i % 3] = 1.0;
        let w = k * rigid_motion(basis[0], basis[1], beam.length);
        assert!(
            w.amax() < 1e-12 * scale,
            "rigid mode {i} loads the beam: {w}"
        );
    }
}

#[test]
fn beam_global_matrix_keeps_rigid_modes_in_the_null_space() {
    let beam = paper_beam();
    let rotation = Rotation3::from_euler_angles(0.3, -0.7, 1.1);
    let start = Point3::new(0.1, 0.2, 0.3);
    let end = start + rotation * Vector3::new(beam.length, 0.0, 0.0);
    let posed = PosedBeam {
        start,
        end,
        rotation,
        beam,
        elements: 1,
    };
    let [[k11, k12], [k21, k22]] = posed.global_blocks();
    let delta = Vector3::new(0.2, -0.1, 0.4);
    let phi = Vector3::new(-0.3, 0.5, 0.1);
    let t1 = nalgebra::Vector6::new(delta.x, delta.y, delta.z, phi.x, phi.y, phi.z);
    let t2 = twist_transport(&(end - start)) * t1;
    let scale = k11.amax();
    assert!((k11 * t1 + k12 * t2).amax() < 1e-10 * scale);
    assert!((k21 * t1 + k22 * t2).amax() < 1e-10 * scale);
}

#[test]
fn beam_matrix_is_symmetric_and_has_rank_six() {
    let k = paper_beam().local_stiffness();
    assert_eq!(k, k.transpose());
    let eig = k.symmetric_eigen().eigenvalues;
    let max = eig.amax();
    let positive = eig.iter().filter(|&&e| e > 1e-9 * max).count();
    assert_eq!(positive, 6);
}

#[test]
fn beam_k11_and_k22_are_as_printed_in_the_paper() {
    let beam = paper_beam();
    let [[k11, k12], [k21, k22]] = beam.local_blocks();
    let l = beam.length;
    let ei_z = beam.rigidity.ei_z;
    // Eq. 8 as printed: K₁₁(2,6) = +6EI_z/L², K₂₂(2,6) = −6EI_z/L²; K₂₁ = K₁₂ᵀ.
    assert_eq!(k11[(1, 5)], 6.0 * ei_z / (l * l));
    assert_eq!(k22[(1, 5)], -6.0 * ei_z / (l * l));
    assert_eq!(k21, k12.transpose());
    // docs/paper.md, section 2: the standard K₁₂ has +6EI_z/L² at (v₁, θz₂), the printed one
    // has −.
    assert_eq!(k12[(1, 5)], 6.0 * ei_z / (l * l));
}

#[test]
fn cantilever_tip_compliance_matches_closed_forms() {
    let section = Section::Rectangle {
        width: 0.05,
        height: 0.09,
    };
    let beam = Beam::new(0.6, &section, &Material::STEEL).unwrap();
    let p = section.properties();
    let (e, g, l) = (
        Material::STEEL.young_modulus,
        Material::STEEL.shear_modulus,
        0.6,
    );
    // The compliance computed by inverting K₂₂ numerically (the cantilever: node 1 clamped).
    let c = beam.local_blocks()[1][1].try_inverse().unwrap();
    let expect = [
        ((0, 0), l / (e * p.area)),
        ((3, 3), l / (g * p.j)),
        ((1, 1), l.powi(3) / (3.0 * e * p.i_z)),
        ((2, 2), l.powi(3) / (3.0 * e * p.i_y)),
        ((1, 5), l * l / (2.0 * e * p.i_z)),
        ((2, 4), -l * l / (2.0 * e * p.i_y)),
        ((4, 4), l / (e * p.i_y)),
        ((5, 5), l / (e * p.i_z)),
    ];
    for ((r, col), v) in expect {
        assert!(
            (c[(r, col)] - v).abs() <= 1e-12 * v.abs(),
            "C[{r},{col}] = {} vs {v}",
            c[(r, col)]
        );
        let closed = beam.tip_compliance()[(r, col)];
        assert!((closed - v).abs() <= 1e-12 * v.abs());
    }
    let c_closed = beam.tip_compliance();
    assert!((c_closed * beam.local_blocks()[1][1] - Matrix6::identity()).amax() < 1e-10);
}

#[test]
fn section_properties_of_tube_and_rectangle() {
    use std::f64::consts::PI;
    let t = Section::HollowCircle {
        outer: 0.1,
        inner: 0.06,
    }
    .properties();
    assert!((t.area - PI * (0.01 - 0.0036) / 4.0).abs() < 1e-15);
    assert!((t.i_y - PI * (1e-4 - 0.06f64.powi(4)) / 64.0).abs() < 1e-18);
    assert_eq!(t.j, t.i_y + t.i_z);
    let r = Section::Rectangle {
        width: 0.02,
        height: 0.06,
    }
    .properties();
    assert!((r.i_y - 0.02 * 0.06f64.powi(3) / 12.0).abs() < 1e-20);
    assert!((r.i_z - 0.06 * 0.02f64.powi(3) / 12.0).abs() < 1e-20);
    // Square: J = 0.1406 a⁴ (the tabulated Saint-Venant value), within Roark's 0.5 %.
    let sq = Section::Rectangle {
        width: 0.05,
        height: 0.05,
    }
    .properties();
    assert!((sq.j / (0.1406 * 0.05f64.powi(4)) - 1.0).abs() < 5e-3);
}
