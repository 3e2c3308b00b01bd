//! The error-bar study of docs/reliability.md: over 50 seeds, how often a summary's
//! estimate lies within 2 of its standard errors of a reference of 2²⁰ samples, for ā0,
//! āv and the global cost, on the Panda and the UR5.
//!
//! `cargo run --release -p opspace --example error_bars [SAMPLES…]` (default: the
//! summaries' default count). Prints one table row per robot, count and figure.
#![allow(clippy::unwrap_used, clippy::print_stdout)] // a study: it prints, and stops on a fault

use opspace::model::{chain_preset, SerialChain};
use opspace::workspace::chain::{chain_summary, DEFAULT_SAMPLES, REPLICATES};

const SEEDS: u64 = 50;
const REFERENCE_SAMPLES: usize = 1 << 20;
/// The reference's seed, apart from the study's 1..=50.
const REFERENCE_SEED: u64 = 1_000_003;

fn main() {
    let counts: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a sample count"))
        .collect();
    let counts = if counts.is_empty() {
        vec![DEFAULT_SAMPLES]
    } else {
        counts
    };
    println!("replicates {REPLICATES}, seeds 1..={SEEDS}, reference {REFERENCE_SAMPLES} samples");
    println!("| robot | samples | figure | reference ± se | mean se | mean abs error / se | within 2 se |");
    println!("|---|---|---|---|---|---|---|");
    for robot in ["franka-panda", "ur5"] {
        let chain = SerialChain::try_new(&chain_preset(robot).unwrap()).unwrap();
        let t0 = std::time::Instant::now();
        let reference = chain_summary(&chain, REFERENCE_SAMPLES, REFERENCE_SEED).unwrap();
        let reference_seconds = t0.elapsed().as_secs_f64();
        let figures = |s: &opspace::workspace::chain::BoxSummary| {
            [
                s.mean_iso_accel_zero,
                s.mean_iso_accel_max_speed,
                s.global_cost.unwrap_or(f64::NAN),
            ]
        };
        let want = figures(&reference);
        for &n in &counts {
            let mut within = [0usize; 3];
            let mut se_sum = [0.0; 3];
            let mut ratio_sum = [0.0; 3];
            for seed in 1..=SEEDS {
                let s = chain_summary(&chain, n, seed).unwrap();
                let got = figures(&s);
                for k in 0..3 {
                    // The reference's own error adds to the estimate's.
                    let se = s.standard_error[k];
                    let both = (se * se + reference.standard_error[k].powi(2)).sqrt();
                    let off = (got[k] - want[k]).abs();
                    if off <= 2.0 * both {
                        within[k] += 1;
                    }
                    se_sum[k] += se;
                    ratio_sum[k] += off / se.max(1e-300);
                }
            }
            for (k, name) in ["ā0", "āv", "global cost"].iter().enumerate() {
                println!(
                    "| {robot} | {n} | {name} | {:.5} ± {:.5} | {:.5} | {:.2} | {} % |",
                    want[k],
                    reference.standard_error[k],
                    se_sum[k] / SEEDS as f64,
                    ratio_sum[k] / SEEDS as f64,
                    within[k] * 100 / SEEDS as usize
                );
            }
        }
        println!("({robot}: the reference took {reference_seconds:.1} s)");
    }
}
