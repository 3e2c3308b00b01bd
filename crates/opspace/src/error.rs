//! Typed errors for everything a user can get wrong, and the path of the field each is
//! about.

use std::fmt;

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
        field: FieldPath,
        /// What the parser said.
        message: String,
    },
    /// A value that must be finite is NaN or infinite.
    #[error("{field}: must be a finite number, got {}", Num(*.value))]
    NotFinite {
        /// Path of the field.
        field: FieldPath,
        /// The value given.
        value: f64,
    },
    /// A value that must be strictly positive is not.
    #[error("{field}: must be positive, got {}", Num(*.value))]
    NonPositive {
        /// Path of the field.
        field: FieldPath,
        /// The value given.
        value: f64,
    },
    /// A value that must not be negative is.
    #[error("{field}: must not be negative, got {}", Num(*.value))]
    Negative {
        /// Path of the field.
        field: FieldPath,
        /// The value given.
        value: f64,
    },
    /// The torque an actuator delivers at its maximum speed exceeds its peak torque.
    #[error("{field}: {} N·m exceeds the peak torque {} N·m", Num(*.torque_at_max_speed), Num(*.peak_torque))]
    TorqueAboveStall {
        /// Path of the field.
        field: FieldPath,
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
        field: FieldPath,
        /// Entries expected.
        expected: usize,
        /// Entries given.
        found: usize,
    },
    /// An interval whose lower end is not below its upper end.
    #[error("{field}: lower bound {} must be below upper bound {}", Num(*.min), Num(*.max))]
    EmptyRange {
        /// Path of the field.
        field: FieldPath,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
    },
    /// A value outside the range the model supports.
    #[error("{field}: {} is outside the supported range [{}, {}]", Num(*.value), Num(*.min), Num(*.max))]
    OutOfRange {
        /// Path of the field.
        field: FieldPath,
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
        field: FieldPath,
        /// Why no design satisfies it.
        reason: String,
    },
    /// A value that breaks a rule other than a range (the reason says which).
    #[error("{field}: {reason}")]
    Invalid {
        /// Path of the field.
        field: FieldPath,
        /// What is wrong.
        reason: String,
    },
    /// A derived quantity that is not finite in double precision: the design's numbers
    /// are beyond what the model can represent (the limits of `docs/design-file.md` keep
    /// a validated design clear of this; it is the guard behind them).
    #[error("{field}: {quantity} is not finite in double precision")]
    Overflow {
        /// Path of the field or argument the quantity derives from.
        field: FieldPath,
        /// The quantity (for example `E = J A⁻¹`).
        quantity: String,
    },
    /// A request the model cannot serve for this arm (for example Cartesian sampling for n ≠ 2).
    #[error("{field}: {reason}")]
    Unsupported {
        /// Path of the field or argument.
        field: FieldPath,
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
    pub fn field(&self) -> &FieldPath {
        match_field!(self, field => field, &*LINKS)
    }

    /// The same error about `field` instead: a shell names its own input where the core
    /// names the design's (the CLI's `--torque-budget` for `constraints.torque_budget`).
    /// An error about the link count has no field to rename and is kept.
    #[must_use]
    pub fn with_field(mut self, name: impl Into<FieldPath>) -> Self {
        let name = name.into();
        match_field!(&mut self, field => *field = name, ());
        self
    }

    /// What is wrong, without the field it is about (the message after `field: `).
    #[must_use]
    pub fn detail(&self) -> String {
        let whole = self.to_string();
        let prefix = format!("{}: ", self.field());
        whole.strip_prefix(&prefix).unwrap_or(&whole).to_owned()
    }

    /// The link (0-based) the error is about and the path within it
    /// (`links[1].actuator.peak_torque` gives `(1, actuator.peak_torque)`); `None` for an
    /// error about no one link of a planar design.
    #[must_use]
    pub fn link_field(&self) -> Option<(usize, FieldPath)> {
        self.field().entry("links")
    }
}

/// The link count's field, for the one variant that has no path of its own.
static LINKS: std::sync::LazyLock<FieldPath> = std::sync::LazyLock::new(|| "links".into());

/// Where in a design file, a request or a command line a value lives:
/// `links[1].actuator.peak_torque`, `joints[1] (elbow).link (forearm).mass`,
/// `link panda_link3: mass`, `--torque-budget`.
/// Names in brackets are for the reader: `joints[1] (elbow)` is the path `joints[1]`.
///
/// A path is a list of steps that code builds and compares; its text is for people only,
/// and no code reads it back.
///
/// # Examples
/// ```
/// use opspace::error::FieldPath;
/// let path = FieldPath::from("links").index(1).key("actuator").key("peak_torque");
/// assert_eq!(path.to_string(), "links[1].actuator.peak_torque");
/// assert_eq!(path, FieldPath::from("links[1].actuator.peak_torque"));
/// assert_eq!(path.entry("links"), Some((1, FieldPath::from("actuator.peak_torque"))));
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct FieldPath(Vec<Step>);

/// One step of a [`FieldPath`]. A step is the same step whatever name it carries: the
/// name is for the reader (`joints[1] (elbow)` is `joints[1]`).
#[derive(Debug, Clone, Eq)]
#[non_exhaustive]
pub enum Step {
    /// A named field (`mass`) or a command-line argument (`--grid`), with the name the
    /// thing it holds carries in the file if any: `link (forearm)`.
    Key {
        /// The field's key.
        key: String,
        /// The name of what the field holds, shown in brackets.
        name: Option<String>,
    },
    /// An entry of a list (0-based, as the file counts), with the name the entry carries
    /// in the file if it has one: `joints[1] (elbow)`.
    Index {
        /// Position in the list.
        index: usize,
        /// The entry's own name (`elbow`), shown in brackets.
        name: Option<String>,
    },
    /// A URDF element by its kind and name: `link panda_link3`, `joint panda_joint2`.
    Element {
        /// `link` or `joint`.
        kind: &'static str,
        /// The element's name attribute.
        name: String,
    },
}

impl Step {
    /// A field's key with no name.
    fn key(key: &str) -> Self {
        Step::Key {
            key: key.to_owned(),
            name: None,
        }
    }
}

impl PartialEq for Step {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Step::Key { key: a, .. }, Step::Key { key: b, .. }) => a == b,
            (Step::Index { index: a, .. }, Step::Index { index: b, .. }) => a == b,
            (Step::Element { kind: a, name: m }, Step::Element { kind: b, name: n }) => {
                a == b && m == n
            }
            _ => false,
        }
    }
}

impl std::hash::Hash for Step {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        std::mem::discriminant(self).hash(state);
        match self {
            Step::Key { key, .. } => key.hash(state),
            Step::Index { index, .. } => index.hash(state),
            Step::Element { kind, name } => (kind, name).hash(state),
        }
    }
}

impl FieldPath {
    /// The empty path: the document itself.
    #[must_use]
    pub const fn root() -> Self {
        Self(Vec::new())
    }

    /// A URDF element, `link panda_link3`.
    #[must_use]
    pub fn element(kind: &'static str, name: &str) -> Self {
        Self(vec![Step::Element {
            kind,
            name: name.to_owned(),
        }])
    }

    /// This path followed by the field `name`; a path in code's form is its steps
    /// (`actuator.peak_torque`, `com[1]`).
    #[must_use]
    pub fn key(self, name: &str) -> Self {
        self.join(&FieldPath::from(name))
    }

    /// This path followed by entry `index` of its list.
    #[must_use]
    pub fn index(mut self, index: usize) -> Self {
        self.0.push(Step::Index { index, name: None });
        self
    }

    /// This path followed by entry `index` of its list, which the file calls `name` (an
    /// empty name is none).
    #[must_use]
    pub fn named_index(mut self, index: usize, name: &str) -> Self {
        let name = (!name.is_empty()).then(|| name.to_owned());
        self.0.push(Step::Index { index, name });
        self
    }

    /// This path with the name what its last step holds carries in the file
    /// (`link (forearm)`); an empty name adds nothing.
    #[must_use]
    pub fn named(mut self, name: &str) -> Self {
        if let (false, Some(Step::Key { name: n, .. } | Step::Index { name: n, .. })) =
            (name.is_empty(), self.0.last_mut())
        {
            *n = Some(name.to_owned());
        }
        self
    }

    /// This path followed by `rest`.
    #[must_use]
    pub fn join(mut self, rest: &FieldPath) -> Self {
        self.0.extend(rest.0.iter().cloned());
        self
    }

    /// Whether the path has no step (the document itself).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The steps, first to last.
    #[must_use]
    pub fn steps(&self) -> &[Step] {
        &self.0
    }

    /// Whether this path is `prefix` or lies inside it (`links[0].mass` inside `links[0]`).
    #[must_use]
    pub fn starts_with(&self, prefix: &FieldPath) -> bool {
        self.0.starts_with(&prefix.0)
    }

    /// The rest of the path after `prefix`, `None` when it does not start with it.
    #[must_use]
    pub fn strip_prefix(&self, prefix: &FieldPath) -> Option<FieldPath> {
        self.0
            .strip_prefix(prefix.0.as_slice())
            .map(|rest| FieldPath(rest.to_vec()))
    }

    /// The entry of list `list` that the path names and the path within it:
    /// `joints[1] (elbow).axis` gives `(1, axis)` for `joints`.
    #[must_use]
    pub fn entry(&self, list: &str) -> Option<(usize, FieldPath)> {
        match self.0.as_slice() {
            [Step::Key { key, .. }, Step::Index { index, .. }, rest @ ..] if key == list => {
                Some((*index, FieldPath(rest.to_vec())))
            }
            _ => None,
        }
    }

    /// The first step's key (`q` of `q[1]`), if it starts with one.
    #[must_use]
    pub fn first_key(&self) -> Option<&str> {
        match self.0.first() {
            Some(Step::Key { key, .. }) => Some(key),
            _ => None,
        }
    }

    /// The path with its first step's key replaced by `key` (`q[1]` as `--q[1]`).
    #[must_use]
    pub fn with_first_key(mut self, key: &str) -> Self {
        if let Some(Step::Key { key: k, .. }) = self.0.first_mut() {
            key.clone_into(k);
        }
        self
    }
}

/// A path as code writes it: keys joined by `.`, entries in brackets
/// (`links[0].com[1]`, `constraints.torque_budget`); text that is not of that form is one
/// key (`--torque-budget`).
impl From<&str> for FieldPath {
    fn from(text: &str) -> Self {
        let mut steps = Vec::new();
        if text.is_empty() || text == "." {
            return Self(steps);
        }
        for part in text.split('.') {
            let mut pieces = part.split('[');
            let key = pieces.next().unwrap_or_default();
            if !key.is_empty() {
                steps.push(Step::key(key));
            }
            for piece in pieces {
                match piece.strip_suffix(']').and_then(|i| i.parse().ok()) {
                    Some(index) => steps.push(Step::Index { index, name: None }),
                    None => return Self(vec![Step::key(text)]),
                }
            }
        }
        Self(steps)
    }
}

impl From<String> for FieldPath {
    fn from(text: String) -> Self {
        Self::from(text.as_str())
    }
}

/// The path is the one `other` writes in code's form.
impl PartialEq<str> for FieldPath {
    fn eq(&self, other: &str) -> bool {
        let path = FieldPath::from(other);
        self.0 == path.0
    }
}

impl PartialEq<&str> for FieldPath {
    fn eq(&self, other: &&str) -> bool {
        self == *other
    }
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut after_element = false;
        for (k, step) in self.0.iter().enumerate() {
            match step {
                Step::Key { key, name } => {
                    if after_element {
                        f.write_str(": ")?;
                    } else if k > 0 {
                        f.write_str(".")?;
                    }
                    // Names come from user files: a control character in one (a CR
                    // inside a URDF's name attribute) is escaped, so a message stays a line.
                    f.write_str(&one_line(key))?;
                    if let Some(name) = name {
                        write!(f, " ({})", one_line(name))?;
                    }
                    after_element = false;
                }
                Step::Index { index, name } => {
                    write!(f, "[{index}]")?;
                    if let Some(name) = name {
                        write!(f, " ({})", one_line(name))?;
                    }
                }
                Step::Element { kind, name } => {
                    if k > 0 {
                        f.write_str(".")?;
                    }
                    write!(f, "{kind} {}", one_line(name))?;
                    after_element = true;
                }
            }
        }
        if self.0.is_empty() {
            f.write_str(".")?;
        }
        Ok(())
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
pub(crate) fn one_line(text: &str) -> String {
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
pub(crate) fn parse_error(
    root: &str,
    prefixed: bool,
    path: Option<&serde_path_to_error::Path>,
    message: &str,
) -> DesignError {
    use serde_path_to_error::Segment;
    let segments: Vec<&Segment> = path.map(|p| p.iter().collect()).unwrap_or_default();
    let mut field = if prefixed || segments.is_empty() {
        FieldPath::from(root)
    } else {
        FieldPath::root()
    };
    for segment in segments {
        field = match segment {
            Segment::Seq { index } => field.index(*index),
            Segment::Map { key } => field.key(&one_line(key)),
            Segment::Enum { variant } => field.key(&one_line(variant)),
            // A key that could not be read (after a trailing comma, say): the message's
            // line and column place it.
            Segment::Unknown => field,
        };
    }
    if field.is_empty() {
        // An empty key (`"": 1`) names no field: the document itself.
        field = FieldPath::from(root);
    }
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
pub(crate) fn finite(field: impl FnOnce() -> FieldPath, value: f64) -> Result<f64, DesignError> {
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
pub(crate) fn positive(field: impl Fn() -> FieldPath, value: f64) -> Result<f64, DesignError> {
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
    field: impl Fn() -> FieldPath,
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
pub(crate) fn non_negative(field: impl Fn() -> FieldPath, value: f64) -> Result<f64, DesignError> {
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
            field: "constraints.torque_budget".into(),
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
        let e = |field: FieldPath| DesignError::NotFinite {
            field,
            value: f64::NAN,
        };
        let link = |i| FieldPath::from("links").index(i);
        assert_eq!(
            e(link(1).key("actuator").key("peak_torque")).link_field(),
            Some((1, FieldPath::from("actuator.peak_torque")))
        );
        assert_eq!(
            e(link(0).key("com").index(1)).link_field(),
            Some((0, FieldPath::from("com[1]")))
        );
        assert_eq!(e(link(2)).link_field(), Some((2, FieldPath::root())));
        assert_eq!(e("gravity".into()).link_field(), None);
        assert_eq!(e("joints[1].mass".into()).link_field(), None);
        let count = DesignError::LinkCount { count: 9, max: 8 };
        assert_eq!(count.link_field(), None);
        assert_eq!(count.field(), "links");
    }

    #[test]
    fn a_path_reads_as_the_file_names_it() {
        let joint = FieldPath::from("joints").named_index(1, "elbow");
        assert_eq!(
            joint
                .clone()
                .key("link")
                .named("forearm")
                .key("mass")
                .to_string(),
            "joints[1] (elbow).link (forearm).mass"
        );
        assert_eq!(
            FieldPath::element("link", "panda_link3")
                .key("mass")
                .to_string(),
            "link panda_link3: mass"
        );
        assert_eq!(
            FieldPath::element("joint", "j2")
                .key("origin xyz")
                .index(2)
                .to_string(),
            "joint j2: origin xyz[2]"
        );
        assert_eq!(FieldPath::root().to_string(), ".");
        assert_eq!(
            FieldPath::from("--torque-budget").to_string(),
            "--torque-budget"
        );
        // Code's form is the steps: the same path built either way is one path.
        assert_eq!(
            FieldPath::from("links[0].com[1]"),
            FieldPath::from("links").index(0).key("com").index(1)
        );
        // Text not of code's form is one key, never a guess at steps.
        assert_eq!(FieldPath::from("a[x]").steps(), &[Step::key("a[x]")]);
        // A name is for the reader: the entry is the same entry without it.
        assert_eq!(joint, FieldPath::from("joints[1]"));
        let inside = joint.clone().key("origin").key("xyz").index(2);
        assert!(inside.starts_with(&joint));
        assert!(!joint.starts_with(&inside));
        assert_eq!(
            inside.strip_prefix(&joint),
            Some(FieldPath::from("origin.xyz[2]"))
        );
    }
}
