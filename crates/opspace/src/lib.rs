#![doc = include_str!("../README.md")]

pub mod algebra;
pub mod analysis;
pub mod columns;
pub mod dynamics;
pub mod error;
pub mod model;
pub mod optimize;
pub mod workspace;

pub use analysis::figure::{Figure, Sample};
pub use analysis::planar::analyze;
pub use analysis::Analysis;
pub use error::DesignError;
pub use model::planar::{preset, preset_home, Arm, Design, PRESET_NAMES};
pub use nalgebra;
pub use workspace::{map, summary, CartesianSummary, Map, MapRequest, MapRows, Space, Summary};

#[cfg(test)]
mod tests {
    /// Every module of the core, nested ones included, from the bottom of the stack up,
    /// with its source: the algebra, then the layers `model`, `dynamics`, `analysis`,
    /// `workspace` and `optimize`, each a folder whose modules are listed together. A
    /// folder's `mod.rs` is its hub (a use of `crate::model::X` where X is no module is a
    /// use of the hub): it sits above the modules it re-exports.
    const STACK: [(&str, &str); 41] = [
        ("error", include_str!("error.rs")),
        ("columns", include_str!("columns.rs")),
        ("algebra", include_str!("algebra.rs")),
        ("model::actuator", include_str!("model/actuator.rs")),
        ("model::body", include_str!("model/body.rs")),
        ("model::planar", include_str!("model/planar.rs")),
        ("model::catalogue", include_str!("model/catalogue.rs")),
        ("model::chain", include_str!("model/chain.rs")),
        ("model::xml", include_str!("model/xml.rs")),
        ("model::urdf", include_str!("model/urdf.rs")),
        ("model::presets", include_str!("model/presets.rs")),
        ("model::planar_chain", include_str!("model/planar_chain.rs")),
        ("model::document", include_str!("model/document.rs")),
        ("model", include_str!("model/mod.rs")),
        (
            "dynamics::kinematics",
            include_str!("dynamics/kinematics.rs"),
        ),
        ("dynamics::planar", include_str!("dynamics/planar.rs")),
        ("dynamics::chain", include_str!("dynamics/chain.rs")),
        ("dynamics::ik", include_str!("dynamics/ik.rs")),
        ("dynamics", include_str!("dynamics/mod.rs")),
        ("analysis::weights", include_str!("analysis/weights.rs")),
        (
            "analysis::transmission",
            include_str!("analysis/transmission.rs"),
        ),
        (
            "analysis::operational",
            include_str!("analysis/operational.rs"),
        ),
        (
            "analysis::available_torque",
            include_str!("analysis/available_torque.rs"),
        ),
        ("analysis::polytope", include_str!("analysis/polytope.rs")),
        ("analysis::measures", include_str!("analysis/measures.rs")),
        ("analysis::figure", include_str!("analysis/figure.rs")),
        ("analysis", include_str!("analysis/mod.rs")),
        ("analysis::chain", include_str!("analysis/chain.rs")),
        ("analysis::kernel", include_str!("analysis/kernel.rs")),
        ("analysis::planar", include_str!("analysis/planar.rs")),
        ("analysis::two_link", include_str!("analysis/two_link.rs")),
        ("analysis::payload", include_str!("analysis/payload.rs")),
        ("workspace::sampling", include_str!("workspace/sampling.rs")),
        ("workspace::chain", include_str!("workspace/chain.rs")),
        ("workspace", include_str!("workspace/mod.rs")),
        (
            "workspace::capability",
            include_str!("workspace/capability.rs"),
        ),
        ("workspace::task", include_str!("workspace/task.rs")),
        (
            "optimize::constraints",
            include_str!("optimize/constraints.rs"),
        ),
        ("optimize", include_str!("optimize/mod.rs")),
        ("optimize::scaling", include_str!("optimize/scaling.rs")),
        ("optimize::drives", include_str!("optimize/drives.rs")),
    ];

    /// The layers, bottom up: a module of one may use its own layer's lower modules and
    /// every module of the layers below, never one above.
    const LAYERS: [&str; 5] = ["model", "dynamics", "analysis", "workspace", "optimize"];

    /// The module a path after `crate::` names: `model::chain::SerialChain` →
    /// `model::chain`, `model::SerialChain` → `model`, `algebra::Motion` → `algebra`.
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
        assert!(uses(source("workspace")).contains(&"analysis::two_link".to_owned()));
        assert!(uses(source("workspace")).contains(&"analysis::kernel".to_owned()));
        assert!(uses(source("analysis::chain")).contains(&"model::chain".to_owned()));
        // And a use from below is caught: the model using the dynamics (a cycle once).
        let cycle = "use crate::dynamics::chain::mass_matrix;";
        assert!(uses(cycle).iter().any(|u| level(u) > level("model::chain")));
    }

    #[test]
    fn each_layer_is_one_folder_listed_in_order() {
        let layer = |m: &str| LAYERS.iter().position(|l| m.split("::").next() == Some(*l));
        // Below the first layer only single files (the errors and the algebra).
        let first = STACK.iter().position(|(m, _)| layer(m).is_some()).unwrap();
        assert!(STACK[first..].iter().all(|(m, _)| layer(m).is_some()));
        let order: Vec<usize> = STACK[first..]
            .iter()
            .filter_map(|(m, _)| layer(m))
            .collect();
        assert!(order.windows(2).all(|w| w[0] <= w[1]), "{order:?}");
        assert_eq!(order.last(), Some(&(LAYERS.len() - 1)));
    }

    #[test]
    fn the_stack_lists_every_source_file_of_the_core() {
        let listed: Vec<String> = STACK
            .iter()
            .map(|(m, _)| {
                if LAYERS.contains(m) {
                    format!("{m}/mod.rs")
                } else {
                    format!("{}.rs", m.replace("::", "/"))
                }
            })
            .collect();
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut missing = Vec::new();
        let mut dirs = vec![String::new()];
        while let Some(dir) = dirs.pop() {
            for entry in std::fs::read_dir(root.join(&dir)).unwrap() {
                let entry = entry.unwrap();
                let name = entry.file_name().to_string_lossy().into_owned();
                let file = if dir.is_empty() {
                    name
                } else {
                    format!("{dir}/{name}")
                };
                if entry.file_type().unwrap().is_dir() {
                    dirs.push(file);
                } else if file.ends_with(".rs") && file != "lib.rs" && !listed.contains(&file) {
                    missing.push(file);
                }
            }
        }
        assert!(missing.is_empty(), "not in the stack: {missing:?}");
    }
}
