//! `import opspace`: the core from Python, numpy in and out.
//!
//! One arm type for every design (planar or spatial, preset, design file or URDF), one
//! analysis under the names `opspace eval` prints, the workspace figures of many
//! configurations at once on every core without the GIL, and the joint-box summary. Every
//! error the core reports is a `ValueError` with the CLI's one line (the field first).
//!
//! Every arm is analysed as the chain it is (a planar arm as a chain in the plane), the path
//! the explorer and the CLI's spatial commands take: the tool point is 3-D for every arm.

// pyo3 hands a function its arguments by value (it extracts them from Python objects).
#![allow(clippy::needless_pass_by_value)]

use numpy::ndarray::Array2;
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike1, PyArrayLike2};
use opspace::analysis::chain::analyze_chain;
use opspace::analysis::kernel::chain_figures_in;
use opspace::dynamics::chain::ProductTables;
use opspace::model::{AnyDesign, ReadOptions, SerialChain, ToolTask};
use opspace::nalgebra::{DMatrix, DVector};
use opspace::workspace::chain::{chain_summary, DEFAULT_SAMPLES};
use opspace::{DesignError, Figure};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// A core error as Python's `ValueError`, with the field first as the CLI writes it.
fn value_error(e: &DesignError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> Bound<'py, PyAny> {
    Array2::from_shape_fn((m.nrows(), m.ncols()), |(r, c)| m[(r, c)])
        .into_pyarray(py)
        .into_any()
}

fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyAny> {
    v.to_vec().into_pyarray(py).into_any()
}

fn dvector<'py>(py: Python<'py>, v: &DVector<f64>) -> Bound<'py, PyAny> {
    vector(py, v.as_slice())
}

/// Points (k of m coordinates) as a (k, m) array; (0, m) for none.
fn points<'py>(py: Python<'py>, p: &[Vec<f64>], m: usize) -> Bound<'py, PyAny> {
    Array2::from_shape_fn((p.len(), m), |(r, c)| {
        p[r].get(c).copied().unwrap_or(f64::NAN)
    })
    .into_pyarray(py)
    .into_any()
}

/// An ellipsoid as `{"semi_axes": (m,), "axes": (m, m) rows}`, `None` for none.
fn ellipsoid<'py>(
    py: Python<'py>,
    e: Option<&opspace::analysis::measures::Ellipsoid>,
) -> PyResult<Bound<'py, PyAny>> {
    let Some(e) = e else {
        return Ok(py.None().into_bound(py));
    };
    let d = PyDict::new(py);
    d.set_item("semi_axes", vector(py, &e.semi_axes))?;
    d.set_item("axes", points(py, &e.axes, e.semi_axes.len()))?;
    Ok(d.into_any())
}

/// A number as Python gives it back: `None` where it is not finite (the CLI's `null`).
fn number(py: Python<'_>, v: f64) -> Bound<'_, PyAny> {
    if v.is_finite() {
        v.into_pyobject(py)
            .map_or_else(|_| py.None().into_bound(py), Bound::into_any)
    } else {
        py.None().into_bound(py)
    }
}

fn task_of(task: &str) -> PyResult<ToolTask> {
    match task {
        "position" => Ok(ToolTask::position()),
        "pose" => Ok(ToolTask::pose()),
        other => Err(PyValueError::new_err(format!(
            "task: {other:?}: \"position\" (x, y, z) or \"pose\" (x, y, z, rx, ry, rz)"
        ))),
    }
}

/// A robot arm: its design and the validated chain the analyses run on.
#[pyclass(module = "opspace", frozen)]
struct Arm {
    design: AnyDesign,
    chain: SerialChain,
}

impl Arm {
    fn new(design: AnyDesign) -> PyResult<Self> {
        let chain = design.chain().map_err(|e| value_error(&e))?;
        Ok(Self { design, chain })
    }

    fn q_of(&self, q: &PyArrayLike1<'_, f64, AllowTypeChange>) -> Vec<f64> {
        q.as_array().iter().copied().collect()
    }
}

#[pymethods]
impl Arm {
    /// The design's name.
    #[getter]
    fn name(&self) -> String {
        self.design.name().to_owned()
    }

    /// The number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// The task's dimension m (2 or 3 for a planar arm, 3 or 6 for a spatial one).
    #[getter]
    fn task_dim(&self) -> usize {
        self.chain.task_dim()
    }

    /// Whether the design is a planar arm (the `links` form).
    #[getter]
    fn planar(&self) -> bool {
        matches!(self.design, AnyDesign::Planar(_))
    }

    /// The joints' names.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// The home configuration (rad; m for prismatic joints), shape (n,).
    #[getter]
    fn home<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        vector(py, self.chain.home())
    }

    /// The joint ranges, shape (n, 2): lower and upper bound of each joint.
    #[getter]
    fn joint_ranges<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        let r = self.chain.workspace().joint_ranges();
        Array2::from_shape_fn(
            (r.len(), 2),
            |(i, k)| if k == 0 { r[i].min } else { r[i].max },
        )
        .into_pyarray(py)
        .into_any()
    }

    /// The design as the project's JSON (the form it was read in).
    fn to_json(&self) -> String {
        self.design.to_json()
    }

    fn __repr__(&self) -> String {
        format!(
            "opspace.Arm({:?}, {} joints, task of {})",
            self.design.name(),
            self.chain.dof(),
            self.chain.task_dim()
        )
    }

    /// The whole analysis of one configuration `q` (n,) at joint velocities `qd` (n,;
    /// zero by default), under the names `opspace eval` prints.
    ///
    /// Raises `ValueError` naming `q` (or `qd`) for a vector of the wrong length or
    /// outside the joint ranges' limits, and naming the design's field where the core
    /// refuses the configuration (a numerically singular A(q)).
    #[pyo3(signature = (q, qd = None))]
    fn analyze<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike1<'py, f64, AllowTypeChange>,
        qd: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Analysis> {
        let q = self.q_of(&q);
        let qd = qd.map(|v| self.q_of(&v)).unwrap_or_default();
        let a = analyze_chain(&self.chain, &q, &qd).map_err(|e| value_error(&e))?;
        let m = self.chain.task_dim();
        let d = PyDict::new(py);
        let tv = a.transmission_max_speed;
        let measures = a.measures();
        let (s0, sv) = (measures.sigma_min_zero(), measures.sigma_min_max_speed());
        let none = || py.None().into_bound(py);
        let r = a.placement.tool_rotation;
        let entries: Vec<(&str, Bound<'py, PyAny>)> = vec![
            ("design", self.design.name().into_pyobject(py)?.into_any()),
            ("q", vector(py, &a.q)),
            ("qd", vector(py, &a.qd)),
            ("joints", self.joint_names().into_pyobject(py)?.into_any()),
            (
                "tool_in_base",
                vector(py, &a.placement.tool_in_base.to_array()),
            ),
            (
                "tool_rotation",
                points(
                    py,
                    &[
                        r.row(0).to_array().to_vec(),
                        r.row(1).to_array().to_vec(),
                        r.row(2).to_array().to_vec(),
                    ],
                    3,
                ),
            ),
            (
                "singular",
                a.model
                    .lambda
                    .is_none()
                    .into_pyobject(py)?
                    .to_owned()
                    .into_any(),
            ),
            ("kinematic_isotropy", number(py, a.model.kinematic_isotropy)),
            ("jacobian", matrix(py, &a.model.jacobian)),
            ("mass_matrix", matrix(py, &a.model.mass_matrix)),
            ("gravity_torque", dvector(py, &a.gravity_torque)),
            (
                "lam",
                a.model.lambda.as_ref().map_or_else(none, |l| matrix(py, l)),
            ),
            ("jdot_qdot", dvector(py, &a.jdot_qdot)),
            (
                "b_tilde_coriolis",
                a.coriolis_centrifugal
                    .as_ref()
                    .map_or_else(none, |c| matrix(py, &c.coriolis)),
            ),
            (
                "c_tilde_centrifugal",
                a.coriolis_centrifugal
                    .as_ref()
                    .map_or_else(none, |c| matrix(py, &c.centrifugal)),
            ),
            ("gamma_zero", vector(py, &a.gamma_zero.gamma)),
            (
                "saturated_zero",
                a.gamma_zero.saturated.clone().into_pyobject(py)?.into_any(),
            ),
            (
                "gamma_max_speed",
                a.gamma_max_speed
                    .as_ref()
                    .map_or_else(none, |g| vector(py, &g.gamma)),
            ),
            (
                "saturated_max_speed",
                match &a.gamma_max_speed {
                    Some(g) => g.saturated.clone().into_pyobject(py)?.into_any(),
                    None => none(),
                },
            ),
            ("e", matrix(py, &a.model.e)),
            ("e_zero", matrix(py, &a.e_zero)),
            (
                "e_max_speed",
                a.e_max_speed.as_ref().map_or_else(none, |e| matrix(py, e)),
            ),
            ("iso_accel_zero", number(py, a.iso_accel_zero.radius)),
            (
                "iso_accel_zero_direction",
                vector(py, &a.iso_accel_zero.direction),
            ),
            (
                "iso_accel_max_speed",
                number(py, a.iso_accel_max_speed.radius),
            ),
            (
                "iso_accel_max_speed_direction",
                vector(py, &a.iso_accel_max_speed.direction),
            ),
            ("norm_e_zero", number(py, a.transmission_zero.norm)),
            ("cond_e_zero", number(py, a.transmission_zero.condition)),
            (
                "norm_e_max_speed",
                tv.map_or_else(none, |t| number(py, t.norm)),
            ),
            (
                "cond_e_max_speed",
                tv.map_or_else(none, |t| number(py, t.condition)),
            ),
            ("local_cost", number(py, a.local_cost)),
            ("weight", number(py, a.weight)),
            ("polytope_zero", points(py, &a.polytope_zero(), m)),
            ("polytope_max_speed", points(py, &a.polytope_max_speed(), m)),
            (
                "polytope_gravity_biased",
                points(py, &a.polytope_gravity_biased(), m),
            ),
            (
                "manipulability_ellipsoid_zero",
                ellipsoid(py, measures.manipulability_zero.as_ref())?,
            ),
            (
                "manipulability_ellipsoid_max_speed",
                ellipsoid(py, measures.manipulability_max_speed.as_ref())?,
            ),
            (
                "inertia_ellipsoid",
                ellipsoid(py, measures.inertia.as_ref())?,
            ),
            ("sigma_min_zero", s0.map_or_else(none, |s| number(py, s))),
            (
                "sigma_min_max_speed",
                sv.map_or_else(none, |s| number(py, s)),
            ),
            ("force_polytope", points(py, &measures.force.vertices, m)),
            ("iso_force", number(py, measures.force.iso_force)),
            ("iso_force_direction", vector(py, &measures.force.direction)),
        ];
        for (k, v) in entries {
            d.set_item(k, v)?;
        }
        Ok(Analysis { fields: d.unbind() })
    }

    /// The workspace figures of many configurations `Q` (N, n) at zero velocity, on every
    /// core without the GIL: a dict of (N,) arrays named as `opspace map` names them
    /// (`iso_accel_zero`, `iso_accel_max_speed`, `norm_e_zero`, `cond_e_zero`,
    /// `norm_e_max_speed`, `cond_e_max_speed`, `local_cost`, `weight`, `iso_force`), and
    /// `refused`, True where the core refused the configuration (its figures NaN). A
    /// figure that is undefined there (κ of a rank-deficient E, ‖Ev‖ where Ev does not
    /// exist) is NaN, as `eval` prints null.
    ///
    /// Raises `ValueError` for a Q whose rows are not n long.
    fn figures<'py>(
        &self,
        py: Python<'py>,
        q: PyArrayLike2<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let view = q.as_array();
        let (rows, n) = view.dim();
        if n != self.chain.dof() {
            return Err(PyValueError::new_err(format!(
                "Q: each row is a configuration of {} joints, got shape ({rows}, {n})",
                self.chain.dof()
            )));
        }
        let flat: Vec<f64> = view.iter().copied().collect();
        let chain = &self.chain;
        let figures: Vec<Option<[f64; 9]>> = py.detach(|| {
            let one = |tables: &mut ProductTables, q: &[f64]| {
                chain_figures_in(chain, q, tables)
                    .ok()
                    .map(|s| Figure::ALL.map(|f| f.defined(&s).unwrap_or(f64::NAN)))
            };
            if rows < 256 {
                let mut tables = ProductTables::default();
                flat.chunks(n.max(1)).map(|q| one(&mut tables, q)).collect()
            } else {
                flat.par_chunks(n.max(1))
                    .map_init(ProductTables::default, one)
                    .collect()
            }
        });
        let d = PyDict::new(py);
        for (k, f) in Figure::ALL.iter().enumerate() {
            let column: Vec<f64> = figures
                .iter()
                .map(|s| s.map_or(f64::NAN, |s| s[k]))
                .collect();
            d.set_item(f.name(), column.into_pyarray(py))?;
        }
        let refused: Vec<bool> = figures.iter().map(Option::is_none).collect();
        d.set_item("refused", refused.into_pyarray(py))?;
        Ok(d)
    }

    /// A map over two joints `joints` (numbered from 1, as the CLI numbers them) on a grid
    /// of `grid` = (nx, ny) cell centres over their ranges, the other joints at `at` (the
    /// home configuration by default): a dict with `x` (nx,), `y` (ny,) and each figure as
    /// an (ny, nx) array (row iy, column ix; NaN where undefined or refused): `opspace map`
    /// of a chain, for every arm.
    #[pyo3(signature = (joints = (1, 2), grid = (64, 64), at = None))]
    fn map<'py>(
        &self,
        py: Python<'py>,
        joints: (usize, usize),
        grid: (usize, usize),
        at: Option<PyArrayLike1<'py, f64, AllowTypeChange>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let axes = [joints.0, joints.1].map(|j| j.wrapping_sub(1));
        if axes.iter().any(|&j| j >= self.chain.dof()) {
            return Err(PyValueError::new_err(format!(
                "joints: ({}, {}): two joints numbered 1 to {}",
                joints.0,
                joints.1,
                self.chain.dof()
            )));
        }
        let at = at.map(|a| self.q_of(&a));
        let chain = &self.chain;
        let m = py
            .detach(|| {
                opspace::workspace::chain::chain_map(chain, axes, at.as_deref(), [grid.0, grid.1])
            })
            .map_err(|e| value_error(&e))?;
        let (nx, ny) = (m.x.len(), m.y.len());
        let d = PyDict::new(py);
        d.set_item("x", vector(py, &m.x))?;
        d.set_item("y", vector(py, &m.y))?;
        d.set_item("at", vector(py, &m.at))?;
        for f in Figure::ALL {
            let a = Array2::from_shape_fn((ny, nx), |(iy, ix)| {
                m.samples[iy * nx + ix]
                    .and_then(|s| f.defined(&s))
                    .unwrap_or(f64::NAN)
            });
            d.set_item(f.name(), a.into_pyarray(py))?;
        }
        Ok(d)
    }

    /// Where in space the arm is strong: the Cartesian capability map of `samples`
    /// configurations of the joint box (seeded by `seed`) binned into voxels of `voxel` m,
    /// as `opspace capability` writes it. A dict of arrays over the reached voxels (k of
    /// them, in voxel order): `centre` (k, 3), `count` (k,), `orientation_index` (k,),
    /// `{best,mean,worst}_{figure}` (k,) for r0, rv, the isotropic force, ‖E0‖, κ(E0) and
    /// the local cost, and `best_q` (k, n), the configuration of each voxel's best r0.
    #[pyo3(signature = (voxel = 0.05, samples = 1 << 18, seed = 1))]
    fn capability<'py>(
        &self,
        py: Python<'py>,
        voxel: f64,
        samples: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        use opspace::workspace::capability::{
            CapabilityMap, CapabilityRequest, Resolution, Statistic, CAPABILITY_FIGURES,
        };
        let request = CapabilityRequest {
            resolution: Resolution::Edge(voxel),
            samples,
            seed,
        };
        let design = &self.design;
        let map = py
            .detach(|| CapabilityMap::of_design(design, &request))
            .map_err(|e| value_error(&e))?;
        let reached: Vec<usize> = (0..map.grid.len())
            .filter(|&i| map.best_q(i).is_some())
            .collect();
        let n = self.chain.dof();
        let d = PyDict::new(py);
        let centres: Vec<Vec<f64>> = reached
            .iter()
            .map(|&i| map.grid.centre(map.grid.cell(i)).to_vec())
            .collect();
        d.set_item("centre", points(py, &centres, 3))?;
        let column =
            |f: &dyn Fn(usize) -> f64| -> Vec<f64> { reached.iter().map(|&i| f(i)).collect() };
        d.set_item(
            "count",
            column(&|i| f64::from(map.count(i))).into_pyarray(py),
        )?;
        d.set_item(
            "orientation_index",
            column(&|i| {
                map.value(i, Figure::IsoAccelZero, Statistic::Orientation)
                    .unwrap_or(f64::NAN)
            })
            .into_pyarray(py),
        )?;
        for f in CAPABILITY_FIGURES {
            for st in [Statistic::Best, Statistic::Mean, Statistic::Worst] {
                d.set_item(
                    format!("{}_{}", st.name(), f.name()),
                    column(&|i| map.value(i, f, st).unwrap_or(f64::NAN)).into_pyarray(py),
                )?;
            }
        }
        let best: Vec<Vec<f64>> = reached.iter().filter_map(|&i| map.best_q(i)).collect();
        d.set_item("best_q", points(py, &best, n))?;
        d.set_item("voxel", voxel)?;
        d.set_item("samples", samples)?;
        Ok(d)
    }

    /// The workspace summary over the joint box: ā0, āv and the global cost (eq. 27 over
    /// ∫ w) by randomised quasi-Monte Carlo on `samples` configurations with the rotations
    /// seeded by `seed`, with their standard errors: `opspace map --summary` of a chain.
    #[pyo3(signature = (samples = DEFAULT_SAMPLES, seed = 1))]
    fn summary<'py>(
        &self,
        py: Python<'py>,
        samples: usize,
        seed: u64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let chain = &self.chain;
        let s = py
            .detach(|| chain_summary(chain, samples, seed))
            .map_err(|e| value_error(&e))?;
        let d = PyDict::new(py);
        d.set_item("mean_iso_accel_zero", s.mean_iso_accel_zero)?;
        d.set_item("mean_iso_accel_max_speed", s.mean_iso_accel_max_speed)?;
        d.set_item("global_cost", s.global_cost)?;
        let se = PyDict::new(py);
        se.set_item("mean_iso_accel_zero", s.standard_error[0])?;
        se.set_item("mean_iso_accel_max_speed", s.standard_error[1])?;
        se.set_item("global_cost", s.standard_error[2])?;
        d.set_item("standard_error", se)?;
        d.set_item("clamped_share", s.clamped_share)?;
        d.set_item("clamped_cost_share", s.clamped_cost_share)?;
        d.set_item("samples", s.samples)?;
        d.set_item("seed", s.seed)?;
        Ok(d)
    }
}

/// One configuration's analysis: its entries are attributes (`a.iso_accel_zero`,
/// `a.jacobian`) and `to_dict()` gives them all; matrices and vectors are numpy arrays,
/// an undefined value is None (the CLI's null).
#[pyclass(module = "opspace", frozen)]
struct Analysis {
    fields: Py<PyDict>,
}

#[pymethods]
impl Analysis {
    fn __getattr__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.fields.bind(py).get_item(name)?.ok_or_else(|| {
            pyo3::exceptions::PyAttributeError::new_err(format!("Analysis has no {name:?}"))
        })
    }

    fn __dir__(&self, py: Python<'_>) -> Vec<String> {
        self.fields
            .bind(py)
            .keys()
            .iter()
            .filter_map(|k| k.extract::<String>().ok())
            .collect()
    }

    /// Every entry, as a dict (a copy).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.fields.bind(py).copy()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let d = self.fields.bind(py);
        let get = |k: &str| {
            d.get_item(k)
                .ok()
                .flatten()
                .and_then(|v| v.extract::<f64>().ok())
                .map_or_else(|| "None".to_owned(), |v| format!("{v:.4}"))
        };
        format!(
            "opspace.Analysis(iso_accel_zero={}, iso_accel_max_speed={}, iso_force={})",
            get("iso_accel_zero"),
            get("iso_accel_max_speed"),
            get("iso_force")
        )
    }
}

/// A built-in design by name (`opspace.preset_names()` lists them).
#[pyfunction]
fn preset(name: &str) -> PyResult<Arm> {
    let design = AnyDesign::preset(name).ok_or_else(|| {
        PyValueError::new_err(format!(
            "preset: {name:?} is none of {}",
            opspace::model::all_preset_names().join(", ")
        ))
    })?;
    Arm::new(design)
}

/// The built-in designs' names: the planar arms, then the spatial robots.
#[pyfunction]
fn preset_names() -> Vec<&'static str> {
    opspace::model::all_preset_names()
}

/// A design from its JSON text (either form: `links` or `joints`).
#[pyfunction]
fn from_json(text: &str) -> PyResult<Arm> {
    Arm::new(AnyDesign::from_json(text).map_err(|e| value_error(&e))?)
}

/// A design file (`.json`, either form) or a URDF (`.urdf`, or text that opens with `<`):
/// for a URDF its tip link (default: the deepest leaf), the task (`"position"` or
/// `"pose"`) and the angular weight w of eq. 20 (m/rad) of a pose task.
#[pyfunction]
#[pyo3(signature = (path, tip = None, task = None, angular_weight = None))]
fn load(
    path: std::path::PathBuf,
    tip: Option<&str>,
    task: Option<&str>,
    angular_weight: Option<f64>,
) -> PyResult<Arm> {
    let text = read_text(&path)?;
    let options = ReadOptions {
        tip,
        task: task.map(task_of).transpose()?,
        angular_weight,
        actuators: None,
    };
    let (design, _) = AnyDesign::read(&path.to_string_lossy(), &text, &options)
        .map_err(|e| in_file(&e, &path))?;
    Arm::new(design).map_err(|e| PyValueError::new_err(format!("{e} (in {})", path.display())))
}

/// A design file (JSON, either form: `links` or `joints`); a URDF is `load`'s.
#[pyfunction]
fn load_design(path: std::path::PathBuf) -> PyResult<Arm> {
    let design = AnyDesign::from_json(&read_text(&path)?).map_err(|e| in_file(&e, &path))?;
    Arm::new(design).map_err(|e| PyValueError::new_err(format!("{e} (in {})", path.display())))
}

/// A file's text, or a `ValueError` naming `path`.
fn read_text(path: &std::path::Path) -> PyResult<String> {
    std::fs::read_to_string(path)
        .map_err(|e| PyValueError::new_err(format!("path: cannot read {}: {e}", path.display())))
}

/// A design error with the file it comes from.
fn in_file(e: &DesignError, path: &std::path::Path) -> PyErr {
    PyValueError::new_err(format!("{e} (in {})", path.display()))
}

/// The planar study's settings: its constraints (the paper's structural model under
/// `torque_budget`) and options.
fn planar_study(
    start: &opspace::Design,
    torque_budget: Option<f64>,
    objective: &str,
    search: (u64, usize, usize),
) -> PyResult<(
    opspace::optimize::Constraints,
    opspace::optimize::OptimizeOptions,
)> {
    use opspace::optimize::{Constraints, Objective, OptimizeOptions};
    let objective = match objective {
        "iso-accel" => Objective::default_iso_accel(),
        "paper-cost" => Objective::PaperCost,
        other => {
            return Err(PyValueError::new_err(format!(
                "objective: {other:?}: \"iso-accel\" (ā0 + āv) or \"paper-cost\" (eq. 27)"
            )))
        }
    };
    let mut cons = Constraints::paper(start).map_err(|e| value_error(&e))?;
    cons.torque_budget = torque_budget;
    cons.validate(start).map_err(budget_error)?;
    let (seed, max_iterations, restarts) = search;
    let options = OptimizeOptions {
        seed,
        max_iterations,
        restarts,
        ..OptimizeOptions::for_objective(objective)
    };
    Ok((cons, options))
}

/// A spatial study's settings: its constraints and options.
fn chain_study(
    torque_budget: Option<f64>,
    objective: &str,
    search: (u64, usize, usize),
) -> PyResult<(
    opspace::optimize::scaling::ScalingConstraints,
    opspace::optimize::scaling::ScalingOptions,
)> {
    use opspace::optimize::scaling::{ScalingConstraints, ScalingOptions};
    if objective != "iso-accel" {
        return Err(PyValueError::new_err(
            "objective: a spatial arm's study maximises ā0 + āv (\"iso-accel\"); eq. 27's cost is for planar designs",
        ));
    }
    let (seed, max_iterations, restarts) = search;
    Ok((
        ScalingConstraints {
            torque_budget,
            ..ScalingConstraints::default()
        },
        ScalingOptions {
            seed,
            max_iterations,
            restarts,
            ..ScalingOptions::default()
        },
    ))
}

/// A budget error named as the Python argument.
fn budget_error(e: DesignError) -> PyErr {
    if e.field() == "constraints.torque_budget" {
        value_error(&e.with_field("torque_budget"))
    } else {
        value_error(&e)
    }
}

/// A study's figures before and after, as the report dict has them.
struct Figures {
    before: [f64; 2],
    after: [f64; 2],
    torque: [f64; 2],
    converged: bool,
}

impl Figures {
    /// From the box summaries before and after.
    fn of_boxes(
        before: &opspace::workspace::sampling::BoxSummary,
        after: &opspace::workspace::sampling::BoxSummary,
        torque: [f64; 2],
        converged: bool,
    ) -> Self {
        Self {
            before: [before.mean_iso_accel_zero, before.mean_iso_accel_max_speed],
            after: [after.mean_iso_accel_zero, after.mean_iso_accel_max_speed],
            torque,
            converged,
        }
    }
}

fn report(d: &Bound<'_, PyDict>, f: &Figures) -> PyResult<()> {
    d.set_item("mean_iso_accel_zero_before", f.before[0])?;
    d.set_item("mean_iso_accel_zero_after", f.after[0])?;
    d.set_item("mean_iso_accel_max_speed_before", f.before[1])?;
    d.set_item("mean_iso_accel_max_speed_after", f.after[1])?;
    d.set_item("sum_peak_torque_before", f.torque[0])?;
    d.set_item("sum_peak_torque_after", f.torque[1])?;
    d.set_item("converged", f.converged)?;
    Ok(())
}

/// A planar study's report: the optimized arm and its dict.
fn planar_report<'py>(
    py: Python<'py>,
    start: &opspace::Design,
    r: &opspace::optimize::Report,
) -> PyResult<(Arm, Bound<'py, PyDict>)> {
    let d = PyDict::new(py);
    d.set_item("iterations", r.iterations)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("objective", r.objective_name)?;
    d.set_item("cost_before", r.before.objective)?;
    d.set_item("cost_after", r.after.objective)?;
    let (b, a) = (r.before.summary, r.after.summary);
    report(
        &d,
        &Figures {
            before: [b.mean_iso_accel_zero, b.mean_iso_accel_max_speed],
            after: [a.mean_iso_accel_zero, a.mean_iso_accel_max_speed],
            torque: [start.sum_peak_torque(), r.design.sum_peak_torque()],
            converged: r.converged,
        },
    )?;
    Ok((Arm::new(AnyDesign::Planar(r.design.clone()))?, d))
}

/// A spatial study's report: the optimized arm and its dict.
fn chain_report<'py>(
    py: Python<'py>,
    r: &opspace::optimize::scaling::ScalingReport,
) -> PyResult<(Arm, Bound<'py, PyDict>)> {
    let d = PyDict::new(py);
    d.set_item("iterations", r.iterations)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("objective", "iso-accel")?;
    d.set_item("cost_before", r.objective[0])?;
    d.set_item("cost_after", r.objective[1])?;
    d.set_item("torque_factors", r.torque_factors.clone())?;
    d.set_item("length_scales", r.length_scales.clone())?;
    report(
        &d,
        &Figures::of_boxes(&r.before, &r.after, r.sum_peak_torque, r.converged),
    )?;
    Ok((Arm::new(AnyDesign::Chain(r.design.clone()))?, d))
}

/// The design study of `arm` (the paper's sections 5 and 6): for a planar arm its link
/// lengths, masses and actuators under the paper's structural model and `torque_budget`
/// (Σ Γ̄0, N·m; default none), maximising ā0 + āv (`objective="iso-accel"`) or minimising
/// eq. 27's cost (`"paper-cost"`); for a spatial arm its actuators and link lengths under
/// the budget (default its own Σ Γ̄0), maximising ā0 + āv. Returns the optimized arm and
/// the report (ā0, āv and Σ Γ̄0 before and after, the objective, the iterations). Releases
/// the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (arm, torque_budget = None, objective = "iso-accel", seed = 1, max_iterations = 400, restarts = 1))]
fn optimize<'py>(
    py: Python<'py>,
    arm: &Arm,
    torque_budget: Option<f64>,
    objective: &str,
    seed: u64,
    max_iterations: usize,
    restarts: usize,
) -> PyResult<(Arm, Bound<'py, PyDict>)> {
    let search = (seed, max_iterations, restarts);
    match &arm.design {
        AnyDesign::Planar(start) => {
            let (cons, options) = planar_study(start, torque_budget, objective, search)?;
            let r = py
                .detach(|| opspace::optimize::optimize(start, &cons, &options))
                .map_err(budget_error)?;
            planar_report(py, start, &r)
        }
        AnyDesign::Chain(start) => {
            let (cons, options) = chain_study(torque_budget, objective, search)?;
            let r = py
                .detach(|| opspace::optimize::scaling::optimize_chain(start, &cons, &options))
                .map_err(budget_error)?;
            chain_report(py, &r)
        }
    }
}

/// The drive study (`opspace optimize --mass-budget`): per joint a motor and a gear ratio
/// from the catalogue (the built-in one, or the file at `catalogue`), and for a planar arm
/// with `lengths` its link lengths (the reach kept), maximising ā0 + āv with the drives
/// weighing at most `mass_budget` kg together; each joint keeps its operating speed. The
/// drives' mass rides on the link before each joint (`placement="before"`) or on the link
/// it moves (`"after"`). Returns the arm with its drives and the report: ā0, āv before and
/// after, the drive mass, and per joint the motor, gear, ratio, peak torque, torque at
/// speed, top speed, armature and mass. Releases the GIL while it runs.
#[pyfunction]
#[pyo3(signature = (arm, mass_budget, catalogue = None, lengths = true, placement = "before", seed = 1, max_rounds = 6))]
#[allow(clippy::too_many_arguments)] // the study's knobs, as the command line takes them
fn choose_drives<'py>(
    py: Python<'py>,
    arm: &Arm,
    mass_budget: f64,
    catalogue: Option<std::path::PathBuf>,
    lengths: bool,
    placement: &str,
    seed: u64,
    max_rounds: usize,
) -> PyResult<(Arm, Bound<'py, PyDict>)> {
    use opspace::model::actuator::Placement;
    use opspace::optimize::drives::{optimize_drives, DriveConstraints, DriveOptions};
    let mut cons = DriveConstraints::new(mass_budget);
    if let Some(path) = catalogue {
        let text = read_text(&path)?;
        cons.catalogue = opspace::model::catalogue::Catalogue::from_json(&text)
            .map_err(|e| in_file(&e, &path))?;
    }
    cons.lengths = lengths;
    cons.placement = match placement {
        "before" => Placement::Before,
        "after" => Placement::After,
        other => {
            return Err(PyValueError::new_err(format!(
                "placement: {other:?}: \"before\" (the link before the joint) or \"after\" (the link it moves)"
            )))
        }
    };
    let options = DriveOptions {
        seed,
        max_rounds: max_rounds.max(1),
        ..DriveOptions::default()
    };
    let r = py
        .detach(|| optimize_drives(&arm.design, &cons, &options))
        .map_err(|e| {
            if e.field() == "constraints.mass_budget" {
                value_error(&e.with_field("mass_budget"))
            } else {
                value_error(&e)
            }
        })?;
    let d = PyDict::new(py);
    d.set_item("steps", r.steps)?;
    d.set_item("evaluations", r.evaluations)?;
    d.set_item("objective", "iso-accel")?;
    d.set_item("mass_budget", r.mass_budget)?;
    d.set_item("drive_mass", r.drive_mass)?;
    let drives = r
        .choices
        .iter()
        .map(|c| -> PyResult<Bound<'py, PyDict>> {
            let x = PyDict::new(py);
            x.set_item("motor", &c.motor)?;
            x.set_item("gear", &c.gear)?;
            x.set_item("ratio", c.ratio)?;
            x.set_item("peak_torque", c.peak_torque)?;
            x.set_item("torque_at_max_speed", c.torque_at_max_speed)?;
            x.set_item("top_speed", c.top_speed)?;
            x.set_item("armature", c.armature)?;
            x.set_item("mass", c.mass)?;
            Ok(x)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("drives", drives)?;
    report(
        &d,
        &Figures::of_boxes(
            &r.before,
            &r.after,
            [arm.design.sum_peak_torque(), r.design.sum_peak_torque()],
            r.converged,
        ),
    )?;
    Ok((Arm::new(r.design)?, d))
}

/// The torque–acceleration trade-off: [`optimize`] at each of `count` torque budgets from
/// `low` to `high` N·m (`opspace optimize --sweep-budget LOW:HIGH:COUNT`), each budget
/// also started from the previous one's design. A list of (budget, arm, report).
#[pyfunction]
#[pyo3(signature = (arm, low, high, count, objective = "iso-accel", seed = 1, max_iterations = 400, restarts = 1))]
#[allow(clippy::too_many_arguments)] // the study's knobs, as `optimize` takes them
fn sweep<'py>(
    py: Python<'py>,
    arm: &Arm,
    low: f64,
    high: f64,
    count: usize,
    objective: &str,
    seed: u64,
    max_iterations: usize,
    restarts: usize,
) -> PyResult<Vec<(f64, Arm, Bound<'py, PyDict>)>> {
    use opspace::optimize::scaling::ScalingOptimizer;
    use opspace::optimize::BudgetSweep;
    let budgets = opspace::optimize::budgets(low, high, count)
        .map_err(|e| value_error(&e.with_field("low, high, count")))?;
    let search = (seed, max_iterations, restarts);
    let mut out = Vec::with_capacity(budgets.len());
    match &arm.design {
        AnyDesign::Planar(start) => {
            let (cons, options) = planar_study(start, None, objective, search)?;
            let points = py
                .detach(|| opspace::optimize::sweep_budgets(start, &cons, &options, &budgets))
                .map_err(budget_error)?;
            for (b, r) in budgets.iter().zip(&points) {
                let (a, d) = planar_report(py, start, r)?;
                out.push((*b, a, d));
            }
        }
        AnyDesign::Chain(start) => {
            let (cons, options) = chain_study(None, objective, search)?;
            let points = py
                .detach(|| -> Result<_, DesignError> {
                    let mut s =
                        BudgetSweep::<ScalingOptimizer>::new(start, &cons, &options, &budgets)?;
                    while s.step()? {}
                    Ok(s.into_points())
                })
                .map_err(budget_error)?;
            for (b, r) in budgets.iter().zip(&points) {
                let (a, d) = chain_report(py, r)?;
                out.push((*b, a, d));
            }
        }
    }
    Ok(out)
}

/// The module: `opspace.preset`, `opspace.load`, `opspace.from_json`, `opspace.Arm`.
#[pymodule]
fn _opspace(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Arm>()?;
    m.add_class::<Analysis>()?;
    m.add_function(wrap_pyfunction!(preset, m)?)?;
    m.add_function(wrap_pyfunction!(preset_names, m)?)?;
    m.add_function(wrap_pyfunction!(from_json, m)?)?;
    m.add_function(wrap_pyfunction!(load, m)?)?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(choose_drives, m)?)?;
    m.add_function(wrap_pyfunction!(load_design, m)?)?;
    m.add("DEFAULT_SAMPLES", DEFAULT_SAMPLES)?;
    Ok(())
}
