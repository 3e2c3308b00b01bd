//! The session of every arm, planar or spatial: the design being edited (either form of
//! the design file), where it came from (a URDF keeps its text so that its tip link can be
//! picked again and Reset works), the last valid design and its chain placed at the
//! configuration ([`Placed`]), the pinned reference and one undo history.
//! [`Session::apply`] is the only way any of them changes; panels describe what they want
//! as an [`Edit`], and a refused edit leaves everything as it was and says why.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use opspace::analysis::measures::Measures;
use opspace::dynamics::chain::Kinematics;
use opspace::model::planar_chain::chain_of;
use opspace::model::presets::chain_preset_urdf;
use opspace::model::urdf::{import, link_names};
use opspace::model::{all_preset_names, any_preset_home, AnyDesign, SerialChain, ToolTask};
use opspace::{Analysis, Arm, Design, DesignError};

use crate::history::History;
pub use crate::placed::{Pinned, Placed};

/// A change to the session, as a panel asks for it.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum Edit {
    /// The design panel's fields changed: the whole edited design. The edits of one
    /// gesture (a slider drag, frames in a row) make one undo step.
    Fields(Box<AnyDesign>),
    /// A frame without a field change: the gesture, if any, is over.
    EndGesture,
    /// Another design for the same arm (the optimizer's result, a sweep's point): one undo
    /// step; a URDF's tip links and Reset still work.
    Replace(Box<AnyDesign>),
    /// A design opened from a file, a link or the import box: one undo step.
    Open(Box<AnyDesign>),
    /// A URDF's chain to the core's default tip, with the position task: one undo step.
    Urdf {
        /// The file's text.
        text: String,
        /// What the user called it (the panel names it).
        label: String,
    },
    /// A built-in design (planar or spatial) at its home configuration: one undo step.
    Preset(&'static str),
    /// The chain imported again to another tip link (a URDF's arm only): one undo step.
    Tip(String),
    /// The task of a chain in the `joints` form: position or pose, and the angular weight.
    Task(ToolTask),
    /// Back to the design as opened (the URDF's or the file's values): one undo step.
    Reset,
    /// Back one step.
    Undo,
    /// Forward one step.
    Redo,
    /// Show a design without an undo step: the optimizer's iterates, and the start
    /// restored when a run is discarded.
    Show(Box<AnyDesign>),
    /// The configuration (rad, m for prismatic joints).
    SetQ(Vec<f64>),
    /// Pin a design for comparison (a ghost in the arm view, a column in the metrics and
    /// the summary), or unpin.
    Pin(Option<Box<AnyDesign>>),
}

impl Edit {
    /// The fields' edit of `design`.
    pub fn fields(design: impl Into<AnyDesign>) -> Self {
        Self::Fields(Box::new(design.into()))
    }

    /// `design` for the same arm, as one undo step.
    pub fn replace(design: impl Into<AnyDesign>) -> Self {
        Self::Replace(Box::new(design.into()))
    }

    /// `design` shown without an undo step.
    pub fn show(design: impl Into<AnyDesign>) -> Self {
        Self::Show(Box::new(design.into()))
    }

    /// Pins `design`.
    pub fn pin(design: impl Into<AnyDesign>) -> Self {
        Self::Pin(Some(Box::new(design.into())))
    }
}

/// Where an arm came from, so that its tip links and Reset work again.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// A built-in design.
    Preset(&'static str),
    /// A URDF (its text, and what the user called it).
    Urdf {
        /// The file's text.
        text: String,
        /// Its name, for the panel.
        label: String,
    },
    /// A design file (either form), a link or the import box.
    Document,
}

/// An arm's origin: its source, the URDF's links and the tip, and the design as opened
/// (what Reset returns to). Every design in the history carries the origin of its arm, so
/// that undo after opening another robot returns to the last one, tip links and all.
#[derive(Debug)]
struct Origin {
    /// Tells origins apart (the panels of one arm reset when it changes).
    id: u64,
    source: Source,
    /// The URDF's links (empty unless the chain came from a URDF).
    links: Vec<String>,
    tip: Option<String>,
    original: AnyDesign,
}

impl Origin {
    /// The origin of `design`, opened from `source`, with a fresh id.
    fn new(
        source: Source,
        links: Vec<String>,
        tip: Option<String>,
        design: &AnyDesign,
    ) -> Arc<Self> {
        Arc::new(Self {
            id: next_origin(),
            source,
            links,
            tip,
            original: design.clone(),
        })
    }
}

/// The last origin id given out, by any session: ids tell arms apart across sessions too
/// (the explorer's panels reset when the id they belong to is not the arm shown).
static ORIGINS: AtomicU64 = AtomicU64::new(0);

/// A fresh origin id.
fn next_origin() -> u64 {
    ORIGINS.fetch_add(1, Ordering::Relaxed) + 1
}

/// A design in the history, with its arm's origin.
#[derive(Debug, Clone)]
struct Entry {
    design: AnyDesign,
    origin: Arc<Origin>,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.origin.id == other.origin.id && self.design == other.design
    }
}

/// A design's planar arm (for a planar design) and its chain, or why there are none.
type Built = (Option<Arm>, SerialChain);

/// The session as the explorer keeps it between runs (eframe's storage, the browser's
/// local storage): where the arm came from, so that its tip links and Reset still work,
/// and the design as edited, as its JSON (so that a kept design this version refuses is
/// said, not lost with the rest of the state).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Kept {
    /// A built-in design's name.
    pub preset: Option<String>,
    /// A URDF's text and what the user called it.
    pub urdf: Option<[String; 2]>,
    /// The tip link of a URDF's chain.
    pub tip: Option<String>,
    /// The design as edited (either form's JSON).
    pub design: String,
    /// The configuration (rad, m for prismatic joints).
    pub q: Vec<f64>,
    /// The design pinned for comparison (its JSON).
    pub reference: Option<String>,
}

/// The session. It always holds a valid design, its chain and (planar) its arm.
#[derive(Debug, Clone)]
pub struct Session {
    history: History<Entry>,
    /// The planar arm of a planar design (its two-link summary is the paper's Cartesian
    /// one).
    arm: Option<Arm>,
    /// The chain at q, and what the views draw of it.
    placed: Placed,
    reference: Option<Pinned<AnyDesign>>,
    reference_arm: Option<Arm>,
    /// Counts the pins: the summary's key for the reference.
    reference_revision: u64,
}

impl Session {
    /// A session on `design` (opened from a document) at `q` (empty: the design's home,
    /// if it has one), fitted to the arm as every arm's is (see [`crate::placed::fit_q`]).
    ///
    /// # Errors
    /// The design's [`DesignError`]; nothing is created then.
    pub fn new(design: impl Into<AnyDesign>, q: Vec<f64>) -> Result<Self, DesignError> {
        let design = design.into();
        let q = if q.is_empty() { home(&design) } else { q };
        let built = build(&design)?;
        Ok(Self::on(
            Source::Document,
            Vec::new(),
            None,
            design,
            built,
            q,
        ))
    }

    /// A built-in design at its home configuration.
    ///
    /// # Errors
    /// An unknown name, or the preset's own error (the core's tests rule that out).
    pub fn preset(name: &str) -> Result<Self, DesignError> {
        let (name, (design, links, tip)) = opened_preset(name)?;
        let built = build(&design)?;
        let q = any_preset_home(name).unwrap_or_default();
        Ok(Self::on(Source::Preset(name), links, tip, design, built, q))
    }

    fn on(
        source: Source,
        links: Vec<String>,
        tip: Option<String>,
        design: AnyDesign,
        (arm, chain): Built,
        q: Vec<f64>,
    ) -> Self {
        let origin = Origin::new(source, links, tip, &design);
        Self {
            history: History::new(Entry { design, origin }),
            arm,
            placed: Placed::new(chain, q),
            reference: None,
            reference_arm: None,
            reference_revision: 0,
        }
    }

    /// The session as the explorer keeps it between runs ([`Kept`]).
    #[must_use]
    pub fn kept(&self) -> Kept {
        let origin = &self.history.valid().origin;
        let (preset, urdf) = match &origin.source {
            Source::Preset(name) => (Some((*name).to_owned()), None),
            Source::Urdf { text, label } => (None, Some([text.clone(), label.clone()])),
            Source::Document => (None, None),
        };
        Kept {
            preset,
            urdf,
            tip: origin.tip.clone(),
            design: self.design().to_json(),
            q: self.placed.q.clone(),
            reference: self.reference.as_ref().map(|r| r.design().to_json()),
        }
    }

    /// The session a [`Kept`] held: its source (for the tip links and Reset), then the
    /// design as it was edited, at its configuration; no undo history. A kept reference
    /// this version refuses costs the reference (logged), not the design.
    ///
    /// # Errors
    /// The source's or the design's error (a kept design that this version refuses).
    pub fn restore(kept: &Kept) -> Result<Self, DesignError> {
        let design = AnyDesign::from_json(&kept.design)?;
        let mut session = if let Some(name) = &kept.preset {
            let mut s = Self::preset(name)?;
            if kept.tip.is_some() && kept.tip.as_deref() != s.tip() {
                s.apply(Edit::Tip(kept.tip.clone().unwrap_or_default()))?;
            }
            s
        } else if let Some([text, label]) = &kept.urdf {
            let (design, links, tip) = opened_urdf(text, kept.tip.as_deref())?;
            let built = build(&design)?;
            let source = Source::Urdf {
                text: text.clone(),
                label: label.clone(),
            };
            Self::on(source, links, tip, design, built, Vec::new())
        } else {
            Self::new(design.clone(), Vec::new())?
        };
        let built = build(&design)?;
        let origin = Arc::clone(&session.history.valid().origin);
        session.history = History::new(Entry { design, origin });
        session.arm = built.0;
        session.placed = Placed::new(built.1, kept.q.clone());
        if let Some(text) = &kept.reference {
            let pinned = AnyDesign::from_json(text).and_then(|r| session.pin(Some(r)));
            if let Err(e) = pinned {
                log::warn!("kept reference dropped: {e}");
            }
        }
        Ok(session)
    }

    /// Carries out `edit`.
    ///
    /// # Errors
    /// The [`DesignError`] of a refused design (kept as [`Session::error`] for a field
    /// edit), of a configuration of the wrong length or not finite, of a task, tip or URDF
    /// the core refuses: the valid design, its chain and q are then unchanged.
    pub fn apply(&mut self, edit: Edit) -> Result<(), DesignError> {
        match edit {
            Edit::Fields(design) => {
                let entry = self.entry(*design);
                if &entry == self.history.edited() {
                    return Ok(());
                }
                match build(&entry.design) {
                    Ok(built) => {
                        self.history.gesture_step(entry);
                        self.take(built);
                    }
                    Err(e) => {
                        self.history.refuse(entry, e.clone());
                        return Err(e);
                    }
                }
            }
            Edit::EndGesture => self.history.end_gesture(),
            Edit::Replace(design) => {
                // Another design of the same arm keeps its origin; one of another kind or
                // with other joints is a document of its own.
                let built = build(&design)?;
                if self.same_joints(&design, &built.1) {
                    self.history.commit(self.entry(*design));
                    self.take(built);
                } else {
                    self.open(Source::Document, Vec::new(), None, *design, built)?;
                }
            }
            Edit::Open(design) => {
                let built = build(&design)?;
                self.open(Source::Document, Vec::new(), None, *design, built)?;
            }
            Edit::Urdf { text, label } => {
                let (design, links, tip) = opened_urdf(&text, None)?;
                let built = build(&design)?;
                self.open(Source::Urdf { text, label }, links, tip, design, built)?;
            }
            Edit::Preset(name) => {
                let (name, (design, links, tip)) = opened_preset(name)?;
                let built = build(&design)?;
                self.open(Source::Preset(name), links, tip, design, built)?;
                if let Some(q) = any_preset_home(name) {
                    self.place(q);
                }
            }
            Edit::Tip(tip) => self.retip(&tip)?,
            Edit::Task(task) => {
                let Some(joints) = self.design().joints() else {
                    return Err(DesignError::Invalid {
                        field: "task".into(),
                        reason: "a planar arm's task is part of its design (its task field)"
                            .to_owned(),
                    });
                };
                let mut design = joints.clone();
                design.task = task;
                let entry = self.entry(design.into());
                self.commit(entry)?;
            }
            Edit::Reset => {
                let entry = self.entry(self.original().clone());
                self.commit(entry)?;
            }
            Edit::Undo => self.step(true),
            Edit::Redo => self.step(false),
            Edit::Show(design) => {
                let entry = self.entry(*design);
                let built = build(&entry.design)?;
                self.history.show(entry);
                self.take(built);
            }
            Edit::SetQ(q) => {
                self.chain()
                    .check_joint_vector("q", &q, opspace::model::planar::limits::ANGLE)?;
                self.place(q);
            }
            Edit::Pin(reference) => self.pin(reference.map(|d| *d))?,
        }
        Ok(())
    }

    /// Whether `design`, whose chain is `chain`, has the joints of the arm shown: the same
    /// form of the design file and as many joints.
    fn same_joints(&self, design: &AnyDesign, chain: &SerialChain) -> bool {
        std::mem::discriminant(design) == std::mem::discriminant(self.design())
            && chain.dof() == self.chain().dof()
    }

    /// `design` with the origin of the arm shown.
    fn entry(&self, design: AnyDesign) -> Entry {
        Entry {
            design,
            origin: Arc::clone(&self.history.valid().origin),
        }
    }

    fn commit(&mut self, entry: Entry) -> Result<(), DesignError> {
        let built = build(&entry.design)?;
        self.history.commit(entry);
        self.take(built);
        Ok(())
    }

    /// Opens an arm of a new origin as one undo step. A pin compares arms of one kind: a
    /// planar reference is unpinned when a chain is opened, and the other way round.
    fn open(
        &mut self,
        source: Source,
        links: Vec<String>,
        tip: Option<String>,
        design: AnyDesign,
        built: Built,
    ) -> Result<(), DesignError> {
        let origin = Origin::new(source, links, tip, &design);
        let other_kind = self
            .reference
            .as_ref()
            .is_some_and(|r| std::mem::discriminant(r.design()) != std::mem::discriminant(&design));
        if other_kind {
            self.pin(None)?;
        }
        // An arm with other joints starts at its home (a design's own), or the middle of
        // its ranges: where a link or a file opens it anywhere.
        if !self.same_joints(&design, &built.1) {
            self.placed.q = home(&design);
        }
        self.history.commit(Entry { design, origin });
        self.take(built);
        Ok(())
    }

    /// The chain imported again to `tip`, with the task shown; the joints the two chains
    /// share keep their angles.
    fn retip(&mut self, tip: &str) -> Result<(), DesignError> {
        let origin = Arc::clone(&self.history.valid().origin);
        let text = match &origin.source {
            Source::Urdf { text, .. } => text.as_str(),
            Source::Preset(name) => chain_preset_urdf(name).unwrap_or_default(),
            Source::Document => "",
        };
        let Some(joints) = self.design().joints().filter(|_| !text.is_empty()) else {
            return Err(DesignError::Invalid {
                field: "tip".into(),
                reason: "only a chain imported from a URDF has a tip to pick".to_owned(),
            });
        };
        let got = import(text, Some(tip), joints.task.clone())?;
        let design = AnyDesign::Chain(got.design);
        let built = build(&design)?;
        let origin = Origin::new(
            origin.source.clone(),
            origin.links.clone(),
            Some(got.tip),
            &design,
        );
        self.placed.q.truncate(built.1.dof());
        self.history.commit(Entry { design, origin });
        self.take(built);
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
        let Some(entry) = target else { return };
        match build(&entry.design) {
            Ok(built) => {
                self.history.step(back);
                self.take(built);
            }
            // Unreachable: only valid designs enter the history. Say so rather than lose it.
            Err(e) => log::error!("undo history held an invalid design: {e}"),
        }
    }

    /// The arm of the design the history now shows, at q as far as it fits.
    fn take(&mut self, (arm, chain): Built) {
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
    fn pin(&mut self, reference: Option<AnyDesign>) -> Result<(), DesignError> {
        let (pinned, arm) = match reference {
            Some(d) => {
                let (arm, chain) = build(&d)?;
                (Some(Pinned::new(d, chain, self.placed.q())), arm)
            }
            None => (None, None),
        };
        self.reference = pinned;
        self.reference_arm = arm;
        self.reference_revision += 1;
        Ok(())
    }

    /// The design on display (valid), in either form.
    #[must_use]
    pub fn design(&self) -> &AnyDesign {
        &self.history.valid().design
    }

    /// The design on display if it is planar.
    #[must_use]
    pub fn planar(&self) -> Option<&Design> {
        self.design().planar()
    }

    /// The design the fields show (may be one the core refused).
    #[must_use]
    pub fn edited(&self) -> &AnyDesign {
        &self.history.edited().design
    }

    /// The planar arm of a planar design.
    #[must_use]
    pub fn arm(&self) -> Option<&Arm> {
        self.arm.as_ref()
    }

    /// The validated chain (a planar arm's in the plane).
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        self.placed.chain()
    }

    /// The configuration (rad, m for prismatic joints), one value per joint.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        self.placed.q()
    }

    /// The analysis at [`Session::q`], `None` where the core refuses the configuration.
    #[must_use]
    pub fn analysis(&self) -> Option<&Analysis<Kinematics>> {
        self.placed.analysis()
    }

    /// The ellipsoids and the force polytope at [`Session::q`].
    #[must_use]
    pub fn measures(&self) -> Option<&Measures> {
        self.placed.measures()
    }

    /// The arm at q and what the views draw of it: its kinematics, analysis (or why
    /// there is none), drawn polytopes and measures.
    #[must_use]
    pub fn placed(&self) -> &Placed {
        &self.placed
    }

    /// Why the edited design is not the one shown.
    #[must_use]
    pub fn error(&self) -> Option<&DesignError> {
        self.history.error()
    }

    /// The design pinned for comparison, placed at q.
    #[must_use]
    pub fn reference(&self) -> Option<&Pinned<AnyDesign>> {
        self.reference.as_ref()
    }

    /// The pinned planar design, if a planar one is pinned.
    #[must_use]
    pub fn planar_reference(&self) -> Option<&Design> {
        self.reference.as_ref().and_then(|r| r.design().planar())
    }

    /// The pinned reference's planar arm.
    #[must_use]
    pub fn reference_arm(&self) -> Option<&Arm> {
        self.reference_arm.as_ref()
    }

    /// Changes with every pin and unpin.
    #[must_use]
    pub fn reference_revision(&self) -> u64 {
        self.reference_revision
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

    /// Changes each time, and only when, the valid design does: every panel's cache key.
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.history.revision()
    }

    /// Changes when another arm is shown (opened, re-tipped, or undone to): the panels that
    /// hold an arm's own state (the 3-D camera, the optimizer's run) start again.
    #[must_use]
    pub fn arm_id(&self) -> u64 {
        self.history.valid().origin.id
    }

    /// Where the arm came from.
    #[must_use]
    pub fn source(&self) -> &Source {
        &self.history.valid().origin.source
    }

    /// The URDF's links (the tip candidates), empty without a URDF.
    #[must_use]
    pub fn links(&self) -> &[String] {
        &self.history.valid().origin.links
    }

    /// The tip link of a URDF's chain.
    #[must_use]
    pub fn tip(&self) -> Option<&str> {
        self.history.valid().origin.tip.as_deref()
    }

    /// The design as opened (what Reset returns to).
    #[must_use]
    pub fn original(&self) -> &AnyDesign {
        &self.history.valid().origin.original
    }
}

/// A design's own home configuration (a chain's `home`), or none.
fn home(design: &AnyDesign) -> Vec<f64> {
    design
        .joints()
        .and_then(|d| d.home.clone())
        .unwrap_or_default()
}

/// A design's planar arm (for a planar design) and its chain, or why there are none.
fn build(design: &AnyDesign) -> Result<Built, DesignError> {
    match design {
        AnyDesign::Planar(d) => {
            let arm = Arm::try_new(d)?;
            let chain = chain_of(&arm)?;
            Ok((Some(arm), chain))
        }
        AnyDesign::Chain(d) => Ok((None, SerialChain::try_new(d)?)),
    }
}

/// A design as opened, with a URDF's links and tip.
type Opened = (AnyDesign, Vec<String>, Option<String>);

/// A built-in design by name: its static name, and the design with a robot's URDF links
/// and tip.
fn opened_preset(name: &str) -> Result<(&'static str, Opened), DesignError> {
    let unknown = || DesignError::Invalid {
        field: "preset".into(),
        reason: format!("{name} is no built-in design"),
    };
    let name = all_preset_names()
        .into_iter()
        .find(|p| *p == name)
        .ok_or_else(unknown)?;
    let design = AnyDesign::preset(name).ok_or_else(unknown)?;
    let (links, tip) = match (chain_preset_urdf(name), design.joints()) {
        (Some(text), Some(joints)) => {
            let got = import(text, None, joints.task.clone())?;
            (link_names(text)?, Some(got.tip))
        }
        _ => (Vec::new(), None),
    };
    Ok((name, (design, links, tip)))
}

/// A URDF's chain to `tip` (default: the core's rule) with the position task, its links
/// and the tip.
fn opened_urdf(text: &str, tip: Option<&str>) -> Result<Opened, DesignError> {
    let got = import(text, tip, ToolTask::position())?;
    Ok((got.design.into(), link_names(text)?, Some(got.tip)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use opspace::{preset, preset_home};

    fn session() -> Session {
        let d = preset("khatib-burdick-1986-initial").unwrap();
        Session::new(d, vec![0.3, 1.2]).unwrap()
    }

    fn planar(s: &Session) -> &Design {
        s.planar().unwrap()
    }

    #[test]
    fn a_gesture_is_one_undo_step_and_a_refused_edit_keeps_the_valid_design() {
        let mut s = session();
        let start = planar(&s).clone();
        for torque in [210.0, 220.0, 230.0] {
            let mut d = s.edited().planar().unwrap().clone();
            d.links[1].actuator.peak_torque = torque;
            s.apply(Edit::fields(d)).unwrap();
        }
        s.apply(Edit::EndGesture).unwrap();
        assert_eq!(planar(&s).links[1].actuator.peak_torque, 230.0);
        let mut bad = s.edited().planar().unwrap().clone();
        bad.links[0].mass = -1.0;
        let e = s.apply(Edit::fields(bad.clone())).unwrap_err();
        assert_eq!(e.field(), "links[0].mass");
        assert_eq!(s.edited().planar(), Some(&bad));
        assert_eq!(planar(&s).links[0].mass, start.links[0].mass);
        assert_eq!(s.error(), Some(&e));
        s.apply(Edit::Undo).unwrap();
        assert_eq!(planar(&s), &start, "one step undoes the whole drag");
        assert_eq!(s.error(), None);
        assert!(!s.can_undo() && s.can_redo());
        s.apply(Edit::Redo).unwrap();
        assert_eq!(planar(&s).links[1].actuator.peak_torque, 230.0);
    }

    #[test]
    fn shown_iterates_leave_the_history_alone_and_presets_open_at_home() {
        let mut s = session();
        let r = s.revision();
        let mut d = planar(&s).clone();
        d.links[0].length = 0.6;
        s.apply(Edit::show(d.clone())).unwrap();
        assert_eq!(planar(&s), &d);
        assert!(!s.can_undo());
        assert!(s.revision() > r);
        s.apply(Edit::Preset("planar-3r-orientation")).unwrap();
        assert_eq!(
            s.q(),
            preset_home("planar-3r-orientation").unwrap().as_slice()
        );
        assert!(s.analysis().is_some());
        assert!(s.apply(Edit::Preset("nope")).is_err());
        let mut bad = planar(&s).clone();
        bad.gravity = f64::NAN;
        let before = planar(&s).clone();
        assert!(s.apply(Edit::replace(bad)).is_err());
        assert_eq!(planar(&s), &before);
        // A configuration that is not one is refused, as for every arm, and nothing moves.
        assert!(s.apply(Edit::SetQ(vec![f64::NAN, 0.0, 0.0])).is_err());
        assert!(s.apply(Edit::SetQ(vec![0.1, 0.2])).is_err());
        assert_eq!(
            s.q(),
            preset_home("planar-3r-orientation").unwrap().as_slice()
        );
    }

    #[test]
    fn one_history_crosses_arms_and_undo_returns_to_the_robot_and_its_tip() {
        let mut s = session();
        let paper = s.design().clone();
        s.apply(Edit::Preset("franka-panda")).unwrap();
        assert_eq!(s.chain().dof(), 7);
        assert!(s.arm().is_none() && !s.links().is_empty());
        let panda = s.arm_id();
        s.apply(Edit::Tip("panda_link5".to_owned())).unwrap();
        assert_eq!(s.chain().dof(), 5);
        assert_ne!(s.arm_id(), panda);
        s.apply(Edit::Undo).unwrap();
        assert_eq!((s.chain().dof(), s.arm_id()), (7, panda));
        assert_ne!(s.tip(), Some("panda_link5"));
        s.apply(Edit::Undo).unwrap();
        assert_eq!(s.design(), &paper);
        assert!(s.arm().is_some());
        // A tip or a task on a planar arm is refused and changes nothing.
        assert!(s.apply(Edit::Tip("panda_link5".to_owned())).is_err());
        assert!(s.apply(Edit::Task(ToolTask::pose())).is_err());
        assert_eq!(s.design(), &paper);
        s.apply(Edit::Redo).unwrap();
        assert_eq!(s.source(), &Source::Preset("franka-panda"));
    }

    #[test]
    fn an_arm_with_other_joints_opens_where_it_would_open_alone() {
        // A link opened in a tab that showed another arm shows what the link's sender saw.
        let ur5 = AnyDesign::preset("ur5").unwrap();
        let alone = Session::new(ur5.clone(), Vec::new()).unwrap();
        let mut s = session();
        s.apply(Edit::Open(Box::new(ur5.clone()))).unwrap();
        assert_eq!(s.q(), alone.q());
        s.apply(Edit::Preset("franka-panda")).unwrap();
        s.apply(Edit::Open(Box::new(ur5))).unwrap();
        assert_eq!(s.q(), alone.q());
        // The same joints keep the configuration.
        let mut moved = s.q().to_vec();
        moved[1] = 0.25;
        s.apply(Edit::SetQ(moved.clone())).unwrap();
        let mut edited = s.design().clone();
        if let AnyDesign::Chain(d) = &mut edited {
            d.name = "another file".to_owned();
        }
        s.apply(Edit::Open(Box::new(edited))).unwrap();
        assert_eq!(s.q(), moved.as_slice());
    }

    #[test]
    fn a_pin_compares_arms_of_one_kind() {
        let mut s = session();
        s.apply(Edit::Pin(Some(Box::new(s.design().clone()))))
            .unwrap();
        s.apply(Edit::Preset("planar-3r-orientation")).unwrap();
        assert!(
            s.planar_reference().is_some(),
            "a planar pin stays on a planar arm"
        );
        s.apply(Edit::Preset("ur5")).unwrap();
        assert!(
            s.reference().is_none(),
            "a robot is not compared with a planar arm"
        );
        s.apply(Edit::Pin(Some(Box::new(s.design().clone()))))
            .unwrap();
        s.apply(Edit::Preset("franka-panda")).unwrap();
        assert_eq!(s.reference().map(|r| r.design().name()), Some("ur5"));
    }

    #[test]
    fn a_kept_session_comes_back_with_its_source_edits_and_reference() {
        let mut s = Session::preset("franka-panda").unwrap();
        s.apply(Edit::Tip("panda_link6".to_owned())).unwrap();
        let mut d = s.design().joints().unwrap().clone();
        d.gravity = [0.0, 0.0, -5.0];
        s.apply(Edit::fields(d)).unwrap();
        s.apply(Edit::Pin(Some(Box::new(s.original().clone()))))
            .unwrap();
        let back = Session::restore(&s.kept()).unwrap();
        assert_eq!(back.design(), s.design());
        assert_eq!(back.q(), s.q());
        assert_eq!(back.tip(), Some("panda_link6"));
        assert_eq!(back.source(), &Source::Preset("franka-panda"));
        assert_eq!(back.reference().map(|r| r.design()), Some(s.original()));
        let planar = Session::restore(&session().kept()).unwrap();
        assert_eq!(planar.design(), session().design());
    }
}
