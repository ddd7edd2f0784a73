//! One 6×6 Tripteron stiffness at fixed poses, for every method: VJM (analytic and finite
//! differences) and MSA (dense LU, sparse LU with cached symbolic analysis, serial chain).
//! Each measurement is the public `Tripteron::stiffness` call: kinematics + stiffness.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Point3;
use parastiff::Mechanism;
use parastiff::leg::PosedLeg;
use parastiff_benches::{FIXED_POSES, all_methods};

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
            b.iter(|| robot.pose_legs_into(black_box(&p), &mut legs).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, stiffness_per_pose);
criterion_main!(benches);
