//! A large VJM (or MSA) deflection map computed in chunks, for the report's wall-time and
//! bounded-memory figures.
//!
//! ```text
//! big_map [--poses N] [--chunk C] [--method vjm|vjm-fd|msa-dense|msa-sparse|msa-chain]
//!         [--quantity deflection|stiffness]
//! ```
//!
//! Points are drawn chunk by chunk from the bench LCG in `[0.05, 0.95]³`; each chunk goes
//! through `workspace::deflection_map` (rayon, all cores) and is reduced to the largest
//! translational deflection and an error count, then dropped, so memory is bounded by one
//! chunk. Prints one JSON line: poses, chunk, method, threads, map seconds (the
//! `deflection_map` calls only), total seconds, poses/s, max deflection, errors, VmHWM (KiB).
//!
//! `--quantity stiffness` runs `batch::stiffness` instead (what a Python batch call runs: 36
//! values and a status byte per row, into buffers allocated and touched once, outside the
//! timer); its "max deflection" is then the largest `K[0][0]` (N/m).

use std::time::Instant;

use parastiff::{batch, workspace};
use parastiff_benches::{Lcg, SEED, arg, count_arg, method_by_name, next_points, wrench};

fn vm_hwm_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let poses = count_arg(&args, "--poses").unwrap_or(10_000_000);
    let chunk = count_arg(&args, "--chunk").unwrap_or(100_000).max(1);
    let name = arg(&args, "--method").unwrap_or_else(|| "vjm".into());
    let method = method_by_name(&name).unwrap_or_else(|| panic!("unknown method {name:?}"));
    let robot = parastiff::Tripteron::default();
    let w = wrench();
    let stiffness = match arg(&args, "--quantity").as_deref() {
        None | Some("deflection") => false,
        Some("stiffness") => true,
        Some(q) => panic!("unknown quantity {q:?}"),
    };
    let (mut k, mut status) = (Vec::new(), Vec::new());

    let mut rng = Lcg::new(SEED);
    let mut points = Vec::with_capacity(chunk);
    let (mut map_s, mut max_deflection, mut errors) = (0.0f64, 0.0f64, 0usize);
    let start = Instant::now();
    let mut done = 0;
    while done < poses {
        let m = chunk.min(poses - done);
        points.clear();
        points.extend(next_points(&mut rng, m));
        if stiffness {
            if status.len() != m {
                // Allocated zeroed, then touched once outside the timer: a Python batch
                // writes into `numpy.empty`, whose pages a repeated call takes back from the
                // heap already mapped, so neither the rate nor the count should include a
                // first touch of fresh pages (a fill of 36 values per pose when the buffers
                // are made, about 10 instructions per pose in callgrind's count of the call).
                (k, status) = (vec![0.0; 36 * m], vec![0; m]);
                k.fill(f64::NAN);
                status.fill(u8::MAX);
            }
            let t0 = Instant::now();
            let outcome =
                batch::stiffness(&robot, &points, method, &mut k, &mut status, &mut || false);
            map_s += t0.elapsed().as_secs_f64();
            let Ok(batch::Outcome::Finished(summary)) = outcome else {
                panic!("batch failed: {outcome:?}")
            };
            errors += summary.failed;
            for r in k.chunks_exact(36) {
                max_deflection = max_deflection.max(r[0]);
            }
        } else {
            let t0 = Instant::now();
            let twists = workspace::deflection_map(&robot, &points, &w, method);
            map_s += t0.elapsed().as_secs_f64();
            for t in &twists {
                match t {
                    Ok(t) => max_deflection = max_deflection.max(t.fixed_rows::<3>(0).norm()),
                    Err(_) => errors += 1,
                }
            }
        }
        done += m;
    }
    let total_s = start.elapsed().as_secs_f64();
    println!(
        "{{\"poses\": {poses}, \"chunk\": {chunk}, \"method\": \"{name}\", \"threads\": {}, \
         \"map_s\": {map_s}, \"total_s\": {total_s}, \"poses_per_s\": {}, \
         \"max_deflection_m\": {max_deflection:e}, \"errors\": {errors}, \"vm_hwm_kib\": {}}}",
        rayon::current_num_threads(),
        poses as f64 / map_s,
        vm_hwm_kib().map_or("null".to_string(), |v| v.to_string()),
    );
}
