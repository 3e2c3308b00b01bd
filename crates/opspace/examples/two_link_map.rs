//! The paper's arm's 256 × 256 joint map on the two-link fast path, COUNT times (first
//! argument, default 20), for instruction counts: `valgrind --tool=callgrind` on COUNT and on
//! 0 with `RAYON_NUM_THREADS=1`; the difference over COUNT · 65 536 is one cell's
//! instructions (docs/performance.md).
#![allow(clippy::unwrap_used, clippy::print_stdout, missing_docs)]

use opspace::{map, preset, Arm, MapRequest};

fn main() {
    let count: usize = std::env::args().nth(1).map_or(20, |a| a.parse().unwrap());
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let mut cells = 0;
    for _ in 0..count {
        let m = map(&arm, std::hint::black_box(&MapRequest::joint(256, 256))).unwrap();
        cells += m.samples.len();
    }
    println!("{cells}");
}
