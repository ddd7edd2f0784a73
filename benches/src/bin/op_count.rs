//! Evaluates `Tripteron::stiffness` at the first `N` of `N_MAX` bench points, for counting
//! instructions per pose under `valgrind --tool=callgrind`: the report runs it with two
//! values of `N` and divides the difference of the totals by the difference of `N`, which
//! cancels start-up and point generation (always `N_MAX` points).
//!
//! ```text
//! op_count METHOD N [N_MAX] [ELEMENTS_PER_LINK]
//! ```

use std::hint::black_box;

use parastiff_benches::{SEED, method_by_name, random_points, robot_with_elements};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("vjm", String::as_str);
    let method = method_by_name(name).unwrap_or_else(|| panic!("unknown method {name:?}"));
    let n: usize = args.get(2).map_or(Ok(100), |s| s.parse()).expect("N");
    let n_max: usize = args.get(3).map_or(Ok(2000), |s| s.parse()).expect("N_MAX");
    let elements: usize = args
        .get(4)
        .map_or(Ok(1), |s| s.parse())
        .expect("ELEMENTS_PER_LINK");
    let robot = robot_with_elements(elements);
    let points = random_points(n_max.max(n), SEED);
    let mut acc = 0.0;
    for p in &points[..n] {
        acc += robot.stiffness(black_box(*p), black_box(method)).unwrap()[(0, 0)];
    }
    println!("{}", black_box(acc));
}
