//! The stack kernel on the Franka Panda's position task, COUNT times (first argument,
//! default 20 000), for instruction counts: `valgrind --tool=callgrind` on COUNT and on 0,
//! the difference over COUNT is one configuration's instructions (docs/performance.md).
#![allow(clippy::unwrap_used, clippy::print_stdout, missing_docs)]

use opspace::analysis::kernel::chain_figures_in;
use opspace::dynamics::chain::ProductTables;
use opspace::model::{chain_preset, SerialChain, ToolTask};

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .map_or(20_000, |a| a.parse().unwrap());
    let mut d = chain_preset("franka-panda").unwrap();
    d.task = ToolTask::position();
    let chain = SerialChain::try_new(&d).unwrap();
    let mut q = [0.3, -0.6, 0.2, -2.1, 0.4, 1.9, 0.7];
    let mut sum = 0.0;
    let mut tables = ProductTables::default();
    for i in 0..count {
        q[0] = 0.3 + 1e-6 * i as f64;
        sum += chain_figures_in(&chain, std::hint::black_box(&q), &mut tables)
            .unwrap()
            .iso_accel_zero;
    }
    println!("{sum}");
}
