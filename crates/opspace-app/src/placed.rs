//! An arm placed at a configuration: its chain (every arm's, a planar one's in the plane),
//! q, the kinematics there, the analysis (or why there is none), the drawn polytopes and
//! the measures. Both the session's arm and its pinned reference are one.

use opspace::analysis::chain::analyze_chain;
use opspace::analysis::chain::{drawn_polytopes, DrawnPolytopes};
use opspace::analysis::measures::Measures;
use opspace::dynamics::chain::Kinematics;
use opspace::model::{JointKind, SerialChain};
use opspace::{Analysis, DesignError};

/// A chain placed at a configuration, with what the views draw of it there: its
/// kinematics, its analysis (or why there is none), the drawn polytopes and the measures.
/// The session's arm is one, and so is its pinned reference.
#[derive(Debug, Clone)]
pub struct Placed {
    chain: SerialChain,
    pub(crate) q: Vec<f64>,
    kinematics: Kinematics,
    analysis: Option<Analysis<Kinematics>>,
    /// Why the core refuses the configuration, if it does.
    analysis_error: Option<DesignError>,
    drawn: DrawnPolytopes,
    /// The ellipsoids and the force polytope of `analysis`.
    measures: Option<Measures>,
}

impl Placed {
    /// `chain` at `q` (fitted to it: see `fit_q`).
    pub(crate) fn new(chain: SerialChain, q: Vec<f64>) -> Self {
        let q = fit_q(&chain, q);
        let kinematics = Kinematics::of(&chain, &q);
        let mut p = Self {
            chain,
            q,
            kinematics,
            analysis: None,
            analysis_error: None,
            drawn: DrawnPolytopes::default(),
            measures: None,
        };
        p.refresh();
        p
    }

    /// Another chain at the same configuration, as far as it fits.
    pub(crate) fn rechain(&mut self, chain: SerialChain) {
        *self = Self::new(chain, std::mem::take(&mut self.q));
    }

    /// Moves to `q` (fitted to the chain).
    pub(crate) fn place(&mut self, q: Vec<f64>) {
        self.q = fit_q(&self.chain, q);
        self.refresh();
    }

    fn refresh(&mut self) {
        self.kinematics = Kinematics::of(&self.chain, &self.q);
        match analyze_chain(&self.chain, &self.q, &[]) {
            Ok(a) => {
                self.drawn = drawn_polytopes(&self.chain, &a);
                self.measures = Some(a.measures());
                self.analysis = Some(a);
                self.analysis_error = None;
            }
            Err(e) => {
                self.drawn = DrawnPolytopes::default();
                self.measures = None;
                self.analysis = None;
                self.analysis_error = Some(e);
            }
        }
    }

    /// The validated chain.
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    /// The configuration (rad, m for prismatic joints).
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
    pub fn analysis(&self) -> Option<&Analysis<Kinematics>> {
        self.analysis.as_ref()
    }

    /// Why there is no analysis at q.
    #[must_use]
    pub fn analysis_error(&self) -> Option<&DesignError> {
        self.analysis_error.as_ref()
    }

    /// The ellipsoids and the force polytope at q.
    #[must_use]
    pub fn measures(&self) -> Option<&Measures> {
        self.measures.as_ref()
    }

    /// The acceleration sets at q, for drawing.
    #[must_use]
    pub fn drawn(&self) -> &DrawnPolytopes {
        &self.drawn
    }
}

/// A design pinned for comparison (a planar one or a chain, `D`), placed at the session's
/// configuration (at the middle of its own joint ranges where its joints are others).
#[derive(Debug, Clone)]
pub struct Pinned<D> {
    design: D,
    placed: Placed,
}

impl<D> Pinned<D> {
    /// `design`, whose chain is `chain`, at `q` where it has as many joints.
    pub(crate) fn new(design: D, chain: SerialChain, q: &[f64]) -> Self {
        let q = if q.len() == chain.dof() {
            q.to_vec()
        } else {
            Vec::new()
        };
        Self {
            design,
            placed: Placed::new(chain, q),
        }
    }

    /// Follows the session to `q` where it has as many joints, else stays where it is.
    pub(crate) fn follow(&mut self, q: &[f64]) {
        if q.len() == self.placed.chain().dof() && q != self.placed.q() {
            self.placed.place(q.to_vec());
        }
    }

    /// The pinned design.
    #[must_use]
    pub fn design(&self) -> &D {
        &self.design
    }

    /// Its chain where it is placed, and what is drawn of it there.
    #[must_use]
    pub fn placed(&self) -> &Placed {
        &self.placed
    }
}

/// `q` resized to the chain and held within the joints' stops: the one rule for every
/// arm. A missing joint goes to the middle of its workspace range, or 0.5 rad past it where
/// the range is a whole turn or more (a joint without stops, whose middle is mostly the arm
/// stretched out, a singular pose). A joint with stops is clamped into them; a continuous
/// joint (every planar arm's) is not, and a configuration outside the workspace box stays
/// where the user put it, for the views to say so.
pub(crate) fn fit_q(chain: &SerialChain, mut q: Vec<f64>) -> Vec<f64> {
    q.resize(chain.dof(), f64::NAN);
    for ((x, r), joint) in q
        .iter_mut()
        .zip(chain.workspace().joint_ranges())
        .zip(chain.joints())
    {
        let mid = 0.5 * (r.min + r.max);
        let whole_turn = r.max - r.min >= std::f64::consts::TAU - 1e-9;
        if !x.is_finite() {
            *x = if whole_turn { mid + 0.5 } else { mid };
        }
        if joint.kind != JointKind::Continuous {
            *x = x.clamp(joint.range.min, joint.range.max);
        }
    }
    q
}
