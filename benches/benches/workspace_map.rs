//! Whole deflection maps (stiffness → deflection under 1000 N along +X) at 10³, 10⁴ and 10⁵
//! random poses in [0.05, 0.95]³, for VJM and the fastest MSA path, sequential (a plain
//! iterator calling `Tripteron::deflection`) and parallel (`workspace::deflection_map`, rayon);
//! and group `paper_grid`: the paper's 9³-point map, every method, sequential; group
//! `model_map`: parallel VJM deflection maps of 10⁴ poses for the model built by
//! `Tripteron::to_model()` (numerical IK) and a 6-UPS Gough–Stewart model (poses with
//! orientations).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use parastiff::{Method, workspace};
use parastiff_benches::{
    SEED, all_methods, fastest_msa, gough_stewart, random_hexapod_poses, random_points, wrench,
};

fn workspace_map(c: &mut Criterion) {
    let robot = parastiff::Tripteron::default();
    let w = wrench();
    let methods = [("vjm", Method::Vjm), fastest_msa()];
    let mut group = c.benchmark_group("workspace_map");
    for n in [1_000usize, 10_000, 100_000] {
        let points = random_points(n, SEED);
        group.throughput(Throughput::Elements(n as u64));
        if n >= 100_000 {
            group
                .sample_size(10)
                .sampling_mode(SamplingMode::Flat)
                .warm_up_time(Duration::from_millis(300))
                .measurement_time(Duration::from_secs(2));
        } else {
            group
                .sample_size(15)
                .sampling_mode(SamplingMode::Auto)
                .warm_up_time(Duration::from_millis(300))
                .measurement_time(Duration::from_millis(1500));
        }
        for (name, method) in methods {
            group.bench_function(format!("{name}/sequential/{n}"), |b| {
                b.iter(|| {
                    black_box(&points)
                        .iter()
                        .map(|p| robot.deflection(*p, w, method))
                        .collect::<Vec<_>>()
                })
            });
            group.bench_function(format!("{name}/parallel/{n}"), |b| {
                b.iter(|| workspace::deflection_map(&robot, black_box(&points), &w, method))
            });
        }
    }
    group.finish();
}

/// The paper's map, under the report's assumption about its grid: the 9³ = 729 interior points
/// 0.1, 0.2, …, 0.9 of the unit cube, every method, sequential (one core, like the paper's
/// Python loop).
fn paper_grid(c: &mut Criterion) {
    let robot = parastiff::Tripteron::default();
    let w = wrench();
    let points = workspace::grid([0.1; 3], [0.9; 3], 9);
    let mut group = c.benchmark_group("paper_grid");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1500))
        .throughput(Throughput::Elements(points.len() as u64));
    for (name, method) in all_methods() {
        group.bench_function(format!("{name}/sequential/729"), |b| {
            b.iter(|| {
                black_box(&points)
                    .iter()
                    .map(|p| robot.deflection(*p, w, method))
                    .collect::<Vec<_>>()
            })
        });
    }
    group.finish();
}

fn model_map(c: &mut Criterion) {
    let w = wrench();
    let n = 10_000;
    let tripteron = parastiff::Tripteron::default().to_model();
    let hexapod = gough_stewart();
    let points = random_points(n, SEED);
    let poses = random_hexapod_poses(n, SEED);
    let mut group = c.benchmark_group("model_map");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2))
        .throughput(Throughput::Elements(n as u64));
    group.bench_function(format!("tripteron-model/vjm/parallel/{n}"), |b| {
        b.iter(|| workspace::deflection_map(&tripteron, black_box(&points), &w, Method::Vjm))
    });
    group.bench_function(format!("gough-stewart/vjm/parallel/{n}"), |b| {
        b.iter(|| workspace::deflection_map(&hexapod, black_box(&poses), &w, Method::Vjm))
    });
    group.finish();
}

criterion_group!(benches, workspace_map, paper_grid, model_map);
criterion_main!(benches);
