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

pub use analysis::Analysis;
pub use design::{preset, preset_home, Arm, Design, PRESET_NAMES};
pub use error::DesignError;
pub use figure::{Figure, Sample};
pub use nalgebra;
pub use spatial::planar::analyze;
pub use workspace::{map, summary, CartesianSummary, Map, MapRequest, MapRows, Space, Summary};

#[cfg(test)]
mod tests {
    /// Every module of the core, nested ones included, from the bottom of the stack up,
    /// with its source. `spatial` and `optimize` are their `mod.rs` files, which re-export
    /// what is below them: a use of `crate::spatial::X` where X is no module is a use of
    /// the hub, which sits above everything it re-exports.
    const STACK: [(&str, &str); 31] = [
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
        ("spatial::algebra", include_str!("spatial/algebra.rs")),
        ("spatial::model", include_str!("spatial/model.rs")),
        ("spatial::dynamics", include_str!("spatial/dynamics.rs")),
        ("spatial::analysis", include_str!("spatial/analysis.rs")),
        ("spatial::figures", include_str!("spatial/figures.rs")),
        ("spatial::ik", include_str!("spatial/ik.rs")),
        ("spatial::urdf", include_str!("spatial/urdf.rs")),
        ("spatial::presets", include_str!("spatial/presets.rs")),
        ("spatial::planar", include_str!("spatial/planar.rs")),
        ("spatial::document", include_str!("spatial/document.rs")),
        ("spatial::workspace", include_str!("spatial/workspace.rs")),
        ("workspace", include_str!("workspace.rs")),
        ("spatial", include_str!("spatial/mod.rs")),
        (
            "optimize::constraints",
            include_str!("optimize/constraints.rs"),
        ),
        ("optimize", include_str!("optimize/mod.rs")),
        ("optimize::scaling", include_str!("optimize/scaling.rs")),
    ];

    /// The module a path after `crate::` names: `spatial::model::SerialChain` →
    /// `spatial::model`, `spatial::SerialChain` → `spatial`, `design::limits` → `design`.
    fn module_of(path: &str) -> String {
        let mut parts = path.split("::");
        let first = parts.next().unwrap_or_default();
        if let Some(second) = parts.next() {
            let nested = format!("{first}::{second}");
            if STACK.iter().any(|(m, _)| *m == nested) {
                return nested;
            }
        }
        first.to_owned()
    }

    /// The modules `source` uses through `crate::` paths, in its code before its tests.
    fn uses(source: &str) -> Vec<String> {
        // Tests may reach anywhere: only the code before them counts.
        let code = source.split("#[cfg(test)]").next().unwrap_or(source);
        code.match_indices("crate::")
            .map(|(at, _)| {
                let path: String = code[at + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
                    .collect();
                module_of(path.trim_end_matches(':'))
            })
            .collect()
    }

    #[test]
    fn no_module_of_the_core_uses_one_above_it() {
        let level = |name: &str| STACK.iter().position(|(m, _)| *m == name);
        let mut violations = Vec::new();
        for (i, (module, source)) in STACK.iter().enumerate() {
            for used in uses(source) {
                if level(&used).is_some_and(|j| j > i) {
                    violations.push(format!("{module} uses {used}"));
                }
            }
        }
        violations.dedup();
        assert!(violations.is_empty(), "{violations:?}");
        // The test sees what it checks: modules do use those below them, nested ones too.
        let source = |name: &str| STACK.iter().find(|(m, _)| *m == name).map_or("", |m| m.1);
        assert!(uses(source("workspace")).contains(&"two_link".to_owned()));
        assert!(uses(source("workspace")).contains(&"spatial::figures".to_owned()));
        assert!(uses(source("spatial::analysis")).contains(&"spatial::model".to_owned()));
        // And a use from below is caught: the model using the dynamics (a cycle once).
        let cycle = "use crate::spatial::dynamics::mass_matrix;";
        assert!(uses(cycle)
            .iter()
            .any(|u| level(u) > level("spatial::model")));
    }

    #[test]
    fn the_stack_lists_every_source_file_of_the_core() {
        let listed: Vec<String> = STACK
            .iter()
            .map(|(m, _)| match *m {
                "spatial" | "optimize" => format!("{}/mod.rs", m),
                m => format!("{}.rs", m.replace("::", "/")),
            })
            .collect();
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut missing = Vec::new();
        for dir in ["", "spatial", "optimize"] {
            for entry in std::fs::read_dir(root.join(dir)).unwrap() {
                let name = entry.unwrap().file_name().to_string_lossy().into_owned();
                let file = if dir.is_empty() {
                    name
                } else {
                    format!("{dir}/{name}")
                };
                if file.ends_with(".rs") && file != "lib.rs" && !listed.contains(&file) {
                    missing.push(file);
                }
            }
        }
        assert!(missing.is_empty(), "not in the stack: {missing:?}");
    }
}
