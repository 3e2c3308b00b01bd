//! The edit history of a design, for every arm: the valid design on display, the edit the
//! fields show (which the core may have refused, with why), undo and redo of valid designs
//! only, the gesture that makes a drag one step, and a revision that moves exactly when
//! the valid design changes (the caches of every panel key on it).
//!
//! A session validates a design first (into its arm or chain) and then records it here:
//! nothing in the history was ever refused.

use opspace::DesignError;

/// The history of one design document `D` (a planar [`opspace::Design`] or a chain's
/// [`opspace::model::JointsDesign`]).
#[derive(Debug, Clone)]
pub struct History<D> {
    valid: D,
    /// What the fields show: `valid`, or an edit the core refused.
    edited: D,
    /// Why `edited` is not `valid`, if it is not.
    error: Option<DesignError>,
    undo: Vec<D>,
    redo: Vec<D>,
    /// A field gesture is under way: its edits share one undo step.
    gesture: bool,
    revision: u64,
}

impl<D: Clone + PartialEq> History<D> {
    /// A history that starts at `valid`, with nothing to undo.
    #[must_use]
    pub fn new(valid: D) -> Self {
        Self {
            edited: valid.clone(),
            valid,
            error: None,
            undo: Vec::new(),
            redo: Vec::new(),
            gesture: false,
            revision: 0,
        }
    }

    /// The design on display (valid).
    #[must_use]
    pub fn valid(&self) -> &D {
        &self.valid
    }

    /// The design the fields show (may be one the core refused).
    #[must_use]
    pub fn edited(&self) -> &D {
        &self.edited
    }

    /// Why the edited design is not the one shown.
    #[must_use]
    pub fn error(&self) -> Option<&DesignError> {
        self.error.as_ref()
    }

    /// Whether there is a step to undo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// Whether there is a step to redo.
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// A field gesture (a drag) is under way.
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        self.gesture
    }

    /// Changes each time, and only when, the valid design does.
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.revision
    }

    /// The design an undo would show.
    #[must_use]
    pub fn undo_target(&self) -> Option<&D> {
        self.undo.last()
    }

    /// The design a redo would show.
    #[must_use]
    pub fn redo_target(&self) -> Option<&D> {
        self.redo.last()
    }

    /// A field edit the core refused: the fields keep it and say why; the valid design
    /// stays.
    pub fn refuse(&mut self, edited: D, why: DesignError) {
        self.edited = edited;
        self.error = Some(why);
    }

    /// A valid field edit: the first of a gesture opens an undo step, the rest join it.
    pub fn gesture_step(&mut self, design: D) {
        if !self.gesture && design != self.valid {
            self.push_undo();
        }
        self.gesture = true;
        self.show(design);
    }

    /// Ends the gesture, if one is under way.
    pub fn end_gesture(&mut self) {
        self.gesture = false;
    }

    /// A valid design as one undo step of its own (an import, a preset, Apply); nothing
    /// is recorded when it is the design shown.
    pub fn commit(&mut self, design: D) {
        self.gesture = false;
        if design != self.valid {
            self.push_undo();
        }
        self.show(design);
    }

    /// Shows a valid design without an undo step (the optimizer's iterates).
    pub fn show(&mut self, design: D) {
        if design != self.valid {
            self.revision += 1;
        }
        self.edited = design.clone();
        self.valid = design;
        self.error = None;
    }

    /// Starts again from `design` with an empty history (the chain's joints changed).
    pub fn restart(&mut self, design: D) {
        self.undo.clear();
        self.redo.clear();
        self.gesture = false;
        self.show(design);
    }

    /// Back one step (`back`) or forward one; whether there was one.
    pub fn step(&mut self, back: bool) -> bool {
        self.gesture = false;
        let (from, to) = if back {
            (&mut self.undo, &mut self.redo)
        } else {
            (&mut self.redo, &mut self.undo)
        };
        let Some(design) = from.pop() else {
            return false;
        };
        to.push(self.valid.clone());
        self.show(design);
        true
    }

    fn push_undo(&mut self) {
        self.undo.push(self.valid.clone());
        self.redo.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused() -> DesignError {
        DesignError::Invalid {
            field: "x".into(),
            reason: "test".to_owned(),
        }
    }

    #[test]
    fn a_gesture_is_one_step_and_the_revision_moves_only_on_a_change() {
        let mut h = History::new(1);
        h.gesture_step(2);
        h.gesture_step(3);
        h.end_gesture();
        assert_eq!((*h.valid(), h.revision()), (3, 2));
        h.commit(3);
        assert_eq!(h.revision(), 2, "the same design again changes nothing");
        assert!(h.step(true));
        assert_eq!(*h.valid(), 1, "one undo takes back the whole gesture");
        assert!(!h.can_undo() && h.can_redo());
        assert!(h.step(false));
        assert_eq!(*h.valid(), 3);
        h.refuse(-1, refused());
        assert_eq!((*h.edited(), *h.valid()), (-1, 3));
        assert!(h.error().is_some());
        h.commit(4);
        assert_eq!(h.error(), None);
        assert_eq!(h.undo_target(), Some(&3));
        assert!(!h.can_redo(), "a new step drops the redo branch");
        h.show(5);
        assert_eq!(h.undo_target(), Some(&3), "a shown design is no step");
        h.restart(6);
        assert!(!h.can_undo() && !h.step(true));
        assert_eq!(
            h.revision(),
            7,
            "two steps, undo, redo, commit, show, restart"
        );
    }
}
