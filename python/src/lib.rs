//! `cdpr._core`: the compiled half of the `cdpr` Python package, on the same solver core as the
//! command line.
//!
//! Every function here takes inputs the Python layer (`cdpr/__init__.py`) has already normalised:
//! C-contiguous float64 arrays of the documented shapes, broadcast to one row per pose. Batches run
//! on rayon with the GIL released; each worker keeps its own kinematics buffers and tension solver,
//! so a batch allocates per worker, not per pose. Bad input raises `ValueError` with the command
//! line's one-line message (naming the row of a batch); an internal failure raises `RuntimeError`.
//! A pose the robot cannot serve is a status in the result, never an exception.

use std::collections::HashMap;
use std::sync::Arc;

use cdpr_core::cable::{model_statics, CableModel};
use cdpr_core::kinematics::{
    check_inside_frame, outside_box, points_outside_frame, CableState, PackedCables,
};
use cdpr_core::model_file::{
    builtin_robot, load_robot, robot_from_toml, robot_to_toml, BUILTIN_ROBOTS,
};
use cdpr_core::model_json::{robot_from_json, robot_to_json};
use cdpr_core::pose::checked_vector;
use cdpr_core::report::{SimulateReport, SolveReport, TrajectoryReport};
use cdpr_core::request::plan::{via_from, PlanSettings};
use cdpr_core::request::simulate::{self as core_simulate, SimulateRequest};
use cdpr_core::request::trajectory::{self as core_trajectory, TrajectoryRequest};
use cdpr_core::tension::{TensionMethod, TensionSolver, TensionStatus};
use cdpr_core::workspace::{
    tilt_orientations, PointEvaluator, WorkspaceGrid, WorkspaceOptions, WorkspaceWrench,
};
use cdpr_core::{assess, gravity_wrench, weight_included, Pose, Robot, Scenario, Wrench};
use nalgebra::{Vector3, Vector6};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyList, PyString};
use rayon::prelude::*;
use serde_json::Value;

/// The statuses of [`Robot::tensions`], in the order of the codes it returns. The first seven are
/// the tension solver's; `outside-frame` marks a pose whose platform leaves the frame's box, and
/// `invalid-pose` one the kinematics cannot serve (a cable of zero length).
const STATUS_NAMES: [&str; 9] = [
    "feasible",
    "outside-limits",
    "infeasible",
    "singular",
    "method-failed",
    "unbounded",
    "solver-failed",
    "outside-frame",
    "invalid-pose",
];
const OUTSIDE_FRAME: u8 = 7;
const INVALID_POSE: u8 = 8;

fn status_code(status: &TensionStatus) -> u8 {
    let kind = status.kind();
    STATUS_NAMES
        .iter()
        .position(|n| *n == kind)
        .and_then(|i| u8::try_from(i).ok())
        .unwrap_or(INVALID_POSE)
}

/// What went wrong with one pose of a batch: its row, and the core's error.
#[derive(Debug, thiserror::Error)]
#[error("pose {pose}: {source}")]
struct PoseError {
    /// The row, 0-based as in the arrays.
    pose: usize,
    /// Why.
    #[source]
    source: cdpr_core::Error,
}

impl PoseError {
    /// An error of pose `pose`, for `map_err`.
    fn at(pose: usize) -> impl FnOnce(cdpr_core::Error) -> Self {
        move |source| Self { pose, source }
    }
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A typed report as a JSON value (what `to_py` and `document_to_py` convert).
fn json_of(report: &impl serde::Serialize) -> PyResult<Value> {
    serde_json::to_value(report).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// A JSON value as the equivalent Python object (dicts, lists, floats, ints, str, None).
fn to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    // One lock for the whole document: its keys come from the cache below. Never waited for:
    // should it be held (a finaliser run by the garbage collector inside a conversion, calling
    // back in on the same thread), this document makes its own keys.
    match KEYS.try_lock() {
        Ok(mut keys) => to_py_with(py, v, &mut keys),
        Err(_) => to_py_with(py, v, &mut HashMap::new()),
    }
}

/// The Python strings of the documents' keys, made once: a key (`"tensions"`, `"lengths"`, …)
/// then costs a lookup and no new string, and the dict reuses the string's cached hash. The
/// documents have a fixed set of keys; anything past [`KEYS_CACHED`] keys is made per call.
static KEYS: std::sync::LazyLock<std::sync::Mutex<HashMap<String, Py<PyString>>>> =
    std::sync::LazyLock::new(Default::default);

/// At most this many keys are kept.
const KEYS_CACHED: usize = 4096;

fn to_py_with(
    py: Python<'_>,
    v: &Value,
    keys: &mut HashMap<String, Py<PyString>>,
) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::Number(n) => number(py, n)?,
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        // A list of floats (most of a document: lengths, J_inv rows, tensions, stiffness) straight
        // from the numbers, without a list of converted items in between.
        Value::Array(items)
            if items
                .iter()
                .all(|i| matches!(i, Value::Number(n) if n.is_f64())) =>
        {
            PyList::new(py, items.iter().map(|i| i.as_f64().unwrap_or(f64::NAN)))?
                .into_any()
                .unbind()
        }
        Value::Array(items) => {
            // Built at its final length in one call (no append and regrowth per item).
            let items = items
                .iter()
                .map(|item| to_py_with(py, item, keys))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                let value = to_py_with(py, item, keys)?;
                match keys.get(k) {
                    Some(key) => dict.set_item(key.bind(py), value)?,
                    None => {
                        let key = PyString::new(py, k);
                        dict.set_item(&key, value)?;
                        if keys.len() < KEYS_CACHED {
                            keys.insert(k.clone(), key.unbind());
                        }
                    }
                }
            }
            dict.into_any().unbind()
        }
    })
}

/// A JSON number as a Python `int` (when it is one) or `float`.
fn number(py: Python<'_>, n: &serde_json::Number) -> PyResult<Py<PyAny>> {
    Ok(match n.as_i64() {
        Some(i) => i.into_pyobject(py)?.into_any().unbind(),
        None => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN))
            .into_any()
            .unbind(),
    })
}

/// Rows of a C-contiguous `(n, width)` array as one slice, checked.
fn rows<'a>(a: &'a PyReadonlyArray2<'_, f64>, width: usize, what: &str) -> PyResult<&'a [f64]> {
    let shape = a.shape();
    if shape[1] != width {
        return Err(value_error(format!(
            "{what} must have {width} columns, got an array of shape ({}, {})",
            shape[0], shape[1]
        )));
    }
    a.as_slice()
        .map_err(|_| PyRuntimeError::new_err(format!("{what} is not C-contiguous")))
}

/// The poses of a batch: positions `(n, 3)` and optional orientations `(n, 3)` roll-pitch-yaw in
/// degrees or `(n, 4)` quaternions w, x, y, z.
struct Poses<'a> {
    positions: &'a [f64],
    rpy_deg: Option<&'a [f64]>,
    quaternions: Option<&'a [f64]>,
}

impl Poses<'_> {
    fn len(&self) -> usize {
        self.positions.len() / 3
    }

    fn check(&self) -> PyResult<()> {
        let n = self.len();
        let count = |s: Option<&[f64]>, w: usize| s.map_or(n, |s| s.len() / w);
        if count(self.rpy_deg, 3) != n || count(self.quaternions, 4) != n {
            return Err(value_error(
                "positions and orientations must have the same number of rows",
            ));
        }
        if self.rpy_deg.is_some() && self.quaternions.is_some() {
            return Err(value_error("give rpy_deg or quaternions, not both"));
        }
        Ok(())
    }

    fn pose(&self, i: usize) -> Result<Pose, PoseError> {
        let p = &self.positions[3 * i..3 * i + 3];
        let position = [p[0], p[1], p[2]];
        let pose = match (self.rpy_deg, self.quaternions) {
            (_, Some(q)) => {
                let q = &q[4 * i..4 * i + 4];
                Pose::from_quaternion(position, [q[0], q[1], q[2], q[3]])
            }
            (Some(r), None) => {
                let r = &r[3 * i..3 * i + 3];
                Pose::from_rpy_deg(position, [r[0], r[1], r[2]])
            }
            (None, None) => checked_vector("position", position).map(Pose::from_position),
        };
        pose.map_err(PoseError::at(i))
    }
}

fn poses<'a>(
    positions: &'a PyReadonlyArray2<'_, f64>,
    rpy_deg: &'a Option<PyReadonlyArray2<'_, f64>>,
    quaternions: &'a Option<PyReadonlyArray2<'_, f64>>,
) -> PyResult<Poses<'a>> {
    let p = Poses {
        positions: rows(positions, 3, "positions")?,
        rpy_deg: rpy_deg
            .as_ref()
            .map(|a| rows(a, 3, "rpy_deg"))
            .transpose()?,
        quaternions: quaternions
            .as_ref()
            .map(|a| rows(a, 4, "quaternions"))
            .transpose()?,
    };
    p.check()?;
    Ok(p)
}

fn parse_method(method: &str) -> PyResult<TensionMethod> {
    method.parse().map_err(value_error)
}

/// Tensions `(n, N)` and status codes `(n,)` of a batch.
type TensionsAndCodes<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<u8>>);

/// The robot with every cable's limits overridden where given (borrowed when nothing changes).
fn with_limits(
    robot: &Robot,
    min: Option<f64>,
    max: Option<f64>,
) -> PyResult<std::borrow::Cow<'_, Robot>> {
    if min.is_none() && max.is_none() {
        return Ok(std::borrow::Cow::Borrowed(robot));
    }
    let mut r = robot.clone();
    if let Some(m) = min {
        if !(m.is_finite() && m >= 0.0) {
            return Err(value_error(format!(
                "tension_min must be a finite number of N, at least 0, got {m}"
            )));
        }
    }
    if max.is_some_and(f64::is_nan) {
        return Err(value_error("tension_max must be a number of N (or inf)"));
    }
    r.set_all_limits(min, max).map_err(value_error)?;
    Ok(std::borrow::Cow::Owned(r))
}

/// Batches smaller than this run on the calling thread: handing a few poses to the rayon pool
/// costs more than solving them.
const PARALLEL_MIN_POSES: usize = 64;

/// Runs `op(i, chunk, state)` over the `chunk`-sized pieces of `out`, in parallel for large batches,
/// with one `init()` state per worker; the first error wins.
fn for_each_pose<T: Send, S>(
    out: &mut [T],
    chunk: usize,
    init: impl Fn() -> S + Sync + Send,
    op: impl Fn(&mut S, usize, &mut [T]) -> Result<(), PoseError> + Sync + Send,
) -> Result<(), PoseError> {
    let chunk = chunk.max(1);
    if out.len() / chunk < PARALLEL_MIN_POSES {
        let mut state = init();
        return out
            .chunks_mut(chunk)
            .enumerate()
            .try_for_each(|(i, c)| op(&mut state, i, c));
    }
    out.par_chunks_mut(chunk)
        .enumerate()
        .try_for_each_init(init, |state, (i, c)| op(state, i, c))
}

/// A number as a flag's text: the shortest decimal that reads back exactly, and `nan`, `inf`,
/// `-inf` as Python writes them.
fn float_text(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        x.to_string()
    }
}

/// Keyword options of `trajectory` and `simulate`, named as the command line's flags (`max_speed`
/// for `--max-speed`), read into the core's requests: numbers as numbers, names as text. A number
/// that is not finite gets the command line's message for the same flag, so that both interfaces
/// say the same; every other check is the core's, shared by both.
struct Options<'py> {
    dict: Bound<'py, PyDict>,
    used: Vec<&'static str>,
}

/// The command line's flag of a keyword: `--max-speed` for `max_speed`.
fn flag_of(key: &str) -> String {
    format!("--{}", key.replace('_', "-"))
}

impl<'py> Options<'py> {
    /// The value of `key` unless absent or None.
    fn get(&mut self, key: &'static str) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.used.push(key);
        Ok(self.dict.get_item(key)?.filter(|v| !v.is_none()))
    }

    /// Numbers (one or a sequence), each finite.
    fn numbers(&mut self, key: &'static str) -> PyResult<Option<Vec<f64>>> {
        let Some(v) = self.get(key)? else {
            return Ok(None);
        };
        let xs = if let Ok(x) = v.extract::<f64>() {
            vec![x]
        } else if let Ok(xs) = v.extract::<Vec<f64>>() {
            xs
        } else {
            return Err(value_error(format!(
                "{key} must be a number (or a sequence of numbers), got {}",
                v.get_type().name()?
            )));
        };
        if let Some((i, x)) = xs.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(value_error(format!(
                "{}: entry {} is {}; only finite numbers are allowed",
                flag_of(key),
                i + 1,
                float_text(*x)
            )));
        }
        Ok(Some(xs))
    }

    /// One finite number.
    fn number(&mut self, key: &'static str) -> PyResult<Option<f64>> {
        match self.numbers(key)? {
            None => Ok(None),
            Some(xs) if xs.len() == 1 => Ok(Some(xs[0])),
            Some(xs) => Err(value_error(format!(
                "{} needs 1 comma-separated numbers, got {}",
                flag_of(key),
                xs.len()
            ))),
        }
    }

    /// `N` finite numbers.
    fn array<const N: usize>(&mut self, key: &'static str) -> PyResult<Option<[f64; N]>> {
        match self.numbers(key)? {
            None => Ok(None),
            Some(xs) => <[f64; N]>::try_from(xs.as_slice()).map(Some).map_err(|_| {
                value_error(format!(
                    "{} needs {N} comma-separated numbers, got {}",
                    flag_of(key),
                    xs.len()
                ))
            }),
        }
    }

    /// A tension limit: a number, `inf` allowed for the greatest.
    fn limit(&mut self, key: &'static str, allow_inf: bool) -> PyResult<Option<f64>> {
        let Some(v) = self.get(key)? else {
            return Ok(None);
        };
        let x: f64 = v
            .extract()
            .map_err(|_| value_error(format!("{key} must be a number of N")))?;
        if x.is_nan() || (!allow_inf && x.is_infinite()) || x == f64::NEG_INFINITY {
            return Err(value_error(format!(
                "{}: '{}' is not allowed here",
                flag_of(key),
                float_text(x)
            )));
        }
        Ok(Some(x))
    }

    /// A name (a profile, a method, a file).
    fn text(&mut self, key: &'static str) -> PyResult<Option<String>> {
        match self.get(key)? {
            None => Ok(None),
            Some(v) => v
                .extract::<String>()
                .map(Some)
                .map_err(|_| value_error(format!("{key} must be a str"))),
        }
    }

    fn flag(&mut self, key: &'static str) -> PyResult<bool> {
        match self.get(key)? {
            Some(v) => v
                .extract::<bool>()
                .map_err(|_| value_error(format!("{key} must be True or False"))),
            None => Ok(false),
        }
    }

    fn count(&mut self, key: &'static str) -> PyResult<Option<usize>> {
        match self.get(key)? {
            Some(v) => v
                .extract::<usize>()
                .map(Some)
                .map_err(|_| value_error(format!("{key} must be a positive whole number"))),
            None => Ok(None),
        }
    }

    fn vias(&mut self) -> PyResult<Vec<cdpr_core::trajectory::Via>> {
        let Some(v) = self.get("vias")? else {
            return Ok(Vec::new());
        };
        let rows: Vec<Vec<f64>> = v.extract().map_err(|_| {
            value_error("vias must be a sequence of rows x, y, z[, roll, pitch, yaw]")
        })?;
        rows.iter()
            .enumerate()
            .map(|(k, r)| via_from(&format!("--via {}", k + 1), r).map_err(value_error))
            .collect()
    }

    /// The path settings.
    fn plan(&mut self) -> PyResult<PlanSettings> {
        Ok(PlanSettings {
            vias: self.vias()?,
            task: self.text("task")?.map(Into::into),
            profile: self.text("profile")?,
            max_speed: self.number("max_speed")?,
            max_accel: self.number("max_accel")?,
            max_jerk: self.number("max_jerk")?,
            max_angular_speed: self.number("max_angular_speed")?,
            max_angular_accel: self.number("max_angular_accel")?,
            max_angular_jerk: self.number("max_angular_jerk")?,
            cable_speed_max: self.number("cable_speed_max")?,
            cable_accel_max: self.number("cable_accel_max")?,
            grid: self.count("grid")?,
            pass_through: self.flag("pass_through")?,
            verify_simulation: self.flag("verify_simulation")?,
            max_tracking_error: self.number("max_tracking_error")?,
            cable_jerk_max: self.number("cable_jerk_max")?,
            tension_rate_max: self.number("tension_rate_max")?,
        })
    }

    /// Errors on a key no flag takes.
    fn finish(self) -> PyResult<()> {
        for (k, _) in self.dict.iter() {
            let k: String = k.extract()?;
            if !self.used.contains(&k.as_str()) {
                return Err(value_error(format!("unknown option '{k}'")));
            }
        }
        Ok(())
    }
}

/// A JSON array of numbers (or nulls) as floats, NaN for null; `None` if anything else is in it.
fn floats(items: &[Value]) -> Option<Vec<f64>> {
    items
        .iter()
        .map(|v| match v {
            Value::Null => Some(f64::NAN),
            Value::Number(n) => n.as_f64(),
            _ => None,
        })
        .collect()
}

/// One column of a list of samples: floats `(n,)`, rows of floats `(n, k)`, or a list (text).
fn column(py: Python<'_>, values: &[Value]) -> PyResult<Py<PyAny>> {
    if let Some(xs) = floats(values) {
        return Ok(PyArray1::from_vec(py, xs).into_any().unbind());
    }
    let rows: Option<Vec<Vec<f64>>> = values
        .iter()
        .map(|v| v.as_array().and_then(|a| floats(a)))
        .collect();
    if let Some(rows) = rows {
        let width = rows.first().map_or(0, Vec::len);
        if rows.iter().all(|r| r.len() == width) {
            let n = rows.len();
            let flat: Vec<f64> = rows.into_iter().flatten().collect();
            return Ok(PyArray1::from_vec(py, flat)
                .reshape([n, width])?
                .into_any()
                .unbind());
        }
    }
    to_py(py, &Value::Array(values.to_vec()))
}

/// A `trajectory --json` or `simulate --json` document as a dict: `samples` as a dict of columns
/// (keys of the samples; `{}` when there are none), lists of numbers as float arrays, the rest as
/// `to_py` gives it.
fn document_to_py(py: Python<'_>, doc: &Value) -> PyResult<Py<PyAny>> {
    let Value::Object(map) = doc else {
        return to_py(py, doc);
    };
    let d = PyDict::new(py);
    for (k, v) in map {
        match v {
            Value::Array(items) if k == "samples" => {
                let cols = PyDict::new(py);
                if let Some(Value::Object(first)) = items.first() {
                    for key in first.keys() {
                        let values: Vec<Value> = items
                            .iter()
                            .map(|s| s.get(key).cloned().unwrap_or(Value::Null))
                            .collect();
                        cols.set_item(key, column(py, &values)?)?;
                    }
                }
                d.set_item(k, cols)?;
            }
            Value::Array(items) if floats(items).is_some() => {
                d.set_item(k, column(py, items)?)?;
            }
            _ => d.set_item(k, to_py(py, v)?)?,
        }
    }
    Ok(d.into_any().unbind())
}

/// The obstacles of a room and the clearance kept from them (`core::room::Room`): read from an
/// obstacles file (`Room.load`), its text (`Room.from_toml`), or made empty.
#[pyclass(name = "Room", module = "cdpr._core", frozen)]
struct PyRoom {
    room: Arc<cdpr_core::room::Room>,
}

#[pymethods]
impl PyRoom {
    /// Reads an obstacles file (TOML `[[obstacle]]` boxes, `clearance`).
    #[staticmethod]
    fn load(path: &str) -> PyResult<Self> {
        let room = cdpr_core::room::Room::read(std::path::Path::new(path)).map_err(value_error)?;
        Ok(Self {
            room: Arc::new(room),
        })
    }

    /// Reads the text of an obstacles file.
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        let room = cdpr_core::room::Room::from_toml(text, "text").map_err(value_error)?;
        Ok(Self {
            room: Arc::new(room),
        })
    }

    /// The same obstacles with another clearance, m.
    fn with_clearance(&self, clearance: f64) -> PyResult<Self> {
        if !(clearance.is_finite() && (0.0..=10.0).contains(&clearance)) {
            return Err(value_error(format!(
                "clearance must lie in 0..10 m, got {clearance}"
            )));
        }
        let mut room = (*self.room).clone();
        room.clearance = clearance;
        Ok(Self {
            room: Arc::new(room),
        })
    }

    /// The clearance, m.
    #[getter]
    fn clearance(&self) -> f64 {
        self.room.clearance
    }

    /// The obstacles as dicts: `name`, `center` (m), `size` (m, full edges), `quaternion`
    /// (w, x, y, z); a mesh also `mesh` (its file) and `triangles` (for a box both None), its
    /// center and size those of its bounds.
    fn obstacles(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let list = PyList::empty(py);
        for o in &self.room.obstacles {
            let d = PyDict::new(py);
            let c = &o.cuboid;
            d.set_item("name", &o.name)?;
            d.set_item("center", [c.center.x, c.center.y, c.center.z])?;
            d.set_item("size", [2.0 * c.half.x, 2.0 * c.half.y, 2.0 * c.half.z])?;
            d.set_item(
                "quaternion",
                [c.rotation.w, c.rotation.i, c.rotation.j, c.rotation.k],
            )?;
            // A mesh: its file and triangle count (center, size: its bounds).
            d.set_item(
                "mesh",
                o.mesh.as_ref().map(|m| m.source.path.display().to_string()),
            )?;
            d.set_item("triangles", o.mesh.as_ref().map(|m| m.triangles().len()))?;
            list.append(d)?;
        }
        Ok(list.into_any().unbind())
    }

    fn __len__(&self) -> usize {
        self.room.obstacles.len()
    }
}

/// A robot model: cables, platform, payload, gripper. Build one with `Robot.builtin(name)`,
/// `Robot.load(path)` (TOML, CASPR XML, WireX .wcrfx), `Robot.from_dict(d)` or
/// `Robot.from_toml(text)`.
#[pyclass(name = "Robot", module = "cdpr._core", frozen)]
struct PyRobot {
    robot: Arc<Robot>,
    packed: Arc<PackedCables>,
}

impl PyRobot {
    fn new(robot: Robot) -> Self {
        let packed = Arc::new(PackedCables::new(&robot));
        Self {
            robot: Arc::new(robot),
            packed,
        }
    }
}

#[pymethods]
impl PyRobot {
    /// A built-in robot: `seed8` (the seed report's robot), `seed6`, `ipanema2`.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        builtin_robot(name).map(Self::new).ok_or_else(|| {
            let names: Vec<&str> = BUILTIN_ROBOTS.iter().map(|(n, _)| *n).collect();
            value_error(format!(
                "no built-in robot named '{name}' (built-in robots: {})",
                names.join(", ")
            ))
        })
    }

    /// The built-in robots' names.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        BUILTIN_ROBOTS.iter().map(|(n, _)| *n).collect()
    }

    /// A robot from a file: our TOML, a CASPR cables `.xml` or a WireX `.wcrfx` (or a built-in name).
    #[staticmethod]
    fn load(path: &str) -> PyResult<Self> {
        load_robot(path).map(Self::new).map_err(value_error)
    }

    /// A robot from TOML text (the robot file format).
    #[staticmethod]
    fn from_toml(text: &str) -> PyResult<Self> {
        robot_from_toml(text, "toml text")
            .map(Self::new)
            .map_err(value_error)
    }

    /// A robot from the JSON text of its model dict (what `to_dict` gives, as JSON).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let v: Value = serde_json::from_str(text)
            .map_err(|e| value_error(format!("robot dict: not valid JSON: {e}")))?;
        robot_from_json(&v).map(Self::new).map_err(value_error)
    }

    /// The model as TOML text.
    fn to_toml(&self) -> String {
        robot_to_toml(&self.robot)
    }

    /// The model as JSON text (the `robot show --json` document).
    fn to_json(&self) -> String {
        robot_to_json(&self.robot).to_string()
    }

    /// The model as a dict (the `robot show --json` document).
    fn to_dict(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &robot_to_json(&self.robot))
    }

    /// The same robot carrying a payload of `mass` kg of the same shape (its inertia scales with
    /// the mass).
    fn with_payload_mass(&self, mass: f64) -> PyResult<Self> {
        self.robot
            .with_payload_mass(mass)
            .map(Self::new)
            .map_err(value_error)
    }

    /// Payload mass, kg.
    #[getter]
    fn payload_mass(&self) -> f64 {
        self.robot.payload_mass
    }

    /// Short name, e.g. `seed8`.
    #[getter]
    fn name(&self) -> String {
        self.robot.name.clone()
    }

    /// Number of cables N.
    #[getter]
    fn num_cables(&self) -> usize {
        self.robot.n_cables()
    }

    /// The home position, m.
    #[getter]
    fn home_position(&self) -> [f64; 3] {
        let h = self.robot.home_position;
        [h.x, h.y, h.z]
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot('{}', {} cables)",
            self.robot.name,
            self.robot.n_cables()
        )
    }

    /// One pose, solved as `cdpr solve --json` does (through `core::assess`, the one solve step);
    /// the same document as a dict.
    #[pyo3(signature = (position, rpy_deg, quaternion, wrench, gravity, method, tension_min, tension_max, twist))]
    #[allow(clippy::too_many_arguments)]
    fn solve(
        &self,
        py: Python<'_>,
        position: [f64; 3],
        rpy_deg: Option<[f64; 3]>,
        quaternion: Option<[f64; 4]>,
        wrench: Option<[f64; 6]>,
        gravity: Option<bool>,
        method: &str,
        tension_min: Option<f64>,
        tension_max: Option<f64>,
        twist: Option<[f64; 6]>,
    ) -> PyResult<Py<PyAny>> {
        let method = parse_method(method)?;
        let robot = with_limits(&self.robot, tension_min, tension_max)?.into_owned();
        let pose = match (rpy_deg, quaternion) {
            (Some(_), Some(_)) => return Err(value_error("give rpy_deg or quaternion, not both")),
            (_, Some(q)) => Pose::from_quaternion(position, q),
            (Some(r), None) => Pose::from_rpy_deg(position, r),
            (None, None) => checked_vector("position", position).map(Pose::from_position),
        }
        .map_err(value_error)?;
        check_inside_frame(&robot, &pose).map_err(value_error)?;
        let gravity = weight_included(wrench.is_some(), gravity);
        let wrench = match wrench {
            Some(w) => Wrench::from_array(w).map_err(value_error)?,
            None => Wrench::zero(),
        };
        let twist = twist
            .map(|t| {
                if t.iter().all(|x| x.is_finite()) {
                    Ok(Vector6::from_column_slice(&t))
                } else {
                    Err(value_error("twist must be six finite numbers"))
                }
            })
            .transpose()?;
        let scenario = Scenario {
            wrench,
            gravity,
            method,
            twist,
            ..Scenario::new(robot, pose)
        };
        let a = assess(&scenario);
        let (Some(cables), Some(solution)) = (&a.cables, &a.solution) else {
            return Err(value_error(a.verdict.text()));
        };
        let statics = model_statics(
            &a.robot,
            cables,
            &a.pose,
            &a.wrench,
            a.method,
            solution,
            CableModel::Ideal,
        );
        let report = SolveReport::new(&a, &statics)
            .ok_or_else(|| PyRuntimeError::new_err("a solved pose without a report"))?;
        to_py(py, &json_of(&report)?)
    }

    /// Cable lengths `(n, N)`, m, for poses `(n, 3)` with optional orientations.
    #[pyo3(signature = (positions, rpy_deg, quaternions))]
    fn lengths<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
        rpy_deg: Option<PyReadonlyArray2<'py, f64>>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let poses = poses(&positions, &rpy_deg, &quaternions)?;
        let n = poses.len();
        let nc = self.robot.n_cables();
        let mut out = vec![0.0; n * nc];
        let packed = &self.packed;
        py.detach(|| {
            for_each_pose(
                &mut out,
                nc,
                || CableState::with_capacity(nc),
                |state, i, row| {
                    let pose = poses.pose(i)?;
                    packed.ik_into(&pose, state).map_err(PoseError::at(i))?;
                    row.copy_from_slice(&state.lengths);
                    Ok(())
                },
            )
        })
        .map_err(value_error)?;
        PyArray1::from_vec(py, out).reshape([n, nc])
    }

    /// Rows of `J_inv` for each pose: `(n, N, 6)`.
    #[pyo3(signature = (positions, rpy_deg, quaternions))]
    fn jacobians<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
        rpy_deg: Option<PyReadonlyArray2<'py, f64>>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let poses = poses(&positions, &rpy_deg, &quaternions)?;
        let n = poses.len();
        let nc = self.robot.n_cables();
        let mut out = vec![0.0; n * nc * 6];
        let packed = &self.packed;
        py.detach(|| {
            for_each_pose(
                &mut out,
                nc * 6,
                || CableState::with_capacity(nc),
                |state, i, block| {
                    let pose = poses.pose(i)?;
                    packed.ik_into(&pose, state).map_err(PoseError::at(i))?;
                    for c in 0..nc {
                        for k in 0..6 {
                            block[6 * c + k] = state.jacobian[(c, k)];
                        }
                    }
                    Ok(())
                },
            )
        })
        .map_err(value_error)?;
        PyArray1::from_vec(py, out).reshape([n, nc, 6])
    }

    /// Tensions `(n, N)` (N; NaN where the pose cannot be served) and status codes `(n,)` (indices
    /// into `STATUS_NAMES`) for poses and wrenches `(n, 6)`.
    #[pyo3(signature = (positions, rpy_deg, quaternions, wrenches, gravity, method, tension_min, tension_max))]
    #[allow(clippy::too_many_arguments)]
    fn tensions<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
        rpy_deg: Option<PyReadonlyArray2<'py, f64>>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
        wrenches: Option<PyReadonlyArray2<'py, f64>>,
        gravity: Option<bool>,
        method: &str,
        tension_min: Option<f64>,
        tension_max: Option<f64>,
    ) -> PyResult<TensionsAndCodes<'py>> {
        let method = parse_method(method)?;
        let robot = with_limits(&self.robot, tension_min, tension_max)?;
        let poses = poses(&positions, &rpy_deg, &quaternions)?;
        let n = poses.len();
        let wrenches = wrenches
            .as_ref()
            .map(|w| rows(w, 6, "wrenches"))
            .transpose()?;
        if wrenches.is_some_and(|w| w.len() / 6 != n) {
            return Err(value_error(
                "wrenches must have one row per pose (shape (n, 6))",
            ));
        }
        // The load rule: the weight unless wrenches alone are given.
        let gravity = weight_included(wrenches.is_some(), gravity);
        if let Some(i) = wrenches.and_then(|w| w.iter().position(|x| !x.is_finite())) {
            return Err(value_error(format!(
                "wrench {}: every component must be a finite number",
                i / 6
            )));
        }
        let nc = robot.n_cables();
        let (t_min, t_max) = (robot.tension_min(), robot.tension_max());
        // One row per pose: the N tensions, then the status code (as f64, split off below).
        let mut out = vec![f64::NAN; n * (nc + 1)];
        let packed = &self.packed;
        let robot = &*robot;
        let bounds = robot.frame_bounds();
        py.detach(|| {
            for_each_pose(
                &mut out,
                nc + 1,
                || (CableState::with_capacity(nc), TensionSolver::new()),
                |(state, solver), i, row| {
                    let pose = poses.pose(i)?;
                    // The inverse kinematics first: the frame test reads the platform points it
                    // computed. A pose it refuses (a zero-length cable) is tested on its own.
                    let ik = packed.ik_into(&pose, state);
                    let outside = match ik {
                        Ok(()) => state
                            .platform_points_world
                            .iter()
                            .any(|p| outside_box(&bounds, p)),
                        Err(_) => !points_outside_frame(robot, &pose).is_empty(),
                    };
                    if outside {
                        row[nc] = f64::from(OUTSIDE_FRAME);
                        return Ok(());
                    }
                    if ik.is_err() {
                        row[nc] = f64::from(INVALID_POSE);
                        return Ok(());
                    }
                    let mut w = match wrenches {
                        Some(ws) => Wrench {
                            force: Vector3::new(ws[6 * i], ws[6 * i + 1], ws[6 * i + 2]),
                            moment: Vector3::new(ws[6 * i + 3], ws[6 * i + 4], ws[6 * i + 5]),
                        },
                        None => Wrench::zero(),
                    };
                    if gravity {
                        w = w + gravity_wrench(robot, &pose);
                    }
                    // The limits once for the batch (what `TensionSolver::solve` reads from the
                    // robot on every call); the wrenches were checked finite above.
                    let wv = w.to_vector();
                    if !wv.iter().all(|x| x.is_finite()) {
                        return Err(PoseError {
                            pose: i,
                            source: cdpr_core::Error::Invalid(
                                "the wrench has a non-finite component".into(),
                            ),
                        });
                    }
                    let (tensions, code) = row.split_at_mut(nc);
                    let status = solver.solve_with_limits_into(
                        &state.jacobian,
                        &wv,
                        &t_min,
                        &t_max,
                        method,
                        tensions,
                    );
                    code[0] = f64::from(status_code(&status));
                    Ok(())
                },
            )
        })
        .map_err(value_error)?;
        let mut tensions = Vec::with_capacity(n * nc);
        let mut codes = Vec::with_capacity(n);
        for row in out.chunks(nc + 1) {
            tensions.extend_from_slice(&row[..nc]);
            // Codes are small integers stored exactly.
            codes.push(row[nc] as u8);
        }
        Ok((
            PyArray1::from_vec(py, tensions).reshape([n, nc])?,
            PyArray1::from_vec(py, codes),
        ))
    }

    /// Plans and samples a trajectory as `cdpr trajectory --json` does, for this robot; the same
    /// document (see `document_to_py`). `options` are the flags by name (`vias`, `task`,
    /// `profile`, `duration`, the limits, `payload`, `method`, `tension_min`, `tension_max`, `dt`,
    /// and `verify_simulation=True` with `stiffness`, `damping_ratio`, `max_tracking_error`,
    /// `cable_jerk_max`, `tension_rate_max`).
    fn trajectory(&self, py: Python<'_>, options: Bound<'_, PyDict>) -> PyResult<Py<PyAny>> {
        let mut o = Options {
            dict: options,
            used: Vec::new(),
        };
        let request = TrajectoryRequest {
            plan: o.plan()?,
            duration: o.number("duration")?,
            payload: o.number("payload")?,
            method: o.text("method")?,
            tension_min: o.limit("tension_min", false)?,
            tension_max: o.limit("tension_max", true)?,
            dt: o.number("dt")?,
            stiffness: o.number("stiffness")?,
            damping_ratio: o.number("damping_ratio")?,
            ..TrajectoryRequest::default()
        };
        o.finish()?;
        let robot = (*self.robot).clone();
        let run = py
            .detach(|| core_trajectory::compute(&request, Some(robot)))
            .map_err(value_error)?;
        document_to_py(py, &json_of(&TrajectoryReport::new(&run))?)
    }

    /// Simulates as `cdpr simulate --json` does, for this robot; the same document. `options` are
    /// the flags by name: the path (as for `trajectory`, with `segment_duration` for the quintic
    /// one) or `hold` (a position, with `rpy_deg`), and `controller`, `kp`, `kd`, `stiffness`,
    /// `damping_ratio`, `dt`, `integrator`, `control_dt`, `duration`, `payload`,
    /// `actual_payload`, `winch_speed_max`, `winch_accel_max`, `method`, `tension_min`,
    /// `tension_max`, `sample_dt`.
    fn simulate(&self, py: Python<'_>, options: Bound<'_, PyDict>) -> PyResult<Py<PyAny>> {
        let mut o = Options {
            dict: options,
            used: Vec::new(),
        };
        let hold = o.array::<3>("hold")?;
        let request = SimulateRequest {
            hold: hold.is_some(),
            position: hold,
            rpy_deg: o.array::<3>("rpy_deg")?,
            plan: o.plan()?,
            segment_duration: o.number("segment_duration")?,
            controller: o.text("controller")?,
            kp: o.numbers("kp")?,
            kd: o.numbers("kd")?,
            stiffness: o.number("stiffness")?,
            damping_ratio: o.number("damping_ratio")?,
            dt: o.number("dt")?,
            integrator: o.text("integrator")?,
            control_dt: o.number("control_dt")?,
            duration: o.number("duration")?,
            payload: o.number("payload")?,
            actual_payload: o.number("actual_payload")?,
            winch_speed_max: o.number("winch_speed_max")?,
            winch_accel_max: o.number("winch_accel_max")?,
            method: o.text("method")?,
            tension_min: o.limit("tension_min", false)?,
            tension_max: o.limit("tension_max", true)?,
            sample_dt: o.number("sample_dt")?,
            ..SimulateRequest::default()
        };
        o.finish()?;
        let robot = (*self.robot).clone();
        let run = py
            .detach(|| core_simulate::compute(&request, Some(robot)))
            .map_err(value_error)?;
        document_to_py(py, &json_of(&SimulateReport::new(&run))?)
    }

    /// The collision check of poses `(n, 3)` (with orientations) in `room`: `free` `(n,)` bool,
    /// `min_clearance` `(n,)` m (the least distance to an obstacle; inf without obstacles), and
    /// `collisions`, a list per pose of dicts (`cable` or `body`, `obstacle`, `distance`).
    #[pyo3(signature = (positions, rpy_deg, quaternions, room))]
    fn collisions<'py>(
        &self,
        py: Python<'py>,
        positions: PyReadonlyArray2<'py, f64>,
        rpy_deg: Option<PyReadonlyArray2<'py, f64>>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
        room: &PyRoom,
    ) -> PyResult<Bound<'py, PyDict>> {
        let poses = poses(&positions, &rpy_deg, &quaternions)?;
        let n = poses.len();
        let robot = &*self.robot;
        let room = &*room.room;
        let reports: Vec<cdpr_core::room::CollisionReport> = py
            .detach(|| {
                (0..n)
                    .into_par_iter()
                    .map(|i| {
                        let pose = poses.pose(i)?;
                        let state =
                            cdpr_core::kinematics::ik(robot, &pose).map_err(PoseError::at(i))?;
                        Ok(cdpr_core::room::check(robot, &pose, &state, room))
                    })
                    .collect::<Result<Vec<_>, PoseError>>()
            })
            .map_err(value_error)?;
        let d = PyDict::new(py);
        let free: Vec<bool> = reports.iter().map(|r| r.is_free()).collect();
        d.set_item("free", PyArray1::from_vec(py, free))?;
        let least: Vec<f64> = reports.iter().map(|r| r.min_clearance).collect();
        d.set_item("min_clearance", PyArray1::from_vec(py, least))?;
        let lists = PyList::empty(py);
        for r in &reports {
            lists.append(to_py(py, &json_of(&r.collisions)?)?)?;
        }
        d.set_item("collisions", lists)?;
        Ok(d)
    }

    /// Whether one pose is valid for planning: inside the frame, free in `room`, and the weight
    /// held within the tension limits (what `cdpr plan` checks; an OMPL validity checker).
    #[pyo3(signature = (position, rpy_deg, room, method))]
    fn is_valid(
        &self,
        position: [f64; 3],
        rpy_deg: [f64; 3],
        room: &PyRoom,
        method: &str,
    ) -> PyResult<bool> {
        let pose = Pose::from_rpy_deg(position, rpy_deg).map_err(value_error)?;
        let method = parse_method(method)?;
        let mut v = cdpr_core::room::plan::Validity::new(&self.robot, &room.room, method, 0.05);
        Ok(v.pose(&pose))
    }

    /// Plans a collision-free motion as `cdpr plan --json` does, for this robot; the same
    /// document. `options` are the flags by name: `from`, `to` (rows x, y, z[, roll, pitch, yaw])
    /// or `task`, `obstacles` (a list of files), `clearance`, `payload`, `tension_min`,
    /// `tension_max`, `seed`, `time_limit`, `restarts`, `dt`, `prefer`, and the time-optimal limits.
    fn plan(&self, py: Python<'_>, options: Bound<'_, PyDict>) -> PyResult<Py<PyAny>> {
        let mut o = Options {
            dict: options,
            used: Vec::new(),
        };
        let end =
            |o: &mut Options, key: &'static str| -> PyResult<Option<cdpr_core::trajectory::Via>> {
                o.numbers(key)?
                    .map(|v| via_from(&flag_of(key), &v).map_err(value_error))
                    .transpose()
            };
        let request = cdpr_core::request::planning::PlanningRequest {
            from: end(&mut o, "from")?,
            to: end(&mut o, "to")?,
            plan: o.plan()?,
            obstacles: match o.get("obstacles")? {
                None => Vec::new(),
                Some(v) => v
                    .extract::<Vec<String>>()
                    .map_err(|_| value_error("obstacles must be a list of file names"))?
                    .into_iter()
                    .map(Into::into)
                    .collect(),
            },
            clearance: o.number("clearance")?,
            payload: o.number("payload")?,
            tension_min: o.limit("tension_min", false)?,
            tension_max: o.limit("tension_max", true)?,
            seed: o.count("seed")?.map(|s| s as u64),
            time_limit: o.number("time_limit")?,
            restarts: o.count("restarts")?,
            dt: o.number("dt")?,
            prefer: o
                .text("prefer")?
                .map(|p| p.parse())
                .transpose()
                .map_err(value_error)?
                .unwrap_or_default(),
            ..Default::default()
        };
        o.finish()?;
        let robot = (*self.robot).clone();
        let run = py
            .detach(|| cdpr_core::request::planning::compute(&request, Some(robot)))
            .map_err(value_error)?;
        let mut doc = json_of(&cdpr_core::report::PlanReport::new(&run))?;
        // The timed motion's samples as arrays, as `trajectory` returns them.
        let trajectory = doc.get_mut("trajectory").map(Value::take);
        let d = to_py(py, &doc)?;
        if let Some(t) = trajectory.filter(|t| !t.is_null()) {
            d.bind(py).set_item("trajectory", document_to_py(py, &t)?)?;
        }
        Ok(d)
    }

    /// The grid a workspace study evaluates: `(lo, hi, counts)` of the frame's box at `resolution`
    /// points per axis.
    fn workspace_grid(&self, resolution: usize) -> PyResult<([f64; 3], [f64; 3], [usize; 3])> {
        let g = grid(&self.robot, resolution)?;
        Ok(([g.lo.x, g.lo.y, g.lo.z], [g.hi.x, g.hi.y, g.hi.z], g.counts))
    }

    /// Evaluates the workspace grid points with flat indices `start..stop` (x fastest, then y,
    /// then z): a dict of arrays. The whole grid is `start = 0, stop = resolution³`; a distributed
    /// run evaluates ranges and concatenates them, with the same numbers bit for bit.
    #[pyo3(signature = (resolution, start, stop, rpy_deg, tilt_deg, tilt_samples, wrench, gravity, feasibility_only, cable_diameter, obstacles))]
    #[allow(clippy::too_many_arguments)]
    fn workspace_range<'py>(
        &self,
        py: Python<'py>,
        resolution: usize,
        start: usize,
        stop: usize,
        rpy_deg: [f64; 3],
        tilt_deg: f64,
        tilt_samples: usize,
        wrench: Option<[f64; 6]>,
        gravity: Option<bool>,
        feasibility_only: bool,
        cable_diameter: f64,
        obstacles: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let robot = &*self.robot;
        let g = grid(robot, resolution)?;
        if start > stop || stop > g.len() {
            return Err(value_error(format!(
                "the range {start}..{stop} is not within the grid's {} points",
                g.len()
            )));
        }
        if !rpy_deg.iter().all(|x| x.is_finite()) {
            return Err(value_error("rpy_deg must be three finite numbers"));
        }
        if !(tilt_deg.is_finite() && (0.0..=90.0).contains(&tilt_deg)) {
            return Err(value_error(format!(
                "tilt_deg must be between 0 and 90 degrees, got {tilt_deg}"
            )));
        }
        if tilt_deg > 0.0 && !(2..=MAX_TILT_SAMPLES).contains(&tilt_samples) {
            return Err(value_error(format!(
                "tilt_samples must be between 2 and {MAX_TILT_SAMPLES} with a tilt, got {tilt_samples}"
            )));
        }
        if !(cable_diameter.is_finite() && cable_diameter >= 0.0) {
            return Err(value_error(
                "cable_diameter must be a non-negative number of m",
            ));
        }
        let wrench = wrench
            .map(|w| Wrench::from_array(w).map_err(value_error))
            .transpose()?;
        let load = WorkspaceWrench::from_rule(wrench, gravity);
        let options = WorkspaceOptions {
            orientations: tilt_orientations(
                rpy_deg.map(f64::to_radians),
                tilt_deg.to_radians(),
                tilt_samples,
            ),
            wrench: load,
            margin: !feasibility_only,
            closure: !feasibility_only,
            interference: !feasibility_only,
            // The room as an obstacles file's text (text, so that a distributed task carries it).
            room: match obstacles {
                Some(text) => {
                    cdpr_core::room::Room::from_toml(text, "obstacles").map_err(value_error)?
                }
                None => cdpr_core::room::Room::default(),
            },
            cable_diameter,
            ..WorkspaceOptions::default()
        };
        let m = stop - start;
        let results = py.detach(|| {
            (start..stop)
                .into_par_iter()
                .with_min_len(256)
                .map_init(
                    || PointEvaluator::new(robot),
                    |ev, i| ev.evaluate(robot, g.point(i), &options),
                )
                .collect::<Vec<_>>()
        });
        let mut positions = Vec::with_capacity(3 * m);
        let mut inside = Vec::with_capacity(m);
        let mut feasible = Vec::with_capacity(m);
        let mut margin = Vec::with_capacity(m);
        let mut closure = Vec::with_capacity(m);
        let mut distance = Vec::with_capacity(m);
        let mut interference = Vec::with_capacity(m);
        let mut collision = Vec::with_capacity(m);
        for r in &results {
            positions.extend_from_slice(r.position.as_slice());
            inside.push(r.inside_frame);
            feasible.push(r.feasible);
            margin.push(r.margin.unwrap_or(f64::NAN));
            closure.push(r.wrench_closure);
            distance.push(r.min_cable_distance.unwrap_or(f64::NAN));
            interference.push(r.interference);
            collision.push(r.collision);
        }
        let d = PyDict::new(py);
        d.set_item(
            "positions",
            PyArray1::from_vec(py, positions).reshape([m, 3])?,
        )?;
        d.set_item("inside_frame", PyArray1::from_vec(py, inside))?;
        d.set_item("feasible", PyArray1::from_vec(py, feasible))?;
        d.set_item("margin", PyArray1::from_vec(py, margin))?;
        d.set_item("wrench_closure", PyArray1::from_vec(py, closure))?;
        d.set_item("min_cable_distance", PyArray1::from_vec(py, distance))?;
        d.set_item("interference", PyArray1::from_vec(py, interference))?;
        d.set_item("collision", PyArray1::from_vec(py, collision))?;
        d.set_item("orientations", options.orientations.len())?;
        d.set_item("cell_volume", g.cell_volume())?;
        Ok(d)
    }
}

/// Most tilt samples per axis (the orientation set has their square).
const MAX_TILT_SAMPLES: usize = 64;
/// Most points per axis of a workspace grid from Python (2048³ ≈ 8.6e9 would not fit in memory).
const MAX_RESOLUTION: usize = 1024;

fn grid(robot: &Robot, resolution: usize) -> PyResult<WorkspaceGrid> {
    if !(1..=MAX_RESOLUTION).contains(&resolution) {
        return Err(value_error(format!(
            "resolution must be between 1 and {MAX_RESOLUTION} points per axis, got {resolution}"
        )));
    }
    WorkspaceGrid::with_resolution(robot, resolution).map_err(value_error)
}

/// The flat grid indices `(start, stop)` of shard `k` (1-based) of `n` over `total` points: the
/// ranges of `cdpr workspace --shard K/N` (`core::workspace::shard_range`).
#[pyfunction]
fn shard_range(total: usize, k: usize, n: usize) -> PyResult<(usize, usize)> {
    cdpr_core::workspace::shard_range(total, k, n)
        .map(|r| (r.start, r.end))
        .map_err(value_error)
}

/// The compiled module `cdpr._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    m.add_class::<PyRoom>()?;
    m.add_function(wrap_pyfunction!(shard_range, m)?)?;
    m.add("STATUS_NAMES", STATUS_NAMES.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
