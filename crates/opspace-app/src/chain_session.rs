//! The session of a spatial arm (a serial chain in 3-D): its design, where it came from (a
//! URDF keeps its text so that the tip link can be picked again), the configuration and
//! the analysis there. [`ChainSession::apply`] is the only way any of them changes; a
//! refused edit leaves everything as it was and says why.

use opspace::spatial::presets::{chain_preset_home, chain_preset_urdf};
use opspace::spatial::urdf::{import, link_names};
use opspace::spatial::SerialChain;
use opspace::spatial::{chain_preset, JointsDesign, ToolTask};
use opspace::DesignError;

use crate::history::History;
pub use crate::placed::{Pinned, Placed};

/// A change to a chain session.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum ChainEdit {
    /// The configuration (rad, m for prismatic joints).
    SetQ(Vec<f64>),
    /// The task: position (x, y, z) or pose (all six), and the angular weight.
    Task(ToolTask),
    /// Import the chain again to another tip link (a URDF source only). The undo history
    /// starts again: the joints are others.
    Tip(String),
    /// The design panel's fields changed: the whole edited design. The edits of one
    /// gesture (a slider drag) make one undo step.
    Fields(Box<JointsDesign>),
    /// A frame without a field change: the gesture, if any, is over.
    EndGesture,
    /// Back to the design as loaded (the URDF's values): one undo step.
    Reset,
    /// Back one step.
    Undo,
    /// Forward one step.
    Redo,
    /// Pin a design for comparison (drawn as a ghost in the 3-D view, a column in the
    /// metrics and the summary), or unpin.
    Pin(Option<Box<JointsDesign>>),
}

/// A spatial arm as the explorer keeps it between runs (eframe's storage, the browser's
/// local storage): where it came from, so that its tip links and Reset still work, and
/// the design as edited, as its JSON (so that a kept robot this version refuses is said,
/// not lost with the rest of the state).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct RobotState {
    /// A built-in robot's name.
    pub preset: Option<String>,
    /// A URDF's text and what the user called it.
    pub urdf: Option<[String; 2]>,
    /// The tip link of a URDF's chain.
    pub tip: Option<String>,
    /// The design as edited (the `joints` form's JSON).
    pub design: String,
    /// The configuration (rad, m for prismatic joints).
    pub q: Vec<f64>,
    /// The design pinned for comparison (its JSON).
    pub reference: Option<String>,
}

/// Where a robot came from (a planar design has no source to keep: it is its document),
/// so that its tip links and Reset work again.
#[derive(Debug, Clone, PartialEq)]
pub enum RobotSource {
    /// A built-in robot.
    Preset(&'static str),
    /// A URDF (its text, and what the user called it).
    Urdf {
        /// The file's text.
        text: String,
        /// Its name, for the panel.
        label: String,
    },
    /// A design file in the `joints` form.
    Design,
}

/// The session of a spatial arm. It always holds a valid chain.
#[derive(Debug, Clone)]
pub struct ChainSession {
    source: RobotSource,
    /// The URDF's links (empty unless the chain came from a URDF).
    links: Vec<String>,
    /// The tip link (a URDF source only).
    tip: Option<String>,
    /// The design, the field edit and the undo history.
    history: History<JointsDesign>,
    /// The design as loaded, for Reset.
    original: JointsDesign,
    /// The chain at q, and what the views draw of it.
    placed: Placed,
    reference: Option<Pinned<JointsDesign>>,
    /// Counts the pins: the summary's key for the reference.
    reference_revision: u64,
}

impl ChainSession {
    /// A built-in robot at its home configuration.
    ///
    /// # Errors
    /// An unknown name, or the preset's own error (the core's tests rule that out).
    pub fn preset(name: &'static str) -> Result<Self, DesignError> {
        let unknown = || DesignError::Invalid {
            field: "preset".to_owned(),
            reason: format!("{name} is no built-in robot"),
        };
        let design = chain_preset(name).ok_or_else(unknown)?;
        let (links, tip) = match chain_preset_urdf(name) {
            Some(text) => {
                let got = import(text, None, design.task.clone())?;
                (link_names(text)?, Some(got.tip))
            }
            None => (Vec::new(), None),
        };
        let q = chain_preset_home(name).unwrap_or_default();
        Self::build(RobotSource::Preset(name), links, tip, design, q)
    }

    /// A URDF's chain to `tip` (default: the core's rule), with the position task.
    ///
    /// # Errors
    /// The core's import error, naming the joint or link.
    pub fn urdf(text: &str, label: &str, tip: Option<&str>) -> Result<Self, DesignError> {
        let got = import(text, tip, ToolTask::position())?;
        let links = link_names(text)?;
        let source = RobotSource::Urdf {
            text: text.to_owned(),
            label: label.to_owned(),
        };
        Self::build(source, links, Some(got.tip), got.design, Vec::new())
    }

    /// A design in the `joints` form at its home (or at the middle of its joint ranges).
    ///
    /// # Errors
    /// The design's error.
    pub fn design(design: JointsDesign) -> Result<Self, DesignError> {
        let q = design.home.clone().unwrap_or_default();
        Self::build(RobotSource::Design, Vec::new(), None, design, q)
    }

    /// The session as the explorer keeps it between runs ([`RobotState`]).
    #[must_use]
    pub fn saved(&self) -> RobotState {
        let (preset, urdf) = match &self.source {
            RobotSource::Preset(name) => (Some((*name).to_owned()), None),
            RobotSource::Urdf { text, label } => (None, Some([text.clone(), label.clone()])),
            RobotSource::Design => (None, None),
        };
        RobotState {
            preset,
            urdf,
            tip: self.tip.clone(),
            design: self.chain_design().to_json(),
            q: self.placed.q.clone(),
            reference: self.reference.as_ref().map(|r| r.design().to_json()),
        }
    }

    /// The session a [`RobotState`] kept: its source (for the tip links and Reset), then
    /// the design as it was edited, at its configuration; no undo history.
    ///
    /// # Errors
    /// The source's or the design's error (a kept robot that this version refuses).
    pub fn restore(saved: &RobotState) -> Result<Self, DesignError> {
        let design = JointsDesign::from_json(&saved.design)?;
        let mut session = if let Some(name) = &saved.preset {
            let name = opspace::spatial::CHAIN_PRESET_NAMES
                .iter()
                .find(|p| **p == name.as_str())
                .ok_or_else(|| DesignError::Invalid {
                    field: "preset".to_owned(),
                    reason: format!("{name} is no built-in robot"),
                })?;
            let mut s = Self::preset(name)?;
            if saved.tip.is_some() && saved.tip.as_deref() != s.tip() {
                s.apply(ChainEdit::Tip(saved.tip.clone().unwrap_or_default()))?;
            }
            s
        } else if let Some([text, label]) = &saved.urdf {
            Self::urdf(text, label, saved.tip.as_deref())?
        } else {
            Self::design(design.clone())?
        };
        let chain = SerialChain::try_new(&design)?;
        session.history = History::new(design);
        session.placed = Placed::new(chain, saved.q.clone());
        if let Some(text) = &saved.reference {
            let reference = JointsDesign::from_json(text)?;
            session.apply(ChainEdit::Pin(Some(Box::new(reference))))?;
        }
        Ok(session)
    }

    fn build(
        source: RobotSource,
        links: Vec<String>,
        tip: Option<String>,
        design: JointsDesign,
        q: Vec<f64>,
    ) -> Result<Self, DesignError> {
        let chain = SerialChain::try_new(&design)?;
        Ok(Self {
            source,
            links,
            tip,
            original: design.clone(),
            history: History::new(design),
            placed: Placed::new(chain, q),
            reference: None,
            reference_revision: 0,
        })
    }

    /// Moves the arm, and the reference with it, to `q`.
    fn place(&mut self, q: Vec<f64>) {
        self.placed.place(q);
        if let Some(r) = self.reference.as_mut() {
            r.follow(self.placed.q());
        }
    }

    /// Carries out `edit`.
    ///
    /// # Errors
    /// A configuration of the wrong length or not finite, a task the chain refuses, a tip
    /// the URDF refuses (or a source that is no URDF): the session is then unchanged.
    pub fn apply(&mut self, edit: ChainEdit) -> Result<(), DesignError> {
        match edit {
            ChainEdit::SetQ(q) => {
                self.placed
                    .chain()
                    .check_joint_vector("q", &q, opspace::design::limits::ANGLE)?;
                self.place(q);
            }
            ChainEdit::Task(task) => {
                let mut design = self.chain_design().clone();
                design.task = task;
                let chain = SerialChain::try_new(&design)?;
                self.history.commit(design);
                self.take_chain(chain);
            }
            ChainEdit::Tip(tip) => {
                let text = match &self.source {
                    RobotSource::Urdf { text, .. } => text.as_str(),
                    RobotSource::Preset(name) => chain_preset_urdf(name).unwrap_or_default(),
                    RobotSource::Design => "",
                };
                if text.is_empty() {
                    return Err(DesignError::Invalid {
                        field: "tip".to_owned(),
                        reason: "only a chain imported from a URDF has a tip to pick".to_owned(),
                    });
                }
                let got = import(text, Some(&tip), self.chain_design().task.clone())?;
                let chain = SerialChain::try_new(&got.design)?;
                // The joints the two chains share keep their angles.
                self.placed.q.truncate(chain.dof());
                self.original = got.design.clone();
                self.history.restart(got.design);
                self.tip = Some(got.tip);
                self.take_chain(chain);
            }
            ChainEdit::Fields(design) => {
                let design = *design;
                if &design == self.history.edited() {
                    return Ok(());
                }
                match SerialChain::try_new(&design) {
                    Ok(chain) => {
                        self.history.gesture_step(design);
                        self.take_chain(chain);
                    }
                    Err(e) => {
                        self.history.refuse(design, e.clone());
                        return Err(e);
                    }
                }
            }
            ChainEdit::EndGesture => self.history.end_gesture(),
            ChainEdit::Reset => {
                let chain = SerialChain::try_new(&self.original)?;
                self.history.commit(self.original.clone());
                self.take_chain(chain);
            }
            ChainEdit::Undo => self.step(true)?,
            ChainEdit::Redo => self.step(false)?,
            ChainEdit::Pin(design) => {
                self.reference = design
                    .map(|d| {
                        let chain = SerialChain::try_new(&d)?;
                        Ok(Pinned::new(*d, chain, self.placed.q()))
                    })
                    .transpose()?;
                self.reference_revision += 1;
            }
        }
        Ok(())
    }

    /// Undo (`back`) or redo. The history holds valid designs only.
    fn step(&mut self, back: bool) -> Result<(), DesignError> {
        self.history.end_gesture();
        let target = if back {
            self.history.undo_target()
        } else {
            self.history.redo_target()
        };
        if let Some(design) = target {
            let chain = SerialChain::try_new(design)?;
            self.history.step(back);
            self.take_chain(chain);
        }
        Ok(())
    }

    /// Shows the chain of the design the history now holds, keeping q where it fits.
    fn take_chain(&mut self, chain: SerialChain) {
        self.placed.rechain(chain);
        if let Some(r) = self.reference.as_mut() {
            r.follow(self.placed.q());
        }
    }

    /// The design the fields show (may be one the core refused).
    #[must_use]
    pub fn edited(&self) -> &JointsDesign {
        self.history.edited()
    }

    /// Why the edited design is not the one shown.
    #[must_use]
    pub fn error(&self) -> Option<&DesignError> {
        self.history.error()
    }

    /// The design as loaded (what Reset returns to).
    #[must_use]
    pub fn original(&self) -> &JointsDesign {
        &self.original
    }

    /// Whether there is a step to undo / to redo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// See [`ChainSession::can_undo`].
    #[must_use]
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Where the chain came from.
    #[must_use]
    pub fn source(&self) -> &RobotSource {
        &self.source
    }

    /// The URDF's links (the tip candidates), empty without a URDF.
    #[must_use]
    pub fn links(&self) -> &[String] {
        &self.links
    }

    /// The tip link of a URDF's chain.
    #[must_use]
    pub fn tip(&self) -> Option<&str> {
        self.tip.as_deref()
    }

    /// The design on display.
    #[must_use]
    pub fn chain_design(&self) -> &JointsDesign {
        self.history.valid()
    }

    /// The validated chain.
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        self.placed.chain()
    }

    /// The configuration.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        self.placed.q()
    }

    /// The arm at q and what the views draw of it: its kinematics, analysis (or why
    /// there is none), drawn polytopes and measures.
    #[must_use]
    pub fn placed(&self) -> &Placed {
        &self.placed
    }

    /// Changes each time the valid design does (not q).
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.history.revision()
    }

    /// A field gesture (a drag) is under way.
    #[must_use]
    pub fn in_gesture(&self) -> bool {
        self.history.in_gesture()
    }

    /// The design pinned for comparison, placed at q.
    #[must_use]
    pub fn reference(&self) -> Option<&Pinned<JointsDesign>> {
        self.reference.as_ref()
    }

    /// Changes each time a design is pinned or unpinned.
    #[must_use]
    pub fn reference_revision(&self) -> u64 {
        self.reference_revision
    }
}
