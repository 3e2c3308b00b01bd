//! What an arm can still do with something in its hand: r0, rv and the isotropic force at
//! one configuration against the payload's mass, and the largest payload that keeps r0 at
//! or above a value.
//!
//! The payload keeps the design's shape: its centre of mass stays where the design puts
//! it (the tool point when the design has none) and its inertia scales with its mass (a
//! body of the same shape and density); a design without a payload sweeps a point mass.

use crate::analysis::figure::Sample;
use crate::analysis::kernel::chain_figures_in;
use crate::dynamics::chain::ProductTables;
use crate::error::DesignError;
use crate::model::body::{InertiaSpec, PayloadSpec, CHAIN_MASS};
use crate::model::document::AnyDesign;

/// The design's payload at `mass` (kg), of the design's shape (module docs).
#[must_use]
pub fn payload_of_mass(design: &AnyDesign, mass: f64) -> PayloadSpec {
    let shape = match design {
        AnyDesign::Planar(d) => d.payload,
        AnyDesign::Chain(d) => d.payload,
    };
    let Some(p) = shape else {
        return PayloadSpec {
            mass,
            com: [0.0; 3],
            inertia: InertiaSpec::default(),
        };
    };
    let k = if p.mass > 0.0 { mass / p.mass } else { 0.0 };
    PayloadSpec {
        mass,
        com: p.com,
        inertia: p.inertia.scaled(k),
    }
}

/// The design holding `payload`.
#[must_use]
pub fn with_payload(design: &AnyDesign, payload: PayloadSpec) -> AnyDesign {
    let mut d = design.clone();
    match &mut d {
        AnyDesign::Planar(p) => p.payload = Some(payload),
        AnyDesign::Chain(c) => c.payload = Some(payload),
    }
    d
}

/// The figures of `design` at `q` with the payload of `mass` (kg).
///
/// # Errors
/// The design's errors, a refused payload mass (field `payload.mass`) and the analysis's
/// errors at `q`.
pub fn figures_with_payload(
    design: &AnyDesign,
    q: &[f64],
    mass: f64,
    tables: &mut ProductTables,
) -> Result<Sample, DesignError> {
    let chain = with_payload(design, payload_of_mass(design, mass)).chain()?;
    chain_figures_in(&chain, q, tables)
}

/// r0, rv and the isotropic force at `q` for each payload mass of `masses`.
#[derive(Debug, Clone, PartialEq)]
pub struct PayloadCurve {
    /// The payload masses (kg).
    pub masses: Vec<f64>,
    /// Each mass's figures.
    pub samples: Vec<Sample>,
}

/// [`PayloadCurve`] of `design` at `q`.
///
/// # Errors
/// As [`figures_with_payload`], for the first mass that fails.
pub fn payload_curve(
    design: &AnyDesign,
    q: &[f64],
    masses: &[f64],
) -> Result<PayloadCurve, DesignError> {
    let mut tables = ProductTables::default();
    let samples = masses
        .iter()
        .map(|&m| figures_with_payload(design, q, m, &mut tables))
        .collect::<Result<_, _>>()?;
    Ok(PayloadCurve {
        masses: masses.to_vec(),
        samples,
    })
}

/// The answer of [`largest_payload`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LargestPayload {
    /// r0 is at least the value up to this mass (kg, to 1e-6 kg or 1e-9 relative) and
    /// below it just above.
    Mass(f64),
    /// Even without a payload r0 is below the value: r0 with none.
    NotEvenNone(f64),
    /// r0 stays at or above the value up to the largest mass a design may give
    /// ([`CHAIN_MASS`]'s upper end).
    Unbounded,
}

/// The largest payload mass (kg) at which r0 at `q` is still at least `r0_min` (m/s²): the
/// first crossing found by doubling from 1 kg, then bisection.
///
/// # Errors
/// As [`figures_with_payload`]; a non-finite or negative `r0_min` (field `r0_min`).
pub fn largest_payload(
    design: &AnyDesign,
    q: &[f64],
    r0_min: f64,
) -> Result<LargestPayload, DesignError> {
    crate::error::within(
        || "r0_min".into(),
        r0_min,
        crate::error::Bounds::new(0.0, f64::MAX),
    )?;
    let mut tables = ProductTables::default();
    let mut r0 = |m: f64| -> Result<f64, DesignError> {
        Ok(figures_with_payload(design, q, m, &mut tables)?.iso_accel_zero)
    };
    let none = r0(0.0)?;
    if none < r0_min {
        return Ok(LargestPayload::NotEvenNone(none));
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while r0(hi)? >= r0_min {
        lo = hi;
        hi *= 2.0;
        if hi > CHAIN_MASS.max {
            return Ok(if r0(CHAIN_MASS.max)? >= r0_min {
                LargestPayload::Unbounded
            } else {
                bisect(&mut r0, r0_min, lo, CHAIN_MASS.max)?
            });
        }
    }
    bisect(&mut r0, r0_min, lo, hi)
}

fn bisect(
    r0: &mut impl FnMut(f64) -> Result<f64, DesignError>,
    r0_min: f64,
    mut lo: f64,
    mut hi: f64,
) -> Result<LargestPayload, DesignError> {
    while hi - lo > 1e-6_f64.max(1e-9 * hi) {
        let mid = 0.5 * (lo + hi);
        if r0(mid)? >= r0_min {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(LargestPayload::Mass(lo))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PANDA_Q: [f64; 7] = [0.3, -0.6, 0.2, -2.1, 0.4, 1.9, 0.7];

    #[test]
    fn the_largest_payload_keeps_r0_and_a_gram_more_does_not() {
        let design = AnyDesign::preset("franka-panda").unwrap();
        let bare = payload_curve(&design, &PANDA_Q, &[0.0]).unwrap().samples[0].iso_accel_zero;
        let target = 0.5 * bare;
        let LargestPayload::Mass(m) = largest_payload(&design, &PANDA_Q, target).unwrap() else {
            panic!("a mass")
        };
        let curve = payload_curve(&design, &PANDA_Q, &[m, m + 1e-3]).unwrap();
        assert!(curve.samples[0].iso_accel_zero >= target);
        assert!(curve.samples[1].iso_accel_zero < target, "{m} kg");
        assert!(matches!(
            largest_payload(&design, &PANDA_Q, 2.0 * bare).unwrap(),
            LargestPayload::NotEvenNone(r) if r == bare
        ));
        assert!(largest_payload(&design, &PANDA_Q, f64::NAN).is_err());
    }

    #[test]
    fn the_sweep_keeps_the_designs_shape_and_starts_at_the_bare_arm() {
        let mut d = crate::model::chain_preset("ur5").unwrap();
        d.payload = Some(PayloadSpec {
            mass: 2.0,
            com: [0.0, 0.0, 0.05],
            inertia: InertiaSpec::principal(0.02, 0.02, 0.01),
        });
        let design = AnyDesign::Chain(d);
        let p = payload_of_mass(&design, 4.0);
        assert_eq!(
            (p.com, p.inertia.ixx, p.inertia.izz),
            ([0.0, 0.0, 0.05], 0.04, 0.02)
        );
        let q = [0.3, -1.0, 1.3, -1.2, 1.5, 0.4];
        let curve = payload_curve(&design, &q, &[0.0, 2.0]).unwrap();
        let mut without = design.clone();
        if let AnyDesign::Chain(c) = &mut without {
            c.payload = None;
        }
        let bare = crate::analysis::kernel::chain_figures(&without.chain().unwrap(), &q).unwrap();
        assert_eq!(curve.samples[0], bare);
        let held = crate::analysis::kernel::chain_figures(&design.chain().unwrap(), &q).unwrap();
        assert_eq!(curve.samples[1], held);
    }
}
