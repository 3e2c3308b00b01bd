//! The session of a planar arm: the design being edited, the last valid design and its
//! arm, the arm placed at the configuration (its chain in the plane and the one analysis of
//! every arm, [`Placed`]), the pinned reference and the undo history. [`Session::apply`]
//! is the only way any of them changes; panels describe what they want as an [`Edit`].

use opspace::measures::Measures;
use opspace::spatial::dynamics::Kinematics;
use opspace::spatial::planar::chain_of;
use opspace::spatial::SerialChain;
use opspace::{preset, preset_home, Analysis, Arm, Design, DesignError};

use crate::history::History;
use crate::placed::{Pinned, Placed};

/// A change to the session, as a panel asks for it.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum Edit {
    /// The design panel's fields changed: the whole edited design. The edits of one
    /// gesture (a slider drag, frames in a row) make one undo step.
    Fields(Design),
    /// A frame without a field change: the gesture, if any, is over.
    EndGesture,
    /// A new design (an import, a load, the optimizer's result): one undo step.
    Replace(Design),
    /// A built-in design at its home configuration: one undo step.
    Preset(&'static str),
    /// Back one step.
    Undo,
    /// Forward one step.
    Redo,
    /// Show a design without an undo step: the optimizer's iterates, and the start
    /// restored when a run is discarded.
    Show(Design),
    /// The configuration (rad).
    SetQ(Vec<f64>),
    /// Pin a design for comparison, or unpin.
    Pin(Option<Design>),
}

/// The session. It always holds a valid design and its arm.
#[derive(Debug, Clone)]
pub struct Session {
    /// The design, the field edit and the undo history.
    history: History<Design>,
    arm: Arm,
    /// The arm's chain at q, and what the views draw of it.
    placed: Placed,
    reference: Option<Pinned<Design>>,
    /// The reference's arm (its two-link summary is the paper's Cartesian one).
    reference_arm: Option<Arm>,
    /// Counts the pins: the summary's key for the reference.
    reference_revision: u64,
}

impl Session {
    /// A session on `design` at `q` (fitted to the arm as every arm's is: see
    /// [`crate::placed::fit_q`]).
    ///
    /// # Errors
    /// The design's [`DesignError`]; nothing is created then. A reference the core refuses
    /// is dropped (and logged), the design kept.
    pub fn new(
        design: Design,
        q: Vec<f64>,
        reference: Option<Design>,
    ) -> Result<Self, DesignError> {
        let (arm, chain) = build(&design)?;
        let mut s = Self {
            history: History::new(design),
            arm,
            placed: Placed::new(chain, q),
            reference: None,
            reference_arm: None,
            reference_revision: 0,
        };
        // A kept reference this version refuses costs the reference, not the design.
        if let Err(e) = s.pin(reference) {
            log::warn!("pinned reference dropped: {e}");
        }
        Ok(s)
    }

    /// The design on display (valid).
    #[must_use]
    pub fn design(&self) -> &Design {
        self.history.valid()
    }

    /// The design the fields show (may be invalid while the user edits).
    #[must_use]
    pub fn edited(&self) -> &Design {
        self.history.edited()
    }

    /// The arm of [`Session::design`].
    #[must_use]
    pub fn arm(&self) -> &Arm {
        &self.arm
    }

    /// The configuration (rad), one angle per joint.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        self.placed.q()
    }

    /// The analysis at [`Session::q`], `None` where the core refuses the configuration.
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis<Kinematics>> {
        self.placed.analysis()
    }

    /// The arm's chain at q, and what the views draw of it there.
    #[must_use]
    pub fn placed(&self) -> &Placed {
        &self.placed
    }

    /// Why the edited design is not the one shown.
    #[must_use]
    pub fn error(&self) -> Option<&DesignError> {
        self.history.error()
    }

    /// The design pinned for comparison.
    #[must_use]
    pub fn reference(&self) -> Option<&Design> {
        self.reference.as_ref().map(Pinned::design)
    }

    /// The pinned reference's arm.
    #[must_use]
    pub fn reference_arm(&self) -> Option<&Arm> {
        self.reference_arm.as_ref()
    }

    /// Changes with every pin and unpin.
    #[must_use]
    pub fn reference_revision(&self) -> u64 {
        self.reference_revision
    }

    /// The pinned reference placed beside the design (at the same q where it has as many
    /// joints).
    #[must_use]
    pub fn pinned(&self) -> Option<&Pinned<Design>> {
        self.reference.as_ref()
    }

    /// Whether there is a step to undo / to redo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// See [`Session::can_undo`].
    #[must_use]
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// A field gesture (a drag) is under way.
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        self.history.in_gesture()
    }

    /// Changes each time the valid design does.
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.history.revision()
    }

    /// Carries out `edit`.
    ///
    /// # Errors
    /// The [`DesignError`] of a refused design (kept as [`Session::error`] for a field
    /// edit); the valid design, its arm and q are then unchanged.
    pub fn apply(&mut self, edit: Edit) -> Result<(), DesignError> {
        match edit {
            Edit::Fields(design) => {
                if &design == self.history.edited() {
                    return Ok(());
                }
                match build(&design) {
                    Ok(built) => {
                        self.history.gesture_step(design);
                        self.take_arm(built);
                    }
                    Err(e) => {
                        self.history.refuse(design, e.clone());
                        return Err(e);
                    }
                }
            }
            Edit::EndGesture => self.history.end_gesture(),
            Edit::Replace(design) => self.replace(design)?,
            Edit::Preset(name) => {
                let design = preset(name).ok_or_else(|| unknown_preset(name))?;
                self.replace(design)?;
                if let Some(q) = preset_home(name) {
                    self.place(q);
                }
            }
            Edit::Undo => self.step(true),
            Edit::Redo => self.step(false),
            Edit::Show(design) => {
                let built = build(&design)?;
                self.history.show(design);
                self.take_arm(built);
            }
            Edit::SetQ(q) => {
                self.arm
                    .check_joint_vector("q", &q, opspace::design::limits::ANGLE)?;
                self.place(q);
            }
            Edit::Pin(reference) => self.pin(reference)?,
        }
        Ok(())
    }

    fn replace(&mut self, design: Design) -> Result<(), DesignError> {
        let built = build(&design)?;
        self.history.commit(design);
        self.take_arm(built);
        Ok(())
    }

    /// Undo (`back`) or redo. The history holds valid designs only.
    fn step(&mut self, back: bool) {
        self.history.end_gesture();
        let target = if back {
            self.history.undo_target()
        } else {
            self.history.redo_target()
        };
        let Some(design) = target else { return };
        match build(design) {
            Ok(built) => {
                self.history.step(back);
                self.take_arm(built);
            }
            // Unreachable: only valid designs enter the history. Say so rather than lose it.
            Err(e) => log::error!("undo history held an invalid design: {e}"),
        }
    }

    /// The arm of the design the history now shows, at q as far as it fits.
    fn take_arm(&mut self, (arm, chain): (Arm, SerialChain)) {
        self.placed.rechain(chain);
        self.arm = arm;
        if let Some(r) = self.reference.as_mut() {
            r.follow(self.placed.q());
        }
    }

    /// Moves the arm, and the reference with it, to `q`.
    fn place(&mut self, q: Vec<f64>) {
        self.placed.place(q);
        if let Some(r) = self.reference.as_mut() {
            r.follow(self.placed.q());
        }
    }

    /// Pins `reference` at the session's q, or unpins.
    fn pin(&mut self, reference: Option<Design>) -> Result<(), DesignError> {
        let (pinned, arm) = match reference {
            Some(d) => {
                let (arm, chain) = build(&d)?;
                (Some(Pinned::new(d, chain, self.placed.q())), Some(arm))
            }
            None => (None, None),
        };
        self.reference = pinned;
        self.reference_arm = arm;
        self.reference_revision += 1;
        Ok(())
    }

    /// The ellipsoids and the force polytope at [`Session::q`].
    #[must_use]
    pub fn measures(&self) -> Option<&Measures> {
        self.placed.measures()
    }
}

/// A planar design's arm and its chain in the plane, or why there is none.
fn build(design: &Design) -> Result<(Arm, SerialChain), DesignError> {
    let arm = Arm::try_new(design)?;
    let chain = chain_of(&arm)?;
    Ok((arm, chain))
}

fn unknown_preset(name: &str) -> DesignError {
    DesignError::Unsupported {
        field: "preset".to_owned(),
        reason: format!("unknown preset {name:?}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn session() -> Session {
        let d = preset("khatib-burdick-1986-initial").unwrap();
        Session::new(d, vec![0.3, 1.2], None).unwrap()
    }

    #[test]
    fn a_gesture_is_one_undo_step_and_a_refused_edit_keeps_the_valid_design() {
        let mut s = session();
        let start = s.design().clone();
        for torque in [210.0, 220.0, 230.0] {
            let mut d = s.edited().clone();
            d.links[1].actuator.peak_torque = torque;
            s.apply(Edit::Fields(d)).unwrap();
        }
        s.apply(Edit::EndGesture).unwrap();
        assert_eq!(s.design().links[1].actuator.peak_torque, 230.0);
        let mut bad = s.edited().clone();
        bad.links[0].mass = -1.0;
        let e = s.apply(Edit::Fields(bad.clone())).unwrap_err();
        assert_eq!(e.field(), "links[0].mass");
        assert_eq!(s.edited(), &bad);
        assert_eq!(s.design().links[0].mass, start.links[0].mass);
        assert_eq!(s.error(), Some(&e));
        s.apply(Edit::Undo).unwrap();
        assert_eq!(s.design(), &start, "one step undoes the whole drag");
        assert_eq!(s.error(), None);
        assert!(!s.can_undo() && s.can_redo());
        s.apply(Edit::Redo).unwrap();
        assert_eq!(s.design().links[1].actuator.peak_torque, 230.0);
    }

    #[test]
    fn shown_iterates_leave_the_history_alone_and_presets_open_at_home() {
        let mut s = session();
        let r = s.revision();
        let mut d = s.design().clone();
        d.links[0].length = 0.6;
        s.apply(Edit::Show(d.clone())).unwrap();
        assert_eq!(s.design(), &d);
        assert!(!s.can_undo());
        assert!(s.revision() > r);
        s.apply(Edit::Preset("planar-3r-orientation")).unwrap();
        assert_eq!(
            s.q(),
            preset_home("planar-3r-orientation").unwrap().as_slice()
        );
        assert!(s.analysis().is_some());
        assert!(s.apply(Edit::Preset("nope")).is_err());
        let mut bad = s.design().clone();
        bad.gravity = f64::NAN;
        let before = s.design().clone();
        assert!(s.apply(Edit::Replace(bad)).is_err());
        assert_eq!(s.design(), &before);
        // A configuration that is not one is refused, as for every arm, and nothing moves.
        assert!(s.apply(Edit::SetQ(vec![f64::NAN, 0.0, 0.0])).is_err());
        assert!(s.apply(Edit::SetQ(vec![0.1, 0.2])).is_err());
        assert_eq!(
            s.q(),
            preset_home("planar-3r-orientation").unwrap().as_slice()
        );
    }
}
