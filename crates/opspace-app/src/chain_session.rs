//! The session of a spatial arm (a serial chain in 3-D): its design, where it came from (a
//! URDF keeps its text so that the tip link can be picked again), the configuration and
//! the analysis there. [`ChainSession::apply`] is the only way any of them changes; a
//! refused edit leaves everything as it was and says why.

use opspace::measures::Measures;
use opspace::spatial::analysis::{drawn_polytopes, DrawnPolytopes};
use opspace::spatial::presets::{chain_preset_home, chain_preset_urdf};
use opspace::spatial::urdf::{import, link_names};
use opspace::spatial::{analyze_chain, chain_preset, ChainAnalysis, ChainDesign, ChainTaskSpec};
use opspace::spatial::{dynamics::Kinematics, SerialChain};
use opspace::DesignError;

/// A change to a chain session.
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub enum ChainEdit {
    /// The configuration (rad, m for prismatic joints).
    SetQ(Vec<f64>),
    /// The task: position (x, y, z) or pose (all six), and the angular weight.
    Task(ChainTaskSpec),
    /// Import the chain again to another tip link (a URDF source only). The undo history
    /// starts again: the joints are others.
    Tip(String),
    /// The design panel's fields changed: the whole edited design. The edits of one
    /// gesture (a slider drag) make one undo step.
    Fields(Box<ChainDesign>),
    /// A frame without a field change: the gesture, if any, is over.
    EndGesture,
    /// Back to the design as loaded (the URDF's values): one undo step.
    Reset,
    /// Back one step.
    Undo,
    /// Forward one step.
    Redo,
}

/// Where the chain came from.
#[derive(Debug, Clone, PartialEq)]
pub enum ChainSource {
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
    source: ChainSource,
    /// The URDF's links (empty unless the chain came from a URDF).
    links: Vec<String>,
    /// The tip link (a URDF source only).
    tip: Option<String>,
    design: ChainDesign,
    /// What the fields show: the valid design, or an edit the core refused.
    edited: ChainDesign,
    /// Why `edited` is not the valid design.
    error: Option<DesignError>,
    /// The design as loaded, for Reset.
    original: ChainDesign,
    undo: Vec<ChainDesign>,
    redo: Vec<ChainDesign>,
    gesture: bool,
    chain: SerialChain,
    q: Vec<f64>,
    kinematics: Kinematics,
    analysis: Option<ChainAnalysis>,
    /// Why the core refuses the configuration, if it does.
    analysis_error: Option<String>,
    drawn: DrawnPolytopes,
    /// The ellipsoids and the force polytope of `analysis`.
    measures: Option<Measures>,
    revision: u64,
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
        Self::build(ChainSource::Preset(name), links, tip, design, q)
    }

    /// A URDF's chain to `tip` (default: the core's rule), with the position task.
    ///
    /// # Errors
    /// The core's import error, naming the joint or link.
    pub fn urdf(text: &str, label: &str, tip: Option<&str>) -> Result<Self, DesignError> {
        let got = import(text, tip, ChainTaskSpec::position())?;
        let links = link_names(text)?;
        let source = ChainSource::Urdf {
            text: text.to_owned(),
            label: label.to_owned(),
        };
        Self::build(source, links, Some(got.tip), got.design, Vec::new())
    }

    /// A design in the `joints` form at its home (or at the middle of its joint ranges).
    ///
    /// # Errors
    /// The design's error.
    pub fn design(design: ChainDesign) -> Result<Self, DesignError> {
        let q = design.home.clone().unwrap_or_default();
        Self::build(ChainSource::Design, Vec::new(), None, design, q)
    }

    fn build(
        source: ChainSource,
        links: Vec<String>,
        tip: Option<String>,
        design: ChainDesign,
        q: Vec<f64>,
    ) -> Result<Self, DesignError> {
        let chain = SerialChain::try_new(&design)?;
        let q = fit_q(&chain, q);
        let kinematics = Kinematics::of(&chain, &q);
        let mut s = Self {
            source,
            links,
            tip,
            edited: design.clone(),
            error: None,
            original: design.clone(),
            undo: Vec::new(),
            redo: Vec::new(),
            gesture: false,
            design,
            chain,
            q,
            kinematics,
            analysis: None,
            analysis_error: None,
            drawn: DrawnPolytopes::default(),
            measures: None,
            revision: 0,
        };
        s.refresh();
        Ok(s)
    }

    fn refresh(&mut self) {
        self.kinematics = Kinematics::of(&self.chain, &self.q);
        match analyze_chain(&self.chain, &self.q, &[]) {
            Ok(a) => {
                self.drawn = drawn_polytopes(&self.chain, &a);
                self.measures = Some(a.measures(&self.chain));
                self.analysis = Some(a);
                self.analysis_error = None;
            }
            Err(e) => {
                self.drawn = DrawnPolytopes::default();
                self.measures = None;
                self.analysis = None;
                self.analysis_error = Some(e.to_string());
            }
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
                self.chain
                    .check_joint_vector("q", &q, opspace::design::limits::ANGLE)?;
                self.q = q;
                self.refresh();
            }
            ChainEdit::Task(task) => {
                let mut design = self.design.clone();
                design.task = task;
                let chain = SerialChain::try_new(&design)?;
                self.undo.push(self.design.clone());
                self.redo.clear();
                self.set_valid(design, chain);
            }
            ChainEdit::Tip(tip) => {
                let text = match &self.source {
                    ChainSource::Urdf { text, .. } => text.as_str(),
                    ChainSource::Preset(name) => chain_preset_urdf(name).unwrap_or_default(),
                    ChainSource::Design => "",
                };
                if text.is_empty() {
                    return Err(DesignError::Invalid {
                        field: "tip".to_owned(),
                        reason: "only a chain imported from a URDF has a tip to pick".to_owned(),
                    });
                }
                let got = import(text, Some(&tip), self.design.task.clone())?;
                let chain = SerialChain::try_new(&got.design)?;
                // The joints the two chains share keep their angles.
                let mut q = self.q.clone();
                q.truncate(chain.dof());
                self.q = fit_q(&chain, q);
                self.original = got.design.clone();
                self.edited = got.design.clone();
                self.design = got.design;
                self.chain = chain;
                self.tip = Some(got.tip);
                self.error = None;
                self.undo.clear();
                self.redo.clear();
                self.gesture = false;
                self.revision += 1;
                self.refresh();
            }
            ChainEdit::Fields(design) => {
                let design = *design;
                self.edited = design.clone();
                match SerialChain::try_new(&design) {
                    Ok(chain) => {
                        if !self.gesture {
                            self.undo.push(self.design.clone());
                            self.redo.clear();
                        }
                        self.gesture = true;
                        self.set_valid(design, chain);
                    }
                    Err(e) => {
                        self.error = Some(e.clone());
                        return Err(e);
                    }
                }
            }
            ChainEdit::EndGesture => self.gesture = false,
            ChainEdit::Reset => {
                if self.design != self.original {
                    let chain = SerialChain::try_new(&self.original)?;
                    self.undo.push(self.design.clone());
                    self.redo.clear();
                    self.set_valid(self.original.clone(), chain);
                }
            }
            ChainEdit::Undo => {
                if let Some(d) = self.undo.pop() {
                    let chain = SerialChain::try_new(&d)?;
                    self.redo.push(self.design.clone());
                    self.set_valid(d, chain);
                }
                self.gesture = false;
            }
            ChainEdit::Redo => {
                if let Some(d) = self.redo.pop() {
                    let chain = SerialChain::try_new(&d)?;
                    self.undo.push(self.design.clone());
                    self.set_valid(d, chain);
                }
                self.gesture = false;
            }
        }
        Ok(())
    }

    /// Shows `design` (valid: `chain` is its chain), keeping q where it fits.
    fn set_valid(&mut self, design: ChainDesign, chain: SerialChain) {
        self.q = fit_q(&chain, std::mem::take(&mut self.q));
        self.edited = design.clone();
        self.design = design;
        self.chain = chain;
        self.error = None;
        self.revision += 1;
        self.refresh();
    }

    /// The design the fields show (may be one the core refused).
    #[must_use]
    pub fn edited(&self) -> &ChainDesign {
        &self.edited
    }

    /// Why the edited design is not the one shown.
    #[must_use]
    pub fn error(&self) -> Option<&DesignError> {
        self.error.as_ref()
    }

    /// The design as loaded (what Reset returns to).
    #[must_use]
    pub fn original(&self) -> &ChainDesign {
        &self.original
    }

    /// Whether there is a step to undo / to redo.
    #[must_use]
    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    /// See [`ChainSession::can_undo`].
    #[must_use]
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    /// Where the chain came from.
    #[must_use]
    pub fn source(&self) -> &ChainSource {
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
    pub fn chain_design(&self) -> &ChainDesign {
        &self.design
    }

    /// The validated chain.
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    /// The configuration.
    #[must_use]
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// The chain placed at q.
    #[must_use]
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The analysis at q, `None` where the core refuses the configuration.
    #[must_use]
    pub fn analysis(&self) -> Option<&ChainAnalysis> {
        self.analysis.as_ref()
    }

    /// Why there is no analysis at q.
    #[must_use]
    pub fn analysis_error(&self) -> Option<&str> {
        self.analysis_error.as_deref()
    }

    /// The ellipsoids and the force polytope at q.
    #[must_use]
    pub fn measures(&self) -> Option<&Measures> {
        self.measures.as_ref()
    }

    /// The acceleration sets at q for drawing.
    #[must_use]
    pub fn drawn(&self) -> &DrawnPolytopes {
        &self.drawn
    }

    /// Counts the changes of the design (not of q).
    #[must_use]
    pub fn revision(&self) -> u64 {
        self.revision
    }
}

/// `q` resized to the chain (missing joints at the middle of their range) and clamped into
/// the joint ranges.
fn fit_q(chain: &SerialChain, mut q: Vec<f64>) -> Vec<f64> {
    let ranges = chain.joint_ranges();
    q.resize(chain.dof(), f64::NAN);
    for (x, r) in q.iter_mut().zip(ranges) {
        let mid = 0.5 * (r.min + r.max);
        *x = if x.is_finite() {
            x.clamp(r.min, r.max)
        } else {
            mid
        };
    }
    q
}
