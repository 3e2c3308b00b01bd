//! The figures at the configuration, for every arm (a planar one on its chain in the plane,
//! a robot's chain): every figure of the heatmaps' list, the ellipsoid's smallest semi-axis
//! beside r0, the available torques and what limits them, with the pinned reference's
//! column where one is pinned.

use opspace::dynamics::chain::Kinematics;
use opspace::{Analysis, Figure, Sample};

use crate::draw::fmt;
use crate::placed::Placed;

/// The pinned reference as the metrics compare with it.
pub struct Compared<'a> {
    /// The reference's name.
    pub name: &'a str,
    /// The reference where it is placed.
    pub placed: &'a Placed,
    /// It is at the configuration shown (else at the middle of its own joint ranges).
    pub same_q: bool,
}

/// A figure's label for a task of `m` coordinates: a task with angles beyond (x, y, z)
/// weighs them by eq. 20's w, and its accelerations read in weighted m/s².
fn label(figure: Figure, m: usize) -> String {
    if m > 3 && figure.unit() == "m/s²" {
        format!("{} (weighted m/s²)", figure.symbol())
    } else {
        figure.label()
    }
}

/// A figure's value as the grid shows it, from the analysis `a` and its figures `s`: Ev
/// has no figures at a singular configuration.
fn value(a: &Analysis<Kinematics>, s: &Sample, figure: Figure) -> String {
    match figure {
        Figure::NormEMaxSpeed | Figure::CondEMaxSpeed if a.transmission_max_speed.is_none() => {
            "singular".to_owned()
        }
        // The cost reads in hundredths of s²/m: two decimals would round it away.
        Figure::LocalCost => format!("{:.4}", s.local_cost),
        _ => fmt(figure.of(s)),
    }
}

/// What limits the acceleration sets: the saturated joints, else the joint with the least
/// share of its peak torque left (joints from 1).
fn limits(a: &Analysis<Kinematics>) -> String {
    let mut out: Vec<String> = a
        .gamma_zero
        .saturated
        .iter()
        .map(|j| format!("joint {} saturated at rest", j + 1))
        .collect();
    match &a.gamma_max_speed {
        Some(g) => out.extend(
            g.saturated
                .iter()
                .map(|j| format!("joint {} saturated at max speed", j + 1)),
        ),
        None => out.push("singular configuration".to_owned()),
    }
    if out.is_empty() {
        if let Some(j) = a.gamma_zero.least_margin(&a.limits_zero) {
            out.push(format!("joint {} has the least margin", j + 1));
        }
    }
    out.join("; ")
}

/// Draws the figures of `shown` at its configuration, beside `reference`'s.
pub fn metrics_ui(ui: &mut egui::Ui, shown: &Placed, reference: Option<&Compared<'_>>) {
    let Some(a) = shown.analysis() else {
        ui.colored_label(
            crate::draw::palette::ERROR,
            shown
                .analysis_error()
                .map_or_else(|| "no analysis".to_owned(), ToString::to_string),
        );
        return;
    };
    let m = shown.chain().task_dim();
    let r = reference.and_then(|c| c.placed.analysis());
    if let Some(c) = reference {
        let at = if c.same_q {
            "at the same configuration"
        } else {
            "at the middle of its joint ranges (its joints differ)"
        };
        ui.label(format!("reference: {} {at}", c.name));
    }
    let compared = reference.is_some();
    egui::Grid::new("metrics").striped(true).show(ui, |ui| {
        let mut row = |name: &str, own: String, other: Option<String>| {
            ui.label(name);
            ui.label(own);
            if compared {
                ui.label(other.unwrap_or_default());
            }
            ui.end_row();
        };
        if compared {
            row("", "shown".to_owned(), Some("reference".to_owned()));
        }
        row(
            "joints n",
            shown.chain().dof().to_string(),
            reference
                .as_ref()
                .map(|c| c.placed.chain().dof().to_string()),
        );
        row("task coordinates m", m.to_string(), None);
        let (own, other) = (Sample::from(a), r.map(|r| (r, Sample::from(r))));
        for figure in Figure::ALL {
            row(
                &label(figure, m),
                value(a, &own, figure),
                other.as_ref().map(|(r, s)| value(r, s, figure)),
            );
        }
        // What the paper argues against, beside r0: the ellipsoid's smallest semi-axis.
        if let Some(s) = shown.measures().and_then(|m| m.sigma_min_zero()) {
            let units = if m > 3 { "weighted m/s²" } else { "m/s²" };
            row(
                &format!("σ_min(E0), the ellipsoid's ({units})"),
                fmt(s),
                None,
            );
            if s > 0.0 {
                row(
                    "r0 / σ_min (1 to √n)",
                    fmt(a.iso_accel_zero.radius / s),
                    None,
                );
            }
        }
    });
    // The per-joint lists below the grid, wrapped to the panel: a 7-joint list in a grid
    // cell would widen the panel over the view.
    let list = |g: &[f64]| g.iter().map(|v| fmt(*v)).collect::<Vec<_>>().join(", ");
    ui.label(format!("γ0 (N·m): {}", list(&a.gamma_zero.gamma)));
    let gv = a
        .gamma_max_speed
        .as_ref()
        .map_or("singular".to_owned(), |g| list(&g.gamma));
    ui.label(format!("γv (N·m): {gv}"));
    ui.label(format!("limits: {}", limits(a)));
    if let Some(r) = r {
        ui.label(format!("the reference's limits: {}", limits(r)));
    }
}
