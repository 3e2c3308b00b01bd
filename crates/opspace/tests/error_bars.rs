//! Honest error bars (issue 24): over 50 seeds, a summary at the default sample count lies
//! within two of its standard errors of a 2²⁰-sample reference in at least 90 % of the
//! seeds, for ā0, āv and the global cost, on the Panda and the UR5. Deterministic (every
//! seed is fixed); about 10 s in release on two cores. The study over sample counts is
//! `examples/error_bars.rs`, its figures in docs/reliability.md.
#![allow(clippy::unwrap_used)] // tests unwrap what must be there

use opspace::model::{chain_preset, SerialChain};
use opspace::workspace::chain::{chain_summary, BoxSummary, DEFAULT_SAMPLES};

fn figures(s: &BoxSummary) -> [f64; 3] {
    [
        s.mean_iso_accel_zero,
        s.mean_iso_accel_max_speed,
        s.global_cost.unwrap(),
    ]
}

#[test]
fn two_standard_errors_cover_the_reference_in_nine_seeds_of_ten() {
    for robot in ["franka-panda", "ur5"] {
        let chain = SerialChain::try_new(&chain_preset(robot).unwrap()).unwrap();
        let reference = chain_summary(&chain, 1 << 20, 1_000_003).unwrap();
        let want = figures(&reference);
        let mut within = [0; 3];
        for seed in 1..=50 {
            let s = chain_summary(&chain, DEFAULT_SAMPLES, seed).unwrap();
            let got = figures(&s);
            for k in 0..3 {
                let se = s.standard_error[k].hypot(reference.standard_error[k]);
                assert!(se > 0.0 && se.is_finite(), "{robot} figure {k}: se {se}");
                if (got[k] - want[k]).abs() <= 2.0 * se {
                    within[k] += 1;
                }
            }
        }
        for (k, name) in ["ā0", "āv", "global cost"].iter().enumerate() {
            assert!(
                within[k] >= 45,
                "{robot} {name}: {} of 50 seeds within 2 standard errors of {}",
                within[k],
                want[k]
            );
        }
    }
}
