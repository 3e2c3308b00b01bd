//! Typed errors for everything a user can get wrong.

/// What is wrong with a design, a configuration or a request.
///
/// Every variant names the offending field with a path such as `links[1].mass`
/// so that a user can find it in the file or the panel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DesignError {
    /// The text is not a well-formed design file (syntax, unknown or missing field, wrong type).
    #[error("{field}: {message}")]
    Parse {
        /// Path of the field where parsing stopped (`.` for the document itself).
        field: String,
        /// What the parser said.
        message: String,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{field}: must be a finite number, got {}", Num(*.value))]
    NotFinite {
        /// Path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A value that must be strictly positive is not.
    #[error("{field}: must be positive, got {}", Num(*.value))]
    NonPositive {
        /// Path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// A value that must not be negative is.
    #[error("{field}: must not be negative, got {}", Num(*.value))]
    Negative {
        /// Path of the field.
        field: String,
        /// The value given.
        value: f64,
    },
    /// The torque an actuator delivers at its maximum speed exceeds its peak torque.
    #[error("{field}: {} N·m exceeds the peak torque {} N·m", Num(*.torque_at_max_speed), Num(*.peak_torque))]
    TorqueAboveStall {
        /// Path of the field.
        field: String,
        /// Torque at max speed (N·m).
        torque_at_max_speed: f64,
        /// Peak torque (N·m).
        peak_torque: f64,
    },
    /// The arm has too few or too many links.
    #[error("links: an arm needs 1 to {max} links, got {count}")]
    LinkCount {
        /// Number of links given.
        count: usize,
        /// Largest number supported.
        max: usize,
    },
    /// A list has the wrong number of entries (one per joint expected).
    #[error("{field}: expected {expected} values (one per joint), got {found}")]
    Length {
        /// Path of the field or argument.
        field: String,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// An interval whose lower end is not below its upper end.
    #[error("{field}: lower bound {} must be below upper bound {}", Num(*.min), Num(*.max))]
    EmptyRange {
        /// Path of the field.
        field: String,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// A value outside the range the model supports.
    #[error("{field}: {} is outside the supported range [{}, {}]", Num(*.value), Num(*.min), Num(*.max))]
    OutOfRange {
        /// Path of the field.
        field: String,
        /// The value given.
        value: f64,
        /// Smallest allowed value.
        min: f64,
        /// Largest allowed value.
        max: f64,
    },
    /// Constraints that no design can satisfy.
    #[error("{field}: infeasible: {reason}")]
    Infeasible {
        /// Path of the constraint.
        field: String,
        /// Why no design satisfies it.
        reason: String,
    },
    /// A value that breaks a rule other than a range (the reason says which).
    #[error("{field}: {reason}")]
    Invalid {
        /// Path of the field.
        field: String,
        /// What is wrong.
        reason: String,
    },
    /// A derived quantity that is not finite in double precision: the design's numbers
    /// are beyond what the model can represent (the limits of `docs/design-file.md` keep
    /// a validated design clear of this; it is the guard behind them).
    #[error("{field}: {quantity} is not finite in double precision")]
    Overflow {
        /// Path of the field or argument the quantity derives from.
        field: String,
        /// The quantity (for example `E = J A⁻¹`).
        quantity: String,
    },
    /// A request the model cannot serve for this arm (for example Cartesian sampling for n ≠ 2).
    #[error("{field}: {reason}")]
    Unsupported {
        /// Path of the field or argument.
        field: String,
        /// Why.
        reason: String,
    },
}

/// Matches `$error` on every variant that names its field, binding it to `$field` for
/// `$named`, and on the link count for `$count`: one list of the variants for reading and
/// for renaming the field.
macro_rules! match_field {
    ($error:expr, $field:ident => $named:expr, $count:expr) => {
        match $error {
            DesignError::Parse { field: $field, .. }
            | DesignError::NotFinite { field: $field, .. }
            | DesignError::NonPositive { field: $field, .. }
            | DesignError::Negative { field: $field, .. }
            | DesignError::TorqueAboveStall { field: $field, .. }
            | DesignError::Length { field: $field, .. }
            | DesignError::EmptyRange { field: $field, .. }
            | DesignError::OutOfRange { field: $field, .. }
            | DesignError::Infeasible { field: $field, .. }
            | DesignError::Invalid { field: $field, .. }
            | DesignError::Overflow { field: $field, .. }
            | DesignError::Unsupported { field: $field, .. } => $named,
            DesignError::LinkCount { .. } => $count,
        }
    };
}

impl DesignError {
    /// The path of the field this error is about.
    #[must_use]
    pub fn field(&self) -> &str {
        match_field!(self, field => field, "links")
    }

    /// The same error about `field` instead: a shell names its own input where the core
    /// names the design's (the CLI's `--torque-budget` for `constraints.torque_budget`).
    /// An error about the link count has no field to rename and is kept.
    #[must_use]
    pub fn with_field(mut self, name: &str) -> Self {
        match_field!(&mut self, field => name.clone_into(field), ());
        self
    }

    /// What is wrong, without the field it is about (the message after `field: `).
    #[must_use]
    pub fn detail(&self) -> String {
        let whole = self.to_string();
        let prefix = format!("{}: ", self.field());
        whole.strip_prefix(&prefix).unwrap_or(&whole).to_owned()
    }

    /// The link (0-based) the error is about and the field within it, from a path
    /// `links[i].field` (`links[1].actuator.peak_torque` gives `(1, "actuator.peak_torque")`,
    /// `links[0].com[1]` gives `(0, "com[1]")`); `None` for an error about no one link.
    #[must_use]
    pub fn link_field(&self) -> Option<(usize, &str)> {
        let rest = self.field().strip_prefix("links[")?;
        let (index, rest) = rest.split_once(']')?;
        let index = index.parse().ok()?;
        // A path may carry a note after a space: `links[0].inertia (about the joint, …)`.
        let field = rest.strip_prefix('.').unwrap_or(rest);
        Some((index, field.split(' ').next().unwrap_or(field)))
    }
}

/// A number as a message shows it: plain when moderate (`0.25`, `500`), in exponent form
/// when very large or small (`1e15`, `5e-324`), so that no message prints 300 digits.
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

/// Text made one line: control characters (a newline inside an unknown key) escaped.
fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// A [`DesignError::Parse`] at `path` inside the document `root` (`design`,
/// `constraints`): the path alone for a design (`links[0].mass`), prefixed for others
/// (`constraints.torque_bounds`), the root itself where the path is empty; the message
/// on one line.
pub(crate) fn parse_error(root: &str, prefixed: bool, path: &str, message: &str) -> DesignError {
    let path = one_line(path);
    let field = match (path.as_str(), prefixed) {
        ("" | ".", _) => root.to_owned(),
        (p, true) => format!("{root}.{p}"),
        (p, false) => p.to_owned(),
    };
    DesignError::Parse {
        field,
        message: one_line(message),
    }
}

/// `x ≤ limit`, and false when `x` is NaN (so that `!at_most(x, limit)` refuses NaN).
#[must_use]
#[inline]
pub(crate) fn at_most(x: f64, limit: f64) -> bool {
    x <= limit
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: impl FnOnce() -> String, value: f64) -> Result<f64, DesignError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DesignError::NotFinite {
            field: field(),
            value,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: impl Fn() -> String, value: f64) -> Result<f64, DesignError> {
    finite(&field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(DesignError::NonPositive {
            field: field(),
            value,
        })
    }
}

/// The closed interval `[min, max]` a validated value must lie in (the unit is the
/// value's own).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest allowed value.
    pub min: f64,
    /// Largest allowed value.
    pub max: f64,
}

impl Bounds {
    /// `[min, max]`.
    #[must_use]
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// Whether `value` lies in the interval (false for NaN).
    #[must_use]
    pub fn contains(&self, value: f64) -> bool {
        (self.min..=self.max).contains(&value)
    }
}

/// Checks that `value` is finite and in `bounds`.
pub(crate) fn within(
    field: impl Fn() -> String,
    value: f64,
    bounds: Bounds,
) -> Result<f64, DesignError> {
    let Bounds { min, max } = bounds;
    finite(&field, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(DesignError::OutOfRange {
            field: field(),
            value,
            min,
            max,
        })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(field: impl Fn() -> String, value: f64) -> Result<f64, DesignError> {
    finite(&field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(DesignError::Negative {
            field: field(),
            value,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_renamed_error_names_the_new_field_and_keeps_what_is_wrong() {
        let e = DesignError::NonPositive {
            field: "constraints.torque_budget".to_owned(),
            value: -1.0,
        };
        let renamed = e.clone().with_field("--torque-budget");
        assert_eq!(renamed.field(), "--torque-budget");
        assert_eq!(renamed.detail(), e.detail());
        assert_eq!(
            renamed.to_string(),
            format!("--torque-budget: {}", e.detail())
        );
        assert!(!e.detail().starts_with("constraints"));
    }

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(Num(0.25).to_string(), "0.25");
        assert_eq!(Num(500.0).to_string(), "500");
        assert_eq!(Num(1e15).to_string(), "1e15");
        assert_eq!(Num(f64::MAX).to_string(), "1.7976931348623157e308");
        assert_eq!(Num(5e-324).to_string(), "5e-324");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
        assert_eq!(Num(-2.5e-9).to_string(), "-2.5e-9");
    }

    #[test]
    fn link_field_reads_the_path() {
        let e = |field: &str| DesignError::NotFinite {
            field: field.to_owned(),
            value: f64::NAN,
        };
        assert_eq!(
            e("links[1].actuator.peak_torque").link_field(),
            Some((1, "actuator.peak_torque"))
        );
        assert_eq!(e("links[0].com[1]").link_field(), Some((0, "com[1]")));
        assert_eq!(
            e("links[3].inertia (about the joint, I + m·|com|²)").link_field(),
            Some((3, "inertia"))
        );
        assert_eq!(e("links[2]").link_field(), Some((2, "")));
        assert_eq!(e("gravity").link_field(), None);
        assert_eq!(e("links[x].mass").link_field(), None);
        let count = DesignError::LinkCount { count: 9, max: 8 };
        assert_eq!(count.link_field(), None);
    }
}
