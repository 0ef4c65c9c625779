//! Grasping with the parallel gripper and soft-finger contacts (seed §4.5).
//!
//! Frames: the tool frame has the platform's axes and its origin at the gripper's `tool_offset`
//! (the centre of the handle). Finger 1 touches the handle at `y = +grip_width/2`, finger 2 at
//! `y = −grip_width/2`; the four contacts of a finger sit at the corners of its contact rectangle
//! (`±a/2` along x, `±b/2` along z). Contact frame `c_i`: z axis = inward normal (into the object),
//! x axis = tool x, y = z × x. Contacts 1–4 belong to finger 1, 5–8 to finger 2.
//!
//! Soft finger: each contact transmits `f_ci = [f1, f2, f3, f4]` (two friction forces, the normal
//! force, a moment about the normal) through the wrench basis `B_c`; its friction cone is
//! `√(f1² + f2²) ≤ μ f3`, `|f4| ≤ γ f3`. The contact map is `G = [G_1 … G_8]`,
//! `G_i = Adᵀ B_c = [[R, 0], [S(o) R, R]] B_c` with `R, o` the contact frame in the tool frame, so
//! `G f_c` is the wrench of the fingers on the object about the tool origin, tool frame.
//!
//! The object (mass m, centre of mass `c` in the tool frame) loads the gripper with its weight:
//! `F_o = [Rᵀ m g; c × Rᵀ m g]` (tool frame, `R` the platform orientation); the fingers must apply
//! `F_g = −F_o`. Methods: `pinv` (`f_c = G⁺ F_g`, cones only checked), `qp` (`min ‖f_c‖²`,
//! `G f_c = F_g`, `f_i3 ≥ 0`), `socp` (`min ‖f_c‖²` inside the friction cones, which the seed states
//! but its script never enforces). The squeeze force of a finger is the sum of its four normal
//! forces; the least squeeze force is `min max(N_1, N_2)` over all contact forces in the cones that
//! hold the object (an SOCP), and a grasp at squeeze S holds iff that minimum is at most S.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DMatrix, DVector, Matrix3, Vector3, Vector6};
use serde::{Deserialize, Serialize};

use super::conic::{ConicOutcome, ConicProblem};
use super::error::{Error, Result};
use super::limits;
use super::pose::{skew, Pose};
use super::robot::{Gripper, Robot};

/// Number of contacts (4 corners × 2 fingers).
pub const N_CONTACTS: usize = 8;
/// Tolerance when checking the friction cones, N.
pub const CONE_TOLERANCE: f64 = 1e-7;

/// One soft-finger contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point in the tool frame, m.
    pub position: Vector3<f64>,
    /// `tool_from_contact`: columns are the contact frame's axes in the tool frame (z = normal).
    pub rotation: Matrix3<f64>,
    /// 1 or 2.
    pub finger: usize,
}

/// The eight contacts of `gripper`, numbered as in the module docs.
pub fn contacts(gripper: &Gripper) -> Vec<Contact> {
    let half_a = gripper.contact_size[0] / 2.0;
    let half_b = gripper.contact_size[1] / 2.0;
    let half_w = gripper.grip_width / 2.0;
    let mut out = Vec::with_capacity(N_CONTACTS);
    for (finger, side) in [(1, 1.0), (2, -1.0)] {
        let z = Vector3::new(0.0, -side, 0.0);
        let x = Vector3::x();
        let y = z.cross(&x);
        let rotation = Matrix3::from_columns(&[x, y, z]);
        for (sx, sz) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
            out.push(Contact {
                position: Vector3::new(sx * half_a, side * half_w, sz * half_b),
                rotation,
                finger,
            });
        }
    }
    out
}

/// The 6×32 contact map `G = [G_1 … G_8]` of the seed.
pub fn contact_map(contacts: &[Contact]) -> DMatrix<f64> {
    let mut g = DMatrix::zeros(6, 4 * contacts.len());
    for (i, c) in contacts.iter().enumerate() {
        let r = c.rotation;
        let sr = skew(&c.position) * r;
        for k in 0..3 {
            // f1, f2, f3: force along contact axis k, and its moment about the tool origin.
            for row in 0..3 {
                g[(row, 4 * i + k)] = r[(row, k)];
                g[(row + 3, 4 * i + k)] = sr[(row, k)];
            }
        }
        // f4: moment about the contact normal.
        for row in 0..3 {
            g[(row + 3, 4 * i + 3)] = r[(row, 2)];
        }
    }
    g
}

/// The object's wrench on the gripper `F_o`, tool frame: weight `m g` seen at the platform
/// orientation, and its moment when the centre of mass `com_offset` (tool frame) is off the origin.
pub fn object_wrench(
    robot: &Robot,
    pose: &Pose,
    mass: f64,
    com_offset: &Vector3<f64>,
) -> Vector6<f64> {
    let f = pose.rotation.inverse() * (robot.gravity * mass);
    let m = com_offset.cross(&f);
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// How to choose the contact forces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspMethod {
    /// `f_c = G⁺ F_g`.
    Pinv,
    /// `min ‖f_c‖²`, `G f_c = F_g`, normal forces ≥ 0.
    Qp,
    /// `min ‖f_c‖²` inside the friction cones.
    Socp,
}

impl GraspMethod {
    /// All methods.
    pub const ALL: &'static [GraspMethod] =
        &[GraspMethod::Pinv, GraspMethod::Qp, GraspMethod::Socp];

    /// Command-line name.
    pub fn name(self) -> &'static str {
        match self {
            GraspMethod::Pinv => "pinv",
            GraspMethod::Qp => "qp",
            GraspMethod::Socp => "socp",
        }
    }
}

impl fmt::Display for GraspMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for GraspMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        GraspMethod::ALL
            .iter()
            .copied()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                Error::Invalid(format!(
                    "unknown grasp method '{s}'; choose one of pinv, qp, socp"
                ))
            })
    }
}

/// What became of a grasp computation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum GraspStatus {
    /// The contact forces hold the object and lie in every friction cone.
    InCones,
    /// The forces balance the object but these contacts (1-based) leave their friction cone.
    OutsideCones {
        /// Contacts whose force is outside the cone.
        contacts: Vec<usize>,
    },
    /// No contact forces of the method's kind hold the object (e.g. the squeeze is too weak).
    Infeasible {
        /// Why.
        reason: String,
    },
    /// The solver stopped without an answer.
    SolverFailed {
        /// What it said.
        reason: String,
    },
}

impl fmt::Display for GraspStatus {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GraspStatus::InCones => write!(f, "in friction cones"),
            GraspStatus::OutsideCones { contacts } => write!(
                f,
                "outside the friction cones at contacts {}",
                contacts
                    .iter()
                    .map(ToString::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            GraspStatus::Infeasible { reason } => write!(f, "infeasible: {reason}"),
            GraspStatus::SolverFailed { reason } => write!(f, "solver failed: {reason}"),
        }
    }
}

/// What a grasp problem asks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspRequest {
    /// Object mass, kg.
    pub object_mass: f64,
    /// Object centre of mass, tool frame, m.
    pub com_offset: Vector3<f64>,
    /// Friction coefficient μ (overrides the gripper's).
    pub mu: f64,
    /// Torsional friction coefficient γ.
    pub gamma: f64,
    /// A squeeze force per finger (N) to test; `None` to report the method's forces alone.
    pub squeeze: Option<f64>,
    /// The method.
    pub method: GraspMethod,
}

/// The answer to a grasp problem.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspSolution {
    /// Contact forces `[f1, f2, f3, f4]` per contact, contact frames (N, N, N, N·m).
    pub contact_forces: Vec<[f64; 4]>,
    /// The status of those forces.
    pub status: GraspStatus,
    /// The wrench the fingers must apply, `F_g = −F_o`, tool frame.
    pub required_wrench: Vector6<f64>,
    /// `‖G f_c − F_g‖`.
    pub residual: f64,
    /// Least squeeze force per finger that holds the object, N (`None` if nothing holds it, e.g. μ = 0).
    pub min_squeeze: Option<f64>,
    /// Normal force sum of finger 1 and finger 2, N.
    pub finger_normal_forces: [f64; 2],
    /// With a squeeze: whether the object is held at that squeeze; without one: whether the
    /// method's forces lie in the cones.
    pub holds: bool,
}

/// Which contacts (1-based) have forces outside their friction cone.
pub fn contacts_outside_cones(forces: &[[f64; 4]], mu: f64, gamma: f64, tol: f64) -> Vec<usize> {
    forces
        .iter()
        .enumerate()
        .filter(|(_, f)| {
            let tangential = f[0].hypot(f[1]);
            f[2] < -tol || tangential > mu * f[2] + tol || f[3].abs() > gamma * f[2] + tol
        })
        .map(|(i, _)| i + 1)
        .collect()
}

fn split(x: &[f64]) -> Vec<[f64; 4]> {
    x.chunks(4)
        .take(N_CONTACTS)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

fn finger_sums(forces: &[[f64; 4]], contacts: &[Contact]) -> [f64; 2] {
    let mut s = [0.0; 2];
    for (f, c) in forces.iter().zip(contacts) {
        s[c.finger - 1] += f[2];
    }
    s
}

/// Adds the friction-cone constraints (and normal forces ≥ 0) for 8 contacts of `n` variables.
fn add_cones(problem: &mut ConicProblem, n: usize, mu: f64, gamma: f64) {
    let mut lin = DMatrix::zeros(3 * N_CONTACTS, n);
    for i in 0..N_CONTACTS {
        lin[(3 * i, 4 * i + 2)] = -1.0; // −f3 ≤ 0
        lin[(3 * i + 1, 4 * i + 3)] = 1.0; // f4 − γ f3 ≤ 0
        lin[(3 * i + 1, 4 * i + 2)] = -gamma;
        lin[(3 * i + 2, 4 * i + 3)] = -1.0; // −f4 − γ f3 ≤ 0
        lin[(3 * i + 2, 4 * i + 2)] = -gamma;
    }
    problem.less_equal(&lin, &[0.0; 3 * N_CONTACTS]);
    for i in 0..N_CONTACTS {
        let mut soc = DMatrix::zeros(3, n);
        soc[(0, 4 * i + 2)] = -mu; // t = μ f3
        soc[(1, 4 * i)] = -1.0; // f1
        soc[(2, 4 * i + 1)] = -1.0; // f2
        problem.second_order(&soc, &[0.0; 3]);
    }
}

/// `min max(N_1, N_2)` over contact forces in the cones with `G f = F_g`; `None` if none exist.
pub fn least_squeeze(
    g: &DMatrix<f64>,
    fg: &Vector6<f64>,
    contacts: &[Contact],
    mu: f64,
    gamma: f64,
) -> Option<f64> {
    let n = 4 * N_CONTACTS + 1;
    let mut q = vec![0.0; n];
    q[n - 1] = 1.0;
    let mut problem = ConicProblem::new(vec![0.0; n], q);
    let mut a = DMatrix::zeros(6, n);
    a.view_mut((0, 0), (6, 4 * N_CONTACTS)).copy_from(g);
    problem.equal(&a, fg.as_slice());
    add_cones(&mut problem, n, mu, gamma);
    problem.less_equal(&squeeze_rows(contacts, n, Some(n - 1)), &[0.0, 0.0]);
    match problem.solve() {
        ConicOutcome::Solved(x) => Some(x[n - 1].max(0.0)),
        _ => None,
    }
}

/// Rows `N_k − s ≤ b` for both fingers (`s` the variable `s_index`, or none).
fn squeeze_rows(contacts: &[Contact], n: usize, s_index: Option<usize>) -> DMatrix<f64> {
    let mut rows = DMatrix::zeros(2, n);
    for (i, c) in contacts.iter().enumerate() {
        rows[(c.finger - 1, 4 * i + 2)] = 1.0;
    }
    if let Some(s) = s_index {
        rows[(0, s)] = -1.0;
        rows[(1, s)] = -1.0;
    }
    rows
}

/// Solves the grasp of an object by `robot`'s gripper at `pose`.
pub fn solve_grasp(robot: &Robot, pose: &Pose, request: &GraspRequest) -> Result<GraspSolution> {
    let gripper = robot.gripper.ok_or_else(|| {
        Error::Invalid(format!(
            "robot '{}' has no gripper; add a [gripper] table to its model",
            robot.name
        ))
    })?;
    // Physical ranges (see `limits`): products of these stay finite.
    let mass = limits::non_negative(
        "the object mass",
        request.object_mass,
        limits::MAX_MASS,
        "kg",
    )?;
    limits::non_negative("mu", request.mu, 1e3, "")?;
    limits::non_negative("gamma", request.gamma, limits::MAX_LENGTH, "m")?;
    for (axis, v) in ["x", "y", "z"].iter().zip(request.com_offset.iter()) {
        limits::within(
            &format!("object centre of mass {axis}"),
            *v,
            limits::MAX_LENGTH,
            "m",
        )?;
    }
    if let Some(s) = request.squeeze {
        limits::non_negative("the squeeze force", s, limits::MAX_FORCE, "N")?;
    }
    if !pose.is_finite() {
        return Err(Error::Pose("the pose has a non-finite number".into()));
    }
    let cs = contacts(&gripper);
    let g = contact_map(&cs);
    let fo = object_wrench(robot, pose, mass, &request.com_offset);
    let fg = -fo;
    let (mu, gamma) = (request.mu, request.gamma);
    let nv = 4 * N_CONTACTS;
    let min_squeeze = least_squeeze(&g, &fg, &cs, mu, gamma);

    let solved: std::result::Result<Vec<f64>, GraspStatus> = match request.method {
        GraspMethod::Pinv => {
            let svd = g.clone().svd(true, true);
            let fgv = DVector::from_column_slice(fg.as_slice());
            svd.solve(&fgv, 1e-12)
                .map(|x| x.iter().copied().collect())
                .map_err(|e| GraspStatus::SolverFailed {
                    reason: e.to_string(),
                })
        }
        GraspMethod::Qp | GraspMethod::Socp => {
            let mut problem = ConicProblem::new(vec![2.0; nv], vec![0.0; nv]);
            problem.equal(&g, fg.as_slice());
            if request.method == GraspMethod::Qp {
                let mut lin = DMatrix::zeros(N_CONTACTS, nv);
                for i in 0..N_CONTACTS {
                    lin[(i, 4 * i + 2)] = -1.0;
                }
                problem.less_equal(&lin, &[0.0; N_CONTACTS]);
            } else {
                add_cones(&mut problem, nv, mu, gamma);
                if let Some(s) = request.squeeze {
                    problem.less_equal(&squeeze_rows(&cs, nv, None), &[s, s]);
                }
            }
            match problem.solve() {
                ConicOutcome::Solved(x) => Ok(x),
                ConicOutcome::Infeasible => Err(GraspStatus::Infeasible {
                    reason: match request.squeeze {
                        Some(s) if request.method == GraspMethod::Socp => format!(
                            "a squeeze of {s} N per finger cannot hold the object (it slips); it needs {}",
                            min_squeeze.map_or("more than friction can give".to_string(), |m| format!("{m:.4} N"))
                        ),
                        _ => "no contact forces of this kind hold the object".into(),
                    },
                }),
                ConicOutcome::Unbounded => Err(GraspStatus::SolverFailed { reason: "unbounded".into() }),
                ConicOutcome::Failed(reason) => Err(GraspStatus::SolverFailed { reason }),
            }
        }
    };

    let (mut forces, status) = match solved {
        Ok(x) => (split(&x), None),
        Err(status) => (vec![[0.0; 4]; N_CONTACTS], Some(status)),
    };
    // At a given squeeze the fingers press with that force: add the internal squeeze (equal normal
    // forces on both fingers, in the null space of G by symmetry) that brings the stronger finger to S.
    if let (Some(s), GraspMethod::Socp, None) = (request.squeeze, request.method, &status) {
        let sums = finger_sums(&forces, &cs);
        let extra = (s - sums[0].max(sums[1])).max(0.0) / 4.0;
        for f in &mut forces {
            f[2] += extra;
        }
    }
    let x: Vec<f64> = forces.iter().flatten().copied().collect();
    let residual = (&g * DVector::from_vec(x) - DVector::from_column_slice(fg.as_slice())).norm();
    let status = status.unwrap_or_else(|| {
        let outside = contacts_outside_cones(&forces, mu, gamma, CONE_TOLERANCE);
        if outside.is_empty() {
            GraspStatus::InCones
        } else {
            GraspStatus::OutsideCones { contacts: outside }
        }
    });
    let holds = match request.squeeze {
        Some(s) => min_squeeze.is_some_and(|m| m <= s * (1.0 + 1e-9) + 1e-9),
        None => status == GraspStatus::InCones,
    };
    Ok(GraspSolution {
        finger_normal_forces: finger_sums(&forces, &cs),
        contact_forces: forces,
        status,
        required_wrench: fg,
        residual,
        min_squeeze,
        holds,
    })
}
