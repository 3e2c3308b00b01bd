#![doc = include_str!("../README.md")]

pub mod analysis;
pub mod available_torque;
pub mod columns;
pub mod design;
pub mod dynamics;
pub mod error;
pub mod figure;
pub mod kinematics;
pub mod measures;
pub mod operational;
pub mod optimize;
pub mod polytope;
pub mod sampling;
pub mod spatial;
pub mod transmission;
pub mod two_link;
pub mod weights;
pub mod workspace;

pub use analysis::{analyze, Analysis};
pub use design::{preset, preset_home, Arm, Design, PRESET_NAMES};
pub use error::DesignError;
pub use figure::{Figure, Sample};
pub use nalgebra;
pub use workspace::{map, summary, CartesianSummary, Map, MapRequest, MapRows, Space, Summary};

#[cfg(test)]
mod tests {
    /// The core's modules from the bottom of the stack up, with their sources.
    const STACK: [(&str, &str); 17] = [
        ("error", include_str!("error.rs")),
        ("columns", include_str!("columns.rs")),
        ("design", include_str!("design.rs")),
        ("weights", include_str!("weights.rs")),
        ("kinematics", include_str!("kinematics.rs")),
        ("transmission", include_str!("transmission.rs")),
        ("dynamics", include_str!("dynamics.rs")),
        ("operational", include_str!("operational.rs")),
        ("available_torque", include_str!("available_torque.rs")),
        ("polytope", include_str!("polytope.rs")),
        ("measures", include_str!("measures.rs")),
        ("figure", include_str!("figure.rs")),
        ("analysis", include_str!("analysis.rs")),
        ("sampling", include_str!("sampling.rs")),
        ("two_link", include_str!("two_link.rs")),
        ("workspace", include_str!("workspace.rs")),
        ("optimize", include_str!("optimize/mod.rs")),
    ];

    #[test]
    fn no_module_of_the_core_uses_one_above_it() {
        let level = |name: &str| STACK.iter().position(|(m, _)| *m == name);
        let mut violations = Vec::new();
        for (i, (module, source)) in STACK.iter().enumerate() {
            // Tests may reach anywhere: only the code before them counts.
            let code = source.split("#[cfg(test)]").next().unwrap_or(source);
            for (at, _) in code.match_indices("crate::") {
                let used: String = code[at + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                if level(&used).is_some_and(|j| j > i) {
                    violations.push(format!("{module} uses {used}"));
                }
            }
        }
        assert!(violations.is_empty(), "{violations:?}");
        // The test sees what it checks: the workspace module does use modules below it.
        assert!(STACK[15].1.contains("crate::two_link"));
    }
}
