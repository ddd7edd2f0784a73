//! One 6×6 Tripteron stiffness at fixed poses, for every method: VJM (analytic and finite
//! differences) and MSA (dense LU, sparse LU with cached symbolic analysis, serial chain).
//! Each measurement is the public `Tripteron::stiffness` call: kinematics + stiffness.
//! Group `model_per_pose`: the same for the model built by `Tripteron::to_model()`
//! (numerical IK) and a 6-UPS Gough–Stewart model, VJM and the fastest MSA path, plus their
//! posing alone.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point3};
use parastiff::Mechanism;
use parastiff::leg::PosedLeg;
use parastiff_benches::{FIXED_POSES, SEED, all_methods, fastest_msa, random_hexapod_poses};

fn stiffness_per_pose(c: &mut Criterion) {
    let robot = parastiff::Tripteron::default();
    let mut group = c.benchmark_group("stiffness_per_pose");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_millis(400))
        .measurement_time(Duration::from_millis(1200));
    for (pose, p) in FIXED_POSES {
        let p = Point3::from(p);
        for (name, method) in all_methods() {
            group.bench_function(format!("{name}/{pose}"), |b| {
                b.iter(|| robot.stiffness(black_box(p), black_box(method)).unwrap())
            });
        }
        // The kinematics alone (legs posed into reused buffers), the floor of every method.
        let mut legs: Vec<PosedLeg> = Vec::new();
        group.bench_function(format!("kinematics/{pose}"), |b| {
            b.iter(|| {
                robot
                    .pose_legs_into(black_box(&Isometry3::from(p.coords)), &mut legs)
                    .unwrap()
            })
        });
    }
    group.finish();
}

fn model_per_pose(c: &mut Criterion) {
    let tripteron = parastiff::Tripteron::default().to_model();
    let hexapod = parastiff_benches::gough_stewart();
    let hexapod_pose = random_hexapod_poses(1, SEED)[0];
    let cases = [
        (
            "tripteron-model",
            &tripteron,
            Isometry3::translation(0.3, 0.7, 0.2),
        ),
        ("gough-stewart", &hexapod, hexapod_pose),
    ];
    let mut group = c.benchmark_group("model_per_pose");
    group
        .sample_size(30)
        .warm_up_time(Duration::from_millis(400))
        .measurement_time(Duration::from_millis(1200));
    for (model_name, model, pose) in cases {
        for (name, method) in [("vjm", parastiff::Method::Vjm), fastest_msa()] {
            group.bench_function(format!("{model_name}/{name}"), |b| {
                b.iter(|| model.stiffness(black_box(pose), black_box(method)).unwrap())
            });
        }
        let mut legs: Vec<PosedLeg> = Vec::new();
        group.bench_function(format!("{model_name}/kinematics"), |b| {
            b.iter(|| model.pose_legs_into(black_box(&pose), &mut legs).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, stiffness_per_pose, model_per_pose);
criterion_main!(benches);
