//! Scratch: workspace averages under several sampling choices.
#![allow(missing_docs, clippy::print_stdout, clippy::unwrap_used)]
use opspace::{preset, summary, Arm, Space};
fn main() {
    for (q1a, q1b) in [(-1.5707963267948966, 1.5707963267948966)] {
    for (margin, q2max) in [(0.0, 3.14159265358979), (0.1, 3.04159)] {
        let mut out = vec![];
        for name in ["khatib-burdick-1986-initial", "khatib-burdick-1986-optimized"] {
            let mut d = preset(name).unwrap();
            d.workspace = Some(opspace::design::WorkspaceSpec { joint_ranges: vec![[q1a, q1b], [margin, q2max]], ..Default::default() });
            let a = Arm::try_new(&d).unwrap();
            let j = summary(&a, Space::Joint, [256, 256]).unwrap();
            let c = summary(&a, Space::Cartesian, [256, 256]).unwrap();
            out.push((j.mean_iso_accel_zero, j.mean_iso_accel_max_speed, c.mean_iso_accel_zero, c.mean_iso_accel_max_speed));
        }
        let (a, b) = (out[0], out[1]);
        println!("q1 [{q1a:.2},{q1b:.2}] q2 [{margin}, {q2max}] joint: {:.1}/{:.1} -> {:.1}/{:.1} (+{:.0}%, +{:.0}%)   cart: {:.1}/{:.1} -> {:.1}/{:.1} (+{:.0}%, +{:.0}%)",
          a.0, a.1, b.0, b.1, 100.0*(b.0/a.0-1.0), 100.0*(b.1/a.1-1.0),
          a.2, a.3, b.2, b.3, 100.0*(b.2/a.2-1.0), 100.0*(b.3/a.3-1.0));
    }}
}
