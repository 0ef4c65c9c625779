//! Statics with sagging cables: the platform's equilibrium with catenary end forces.
//!
//! Each cable is an elastic catenary ([`super::catenary`]) in the vertical plane through its exit
//! point `A_i` (the pulley's tangent point, or the frame point) and its platform point `B_i`. A
//! catenary pulls the platform along its tangent at `B_i`, not along the chord, so the structure
//! matrix becomes `J_sag` with rows `[t_iᵀ, (R s_i × t_i)ᵀ]`, `t_i` the tangent at `B_i`; it depends
//! on the tensions themselves. The scheme (the fixed point of Kozak et al., IEEE T-RO 22(3), 2006,
//! §IV, and of Gouttefarde et al., IEEE T-RO 31(2), 2015, in its simplest form):
//!
//! 1. start from the ideal tensions `τ` (straight cables, the chosen method);
//! 2. for every cable, solve the catenary whose tension at `B_i` is `τ_i` (warm-started from the
//!    previous iteration): its tangent `t_i`, the tension at the exit `T_A,i`, its unstretched
//!    length;
//! 3. stop when `‖J_sag(τ)ᵀ τ − w‖` is below the tolerance (the platform is in equilibrium with the
//!    catenary forces);
//! 4. else solve the tension distribution again with `J_sag(τ)` and the limits shifted by
//!    `max(T_A,i − τ_i, 0)`, so that they apply to the larger end force, and go to 2.
//!
//! The result carries the status (converged, not converged, the tension distribution failed, a
//! cable went slack), the residual, the iterations and the change from the ideal tensions;
//! non-convergence is a status, never a panic. The pulley's wrap is taken from the straight-cable
//! pulley geometry (the sag turns the cable at the exit by a fraction of a degree; the error in the
//! wrapped arc is `r` times that angle).

use nalgebra::{DMatrix, Vector3, Vector6};

use super::catenary::{CableMaterial, Catenary};
use crate::kinematics::CableState;
use crate::robot::Robot;
use crate::tension::{TensionMethod, TensionSolver, TensionStatus};

/// Iteration limits of the sagging statics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaggingOptions {
    /// Stop when `‖J_sagᵀ τ − w‖ ≤ tolerance · max(‖w‖, 1 N)`.
    pub tolerance: f64,
    /// Give up after this many iterations (status [`SaggingStatus::NotConverged`]).
    pub max_iterations: usize,
}

impl Default for SaggingOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-9,
            max_iterations: 50,
        }
    }
}

/// How the sagging statics ended.
#[derive(Debug, Clone, PartialEq)]
pub enum SaggingStatus {
    /// The platform is in equilibrium with the catenary forces (to the tolerance).
    Converged,
    /// The iteration limit was reached first; the last iterate is reported.
    NotConverged,
    /// The tension distribution with the catenary directions failed (its status says why).
    TensionsFailed(TensionStatus),
    /// A cable has no taut catenary at its tension (1-based cable, reason).
    CableFailed {
        /// The cable, 1-based.
        cable: usize,
        /// Why, in words.
        reason: String,
    },
}

impl SaggingStatus {
    /// A short word: `converged`, `not-converged`, `tensions-failed`, `cable-failed`.
    pub fn kind(&self) -> &'static str {
        match self {
            SaggingStatus::Converged => "converged",
            SaggingStatus::NotConverged => "not-converged",
            SaggingStatus::TensionsFailed(_) => "tensions-failed",
            SaggingStatus::CableFailed { .. } => "cable-failed",
        }
    }
}

impl std::fmt::Display for SaggingStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SaggingStatus::Converged => write!(f, "converged"),
            SaggingStatus::NotConverged => write!(f, "not converged"),
            SaggingStatus::TensionsFailed(s) => write!(f, "tension distribution failed: {s}"),
            SaggingStatus::CableFailed { cable, reason } => write!(f, "cable {cable}: {reason}"),
        }
    }
}

/// A cable's vertical plane: where `A` is, which way is up and which way horizontal is towards `B`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanPlane {
    /// First end `A` (exit), world, m.
    pub from: Vector3<f64>,
    /// Up (against gravity), unit.
    pub up: Vector3<f64>,
    /// Horizontal unit vector from `A` towards `B` (any horizontal one for a vertical cable).
    pub horizontal: Vector3<f64>,
    /// Horizontal distance, m.
    pub span: f64,
    /// Height of `B` above `A`, m.
    pub rise: f64,
}

impl SpanPlane {
    /// The plane of a cable from `from` to `to` under `gravity` (z up when gravity is zero).
    pub fn new(from: &Vector3<f64>, to: &Vector3<f64>, gravity: &Vector3<f64>) -> Self {
        let g = gravity.norm();
        let up = if g > 0.0 { -gravity / g } else { Vector3::z() };
        let d = to - from;
        let rise = d.dot(&up);
        let hv = d - up * rise;
        let span = hv.norm();
        let horizontal = if span > 1e-15 {
            hv / span
        } else {
            let helper = if up.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            (helper - up * up.dot(&helper)).normalize()
        };
        Self {
            from: *from,
            up,
            horizontal,
            span,
            rise,
        }
    }

    /// A point `(x, z)` of the plane in the world, m.
    pub fn world(&self, (x, z): (f64, f64)) -> Vector3<f64> {
        self.from + self.horizontal * x + self.up * z
    }
}

/// One sagging cable: its plane and its catenary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaggingCable {
    /// The vertical plane.
    pub plane: SpanPlane,
    /// The catenary in it.
    pub catenary: Catenary,
}

impl SaggingCable {
    /// Unit tangent at the platform point, world, pointing away from the exit: the force on the
    /// platform is `−T_B` times it.
    pub fn tangent_at_platform(&self) -> Vector3<f64> {
        let (tx, tz) = self.catenary.tangent_at_to();
        self.plane.horizontal * tx + self.plane.up * tz
    }

    /// `n ≥ 2` points of the cable from the exit to the platform, world, m (for drawing).
    pub fn curve(&self, n: usize) -> Vec<Vector3<f64>> {
        self.catenary
            .profile(n)
            .into_iter()
            .map(|p| self.plane.world(p))
            .collect()
    }
}

/// The statics of a pose with sagging cables.
#[derive(Debug, Clone, PartialEq)]
pub struct SaggingStatics {
    /// How the iteration ended.
    pub status: SaggingStatus,
    /// The limits checked on the larger end force of each cable (`feasible`, `outside-limits`),
    /// or the failed distribution's status.
    pub tension_status: TensionStatus,
    /// The larger end tension of each cable, N (what the limits apply to).
    pub tensions: Vec<f64>,
    /// Tension at the platform end, N.
    pub tensions_at_platform: Vec<f64>,
    /// Tension at the exit end, N.
    pub tensions_at_exit: Vec<f64>,
    /// The ideal (straight-cable) tensions the iteration started from, N.
    pub ideal_tensions: Vec<f64>,
    /// Cable length from the winch side: wrapped arc plus the stretched catenary, m.
    pub stretched_lengths: Vec<f64>,
    /// Unstretched length the winch must wind (arc and catenary), m.
    pub unstretched_lengths: Vec<f64>,
    /// Largest vertical distance below the chord, m.
    pub max_sag: Vec<f64>,
    /// `J_sag`, N×6: rows `[t_iᵀ, (R s_i × t_i)ᵀ]` with the tangents at the platform.
    pub jacobian: DMatrix<f64>,
    /// `‖J_sagᵀ τ_B − w‖` at the reported tensions (N and N·m).
    pub residual: f64,
    /// Fixed-point iterations.
    pub iterations: usize,
    /// The catenaries (empty when a cable failed).
    pub cables: Vec<SaggingCable>,
}

impl SaggingStatics {
    /// Larger end tension minus the ideal tension, per cable, N.
    pub fn change_from_ideal(&self) -> Vec<f64> {
        self.tensions
            .iter()
            .zip(&self.ideal_tensions)
            .map(|(t, i)| t - i)
            .collect()
    }

    /// True when the iteration converged and the larger end forces are within the limits.
    pub fn is_feasible(&self) -> bool {
        self.status == SaggingStatus::Converged && self.tension_status.is_feasible()
    }
}

/// Tolerance on the limits of the larger end force, N (the limits were shifted by the previous
/// iterate's weight share).
const LIMIT_TOLERANCE: f64 = 1e-6;

/// The sagging statics with reusable buffers (warm starts, the tension solver).
#[derive(Default)]
pub struct SaggingSolver {
    tension: TensionSolver,
    /// Options of the iteration.
    pub options: SaggingOptions,
    guesses: Vec<Option<(f64, f64)>>,
}

impl SaggingSolver {
    /// A solver with the default options.
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves the statics of `robot` at the pose `state` describes (straight-cable IK, with the
    /// pulleys' exit points) for the wrench `w` (world, about the platform origin `origin`),
    /// starting from the ideal tensions `ideal` (N) and re-solving the distribution with `method`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        robot: &Robot,
        state: &CableState,
        origin: &Vector3<f64>,
        w: &Vector6<f64>,
        method: TensionMethod,
        ideal: &[f64],
    ) -> SaggingStatics {
        let n = robot.n_cables();
        let g = robot.gravity.norm();
        let materials: Vec<CableMaterial> = robot
            .cables
            .iter()
            .map(|c| CableMaterial {
                linear_density: c.properties.linear_density,
                axial_stiffness: c.properties.axial_stiffness,
                gravity: g,
            })
            .collect();
        let planes: Vec<SpanPlane> = (0..n)
            .map(|i| {
                SpanPlane::new(
                    &state.exit_point(robot, i),
                    &state.platform_points_world[i],
                    &robot.gravity,
                )
            })
            .collect();
        // The wrapped arc of each pulley: winch length minus the free segment.
        let arcs: Vec<f64> = (0..n)
            .map(|i| {
                if state.exit_points.is_empty() {
                    0.0
                } else {
                    let chord = (state.platform_points_world[i] - state.exit_points[i]).norm();
                    (state.lengths[i] - chord).max(0.0)
                }
            })
            .collect();
        let (t_min, t_max) = (robot.tension_min(), robot.tension_max());
        if self.guesses.len() != n {
            self.guesses = vec![None; n];
        } else {
            self.guesses.fill(None);
        }
        let mut tau = ideal.to_vec();
        let mut jac = DMatrix::zeros(n, 6);
        let mut cats: Vec<SaggingCable> = Vec::with_capacity(n);
        let scale = w.norm().max(1.0);
        let mut status = SaggingStatus::NotConverged;
        let mut tension_status = TensionStatus::Feasible;
        let mut residual = f64::INFINITY;
        let mut iterations = 0;
        let (mut lo, mut hi) = (vec![0.0; n], vec![0.0; n]);
        for it in 1..=self.options.max_iterations {
            iterations = it;
            cats.clear();
            for i in 0..n {
                let p = &planes[i];
                let cat =
                    match materials[i].solve_end_tension(p.span, p.rise, tau[i], self.guesses[i]) {
                        Ok(c) => c,
                        Err(e) => {
                            let reason = if tau[i] <= 0.0 {
                                "slack (no tension at the platform end)".to_string()
                            } else {
                                e.to_string()
                            };
                            return self.failed(
                                n,
                                SaggingStatus::CableFailed {
                                    cable: i + 1,
                                    reason,
                                },
                                ideal,
                                tau,
                                it,
                            );
                        }
                    };
                self.guesses[i] = Some((cat.end_angle(), cat.unstretched_length));
                let cable = SaggingCable {
                    plane: *p,
                    catenary: cat,
                };
                let t = cable.tangent_at_platform();
                let m = (state.platform_points_world[i] - origin).cross(&t);
                for k in 0..3 {
                    jac[(i, k)] = t[k];
                    jac[(i, 3 + k)] = m[k];
                }
                cats.push(cable);
            }
            let aw = jac.tr_mul(&nalgebra::DVector::from_column_slice(&tau));
            residual = (0..6).map(|k| (aw[k] - w[k]).powi(2)).sum::<f64>().sqrt();
            if residual <= self.options.tolerance * scale {
                status = SaggingStatus::Converged;
                break;
            }
            if it == self.options.max_iterations {
                break;
            }
            for i in 0..n {
                let c = &cats[i].catenary;
                let extra = (c.tension_from() - c.tension_to()).max(0.0);
                lo[i] = (t_min[i] - extra).max(0.0);
                hi[i] = (t_max[i] - extra).max(lo[i]);
            }
            let sol = self.tension.solve_with_limits(&jac, w, &lo, &hi, method);
            let usable = matches!(
                sol.status,
                TensionStatus::Feasible | TensionStatus::OutsideLimits { .. }
            );
            if !usable {
                return self.failed(
                    n,
                    SaggingStatus::TensionsFailed(sol.status),
                    ideal,
                    sol.tensions,
                    it,
                );
            }
            tau = sol.tensions;
        }
        let tensions_at_exit: Vec<f64> = cats.iter().map(|c| c.catenary.tension_from()).collect();
        let tensions: Vec<f64> = cats.iter().map(|c| c.catenary.max_tension()).collect();
        let outside: Vec<usize> = tensions
            .iter()
            .enumerate()
            .filter(|(i, t)| !robot.cables[*i].limits.contains(**t, LIMIT_TOLERANCE))
            .map(|(i, _)| i + 1)
            .collect();
        if matches!(
            tension_status,
            TensionStatus::Feasible | TensionStatus::OutsideLimits { .. }
        ) {
            tension_status = if outside.is_empty() {
                TensionStatus::Feasible
            } else {
                TensionStatus::OutsideLimits { cables: outside }
            };
        }
        let stretched_lengths = (0..n)
            .map(|i| arcs[i] + cats[i].catenary.stretched_length())
            .collect();
        let unstretched_lengths = (0..n)
            .map(|i| {
                arcs[i] / (1.0 + tensions_at_exit[i] / materials[i].axial_stiffness)
                    + cats[i].catenary.unstretched_length
            })
            .collect();
        SaggingStatics {
            status,
            tension_status,
            tensions_at_platform: tau,
            tensions_at_exit,
            tensions,
            ideal_tensions: ideal.to_vec(),
            stretched_lengths,
            unstretched_lengths,
            max_sag: cats.iter().map(|c| c.catenary.max_sag()).collect(),
            jacobian: jac,
            residual,
            iterations,
            cables: cats,
        }
    }

    fn failed(
        &self,
        n: usize,
        status: SaggingStatus,
        ideal: &[f64],
        tau: Vec<f64>,
        iterations: usize,
    ) -> SaggingStatics {
        let tension_status = match &status {
            SaggingStatus::TensionsFailed(s) => s.clone(),
            other => TensionStatus::Infeasible {
                reason: format!("sagging cables: {other}"),
            },
        };
        SaggingStatics {
            status,
            tension_status,
            tensions: tau.clone(),
            tensions_at_platform: tau,
            tensions_at_exit: Vec::new(),
            ideal_tensions: ideal.to_vec(),
            stretched_lengths: Vec::new(),
            unstretched_lengths: Vec::new(),
            max_sag: Vec::new(),
            jacobian: DMatrix::zeros(n, 6),
            residual: f64::INFINITY,
            iterations,
            cables: Vec::new(),
        }
    }
}
