//! Workspace figures for any n: ā0, āv and eq. 27's global cost over the whole joint box
//! by randomised quasi-Monte Carlo ([`crate::workspace::sampling`]), and maps over a pair of joints
//! with the others held.

use crate::analysis::figure::Sample;
use crate::dynamics::chain::ProductTables;
use crate::error::DesignError;
use crate::model::chain::SerialChain;
pub use crate::workspace::sampling::{
    box_summary, BoxSampler, BoxSummary, DEFAULT_SAMPLES, REPLICATES,
};

/// One configuration's figures for a chain (the full analysis at q̇ = 0, on the stack:
/// [`crate::analysis::kernel::chain_figures`]).
///
/// # Errors
/// The errors of [`crate::analysis::chain::analyze_chain`].
pub fn chain_sample(chain: &SerialChain, q: &[f64]) -> Result<Sample, DesignError> {
    crate::analysis::kernel::chain_figures(chain, q)
}

/// [`chain_sample`] in `tables`, held from one configuration to the next
/// ([`crate::analysis::kernel::chain_figures_in`]).
///
/// # Errors
/// As [`chain_sample`].
pub fn chain_sample_in(
    chain: &SerialChain,
    q: &[f64],
    tables: &mut ProductTables,
) -> Result<Sample, DesignError> {
    crate::analysis::kernel::chain_figures_in(chain, q, tables)
}

/// The summary of a chain over its joint box.
///
/// # Errors
/// As [`box_summary`].
pub fn chain_summary(
    chain: &SerialChain,
    samples: usize,
    seed: u64,
) -> Result<BoxSummary, DesignError> {
    box_summary(
        chain.workspace().joint_ranges(),
        samples,
        seed,
        |q, tables| chain_sample_in(chain, q, tables),
    )
}

/// A map of a chain over joints `joints` (0-based, distinct) on an `nx × ny` grid of cell
/// midpoints over their ranges, the other joints at `at` (default: the home configuration).
#[derive(Debug, Clone, PartialEq)]
pub struct JointMap {
    /// The two joints on x and y.
    pub joints: [usize; 2],
    /// The configuration the other joints hold (rad).
    pub at: Vec<f64>,
    /// Cell centres along x (rad or m).
    pub x: Vec<f64>,
    /// Cell centres along y.
    pub y: Vec<f64>,
    /// Cell (ix, iy) is `samples[iy * nx + ix]`; `None` where the analysis refused it
    /// (a numerically singular mass matrix).
    pub samples: Vec<Option<Sample>>,
}

/// Largest number of cells of one joint map.
pub const MAX_MAP_CELLS: usize = 1 << 22;

/// The centres of `cells` equal cells across joint `joint`'s range (rad or m): the axis of a
/// [`JointMap`]. Empty for a joint out of range.
#[must_use]
pub fn cell_centres(chain: &SerialChain, joint: usize, cells: usize) -> Vec<f64> {
    let Some(r) = chain.workspace().joint_ranges().get(joint) else {
        return Vec::new();
    };
    (0..cells)
        .map(|i| r.min + (i as f64 + 0.5) * (r.max - r.min) / cells as f64)
        .collect()
}

/// The map of a chain over a pair of joints.
///
/// # Errors
/// [`DesignError::Invalid`] naming `joints` for an index out of range or a repeated joint, or
/// `grid` for an empty or too large grid; the errors of checking `at`.
pub fn chain_map(
    chain: &SerialChain,
    joints: [usize; 2],
    at: Option<&[f64]>,
    resolution: [usize; 2],
) -> Result<JointMap, DesignError> {
    let n = chain.dof();
    if joints[0] >= n || joints[1] >= n || joints[0] == joints[1] {
        return Err(DesignError::Invalid {
            field: "joints".into(),
            reason: format!(
                "need two different joints numbered 1 to {n}, got {},{}",
                joints[0] + 1,
                joints[1] + 1
            ),
        });
    }
    let [nx, ny] = resolution;
    if nx == 0 || ny == 0 || nx.saturating_mul(ny) > MAX_MAP_CELLS {
        return Err(DesignError::Invalid {
            field: "grid".into(),
            reason: format!("{nx}x{ny}: need 1 to {MAX_MAP_CELLS} cells"),
        });
    }
    let at = match at {
        Some(q) => {
            chain.check_joint_vector("at", q, crate::model::planar::limits::ANGLE)?;
            q.to_vec()
        }
        None => chain.home().to_vec(),
    };
    let (x, y) = (
        cell_centres(chain, joints[0], nx),
        cell_centres(chain, joints[1], ny),
    );
    let cell = |tables: &mut ProductTables, k: usize| {
        let mut q = at.clone();
        q[joints[0]] = x[k % nx];
        q[joints[1]] = y[k / nx];
        chain_sample_in(chain, &q, tables).ok()
    };
    #[cfg(all(feature = "parallel", not(target_arch = "wasm32")))]
    let samples = {
        use rayon::prelude::*;
        (0..nx * ny)
            .into_par_iter()
            .map_init(ProductTables::default, cell)
            .collect()
    };
    #[cfg(not(all(feature = "parallel", not(target_arch = "wasm32"))))]
    let samples = {
        let mut tables = ProductTables::default();
        (0..nx * ny).map(|k| cell(&mut tables, k)).collect()
    };
    Ok(JointMap {
        joints,
        at,
        x,
        y,
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::presets::chain_preset;

    #[test]
    fn the_panda_summary_is_reproducible_and_its_error_shrinks_with_more_samples() {
        let chain = SerialChain::try_new(&chain_preset("franka-panda").unwrap()).unwrap();
        let a = chain_summary(&chain, 512, 1).unwrap();
        assert_eq!(a, chain_summary(&chain, 512, 1).unwrap());
        let b = chain_summary(&chain, 4096, 1).unwrap();
        assert!(b.standard_error[0] < a.standard_error[0], "{a:?} {b:?}");
        assert!((a.mean_iso_accel_zero - b.mean_iso_accel_zero).abs() < 4.0 * a.standard_error[0]);
    }

    #[test]
    fn a_joint_map_holds_the_other_joints_and_refuses_bad_axes() {
        let chain = SerialChain::try_new(&chain_preset("ur5").unwrap()).unwrap();
        let m = chain_map(&chain, [1, 2], None, [6, 5]).unwrap();
        assert_eq!((m.x.len(), m.y.len(), m.samples.len()), (6, 5, 30));
        let mut q = chain.home().to_vec();
        q[1] = m.x[4];
        q[2] = m.y[3];
        assert_eq!(
            m.samples[3 * 6 + 4],
            Some(chain_sample(&chain, &q).unwrap())
        );
        assert!(chain_map(&chain, [1, 1], None, [4, 4]).is_err());
        assert!(chain_map(&chain, [0, 6], None, [4, 4]).is_err());
    }
}
