//! Irvine's elastic catenary: one cable hanging under its own weight between two points.
//!
//! H. M. Irvine, *Cable Structures*, MIT Press 1981, §2.2 (the elastic catenary), in the form of the
//! cable-robot literature (e.g. M. Gouttefarde, J.-F. Collard, N. Riehl, C. Baradat, "Geometry
//! selection of a redundantly actuated cable-suspended parallel robot", IEEE T-RO 31(2), 2015, eq.
//! 3–4; K. Kozak et al., "Static analysis of cable-driven manipulators with non-negligible cable
//! mass", IEEE T-RO 22(3), 2006). The cable lies in the vertical plane through its ends: `x` is
//! horizontal from the first end `A` (the exit) towards `B` (the platform), `z` is up. With the
//! unstretched arc length `s ∈ [0, L0]` from `A`, the weight per unstretched length `w = ρ g`, the
//! axial stiffness `EA`, and the force `(H, V)` that the platform applies to the cable at `B`
//! (`H > 0` pulls away from `A`, `V` up), the force at `s` is `(H, V_A + w s)` with `V_A = V − w L0`,
//! `T(s) = √(H² + (V_A + w s)²)`, and
//!
//! ```text
//! x(s) = H s / EA + (H / w) [asinh((V_A + w s)/H) − asinh(V_A/H)]
//! z(s) = V_A s / EA + w s² / (2 EA) + (T(s) − T(0)) / w
//! ```
//!
//! The two end equations `x(L0) = h`, `z(L0) = v` are solved by Newton's method: for `(H, V)` given
//! `L0` (with `ln H` as the unknown so that `H` stays positive, and the start of Peyrot & Goulois,
//! "Analysis of cable structures", Computers & Structures 10, 1979: `λ0 = √(3((L0² − v²)/h² − 1))`,
//! or 0.2 for a taut cable, `H = w h / (2 λ0)`, `V = w (L0 + v coth λ0) / 2`), or for the direction
//! of the end force and `L0` given the end tension `T(L0)` (starting from the chord and the
//! parabola). The Jacobian is analytic. Differences that cancel for taut cables (`T(s) − T(0)`, the
//! difference of two `asinh`, of two `V/T`) are written in forms without cancellation, so a taut
//! cable (sag → 0) and a nearly vertical one (`H → 0`) keep full accuracy; an exactly vertical
//! cable and a weightless one (`g = 0`) have closed forms. `EA = ∞` is the inextensible catenary.

use crate::error::{Error, Result};

/// What one cable is made of and the gravity it hangs in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableMaterial {
    /// Mass per unstretched length, kg/m (> 0).
    pub linear_density: f64,
    /// Axial stiffness EA, N (> 0; `f64::INFINITY` for an inextensible cable).
    pub axial_stiffness: f64,
    /// Magnitude of gravity, m/s² (≥ 0).
    pub gravity: f64,
}

impl CableMaterial {
    /// A material, checked: positive density and stiffness (EA may be infinite), gravity ≥ 0.
    pub fn new(linear_density: f64, axial_stiffness: f64, gravity: f64) -> Result<Self> {
        if !(linear_density.is_finite() && linear_density > 0.0) {
            return Err(Error::Invalid(format!(
                "the linear density must be a positive number of kg/m, got {linear_density}"
            )));
        }
        if axial_stiffness.is_nan() || axial_stiffness <= 0.0 {
            return Err(Error::Invalid(format!(
                "the axial stiffness EA must be a positive number of N (or inf), got {axial_stiffness}"
            )));
        }
        if !(gravity.is_finite() && gravity >= 0.0) {
            return Err(Error::Invalid(format!(
                "gravity must be a non-negative number of m/s², got {gravity}"
            )));
        }
        Ok(Self {
            linear_density,
            axial_stiffness,
            gravity,
        })
    }

    /// Weight per unstretched length `w = ρ g`, N/m.
    pub fn weight_per_length(&self) -> f64 {
        self.linear_density * self.gravity
    }

    /// Compliance `1/EA`, 1/N (0 for an inextensible cable).
    pub fn compliance(&self) -> f64 {
        1.0 / self.axial_stiffness
    }
}

/// A solved elastic catenary in its vertical plane (module docs for the symbols).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Catenary {
    /// Horizontal distance `h` from `A` to `B`, m (≥ 0).
    pub span: f64,
    /// Height `v` of `B` above `A`, m.
    pub rise: f64,
    /// Unstretched length `L0`, m.
    pub unstretched_length: f64,
    /// Horizontal force `H`, N (the same all along the cable).
    pub horizontal_force: f64,
    /// Vertical force `V` the platform applies to the cable at `B`, N, up positive.
    pub vertical_force_at_to: f64,
    /// Newton iterations used (0 for a closed form).
    pub iterations: usize,
    w: f64,
    k: f64,
}

/// Evaluation of the end point and its derivatives at `(H, V, L0)`.
struct Eval {
    x: f64,
    z: f64,
    dx_dh: f64,
    dx_dv: f64,
    dz_dv: f64,
    dx_dl: f64,
    dz_dl: f64,
}

/// `asinh(v/H) − asinh(va/H)` for `v − va = wl ≥ 0`, `tb = √(H² + v²)`, `ta = √(H² + va²)`,
/// without cancellation (module docs).
fn dasinh(h: f64, v: f64, va: f64, tb: f64, ta: f64, wl: f64) -> f64 {
    if wl == 0.0 {
        0.0
    } else if va >= 0.0 {
        (wl * (tb + ta + v + va) / ((tb + ta) * (va + ta))).ln_1p()
    } else if v <= 0.0 {
        (wl * (tb + ta - v - va) / ((tb + ta) * (tb - v))).ln_1p()
    } else {
        // Opposite signs: the two terms add, no cancellation (std's asinh is accurate near 0).
        (v / h).asinh() - (va / h).asinh()
    }
}

/// `v/tb − va/ta` without cancellation.
fn gdiff(h: f64, v: f64, va: f64, tb: f64, ta: f64, wl: f64) -> f64 {
    if v * va > 0.0 {
        h * h * wl * (v + va) / (ta * tb * (v * ta + va * tb))
    } else {
        v / tb - va / ta
    }
}

fn eval(w: f64, k: f64, h: f64, v: f64, l0: f64) -> Eval {
    let wl = w * l0;
    let va = v - wl;
    let tb = h.hypot(v);
    let ta = h.hypot(va);
    let da = dasinh(h, v, va, tb, ta, wl);
    let g = gdiff(h, v, va, tb, ta, wl);
    let inv_diff = -wl * (v + va) / ((ta + tb) * ta * tb);
    Eval {
        x: h * l0 * k + h / w * da,
        z: v * l0 * k - wl * l0 * k / 2.0 + l0 * (v + va) / (tb + ta),
        dx_dh: l0 * k + (da - g) / w,
        dx_dv: h * inv_diff / w,
        dz_dv: l0 * k + g / w,
        dx_dl: h * k + h / ta,
        dz_dl: va * k + va / ta,
    }
}

/// Solves the 2×2 system `[[a, b], [c, d]] x = r`.
fn solve2(a: f64, b: f64, c: f64, d: f64, r0: f64, r1: f64) -> Option<(f64, f64)> {
    let det = a * d - b * c;
    if !(det.is_finite() && det != 0.0) {
        return None;
    }
    Some(((d * r0 - b * r1) / det, (a * r1 - c * r0) / det))
}

const MAX_ITERATIONS: usize = 100;

fn not_converged(what: &str) -> Error {
    Error::Invalid(format!(
        "the catenary did not converge ({what}); the cable may be slack or the input extreme"
    ))
}

fn check_ends(span: f64, rise: f64) -> Result<f64> {
    if !(span.is_finite() && span >= 0.0 && rise.is_finite()) {
        return Err(Error::Invalid(
            "the cable's end points must be finite".into(),
        ));
    }
    let chord = span.hypot(rise);
    if chord < 1e-9 {
        return Err(Error::Invalid(
            "the cable's end points coincide (chord < 1 nm)".into(),
        ));
    }
    Ok(chord)
}

impl CableMaterial {
    /// The catenary from `A` to `B` (`span` horizontal, `rise` vertical) for the unstretched
    /// length `l0`. Errors when the cable cannot reach (an inextensible cable no longer than the
    /// chord, or one that would have to stretch by more than 100 %), when it is slack in a way a
    /// catenary cannot describe (a vertical cable longer than its span), or on bad numbers.
    pub fn solve_length(&self, span: f64, rise: f64, l0: f64) -> Result<Catenary> {
        let chord = check_ends(span, rise)?;
        if !(l0.is_finite() && l0 > 0.0) {
            return Err(Error::Invalid(format!(
                "the unstretched length must be a positive number of m, got {l0}"
            )));
        }
        let (w, k) = (self.weight_per_length(), self.compliance());
        let done = |h: f64, v: f64, iterations: usize| Catenary {
            span,
            rise,
            unstretched_length: l0,
            horizontal_force: h,
            vertical_force_at_to: v,
            iterations,
            w,
            k,
        };
        if k == 0.0 && l0 <= chord * (1.0 + 1e-12) {
            return Err(Error::Invalid(format!(
                "the cable cannot reach: its unstretched length {l0} m is not longer than the chord {chord} m and it is inextensible"
            )));
        }
        if l0 * 2.0 <= chord {
            return Err(Error::Invalid(format!(
                "the cable cannot reach: its unstretched length {l0} m would have to stretch by more than 100 % to span the chord {chord} m"
            )));
        }
        if w == 0.0 {
            // Weightless: a straight elastic cable, T = EA (chord/L0 − 1).
            let t = (chord / l0 - 1.0) / k;
            if t < 0.0 {
                return Err(Error::Invalid(format!(
                    "the weightless cable is slack: its unstretched length {l0} m is longer than the chord {chord} m"
                )));
            }
            return Ok(done(t * span / chord, t * rise / chord, 0));
        }
        if span <= 1e-12 * (l0 + rise.abs()) {
            // Vertical: B below A hangs on V ≤ 0; B above A holds V ≥ w L0.
            let wl = w * l0;
            let v = if rise < 0.0 {
                wl / 2.0 + (rise + l0) / (l0 * k)
            } else {
                wl / 2.0 + (rise - l0) / (l0 * k)
            };
            let ok = if rise < 0.0 { v <= 0.0 } else { v >= wl };
            if k == 0.0 || !ok || !v.is_finite() {
                return Err(Error::Invalid(format!(
                    "a vertical cable of unstretched length {l0} m over a height of {} m is slack or cannot reach",
                    rise.abs()
                )));
            }
            return Ok(done(0.0, v, 0));
        }
        // Start: a stretched cable (L0 ≤ chord) from the straight elastic one, a longer one from
        // Peyrot & Goulois' λ0.
        let (mut hf, mut v) = if l0 <= chord {
            let t = ((chord / l0 - 1.0) / k).max(w * l0);
            (t * span / chord, t * rise / chord + w * l0 / 2.0)
        } else {
            let lambda = (3.0 * ((l0 * l0 - rise * rise) / (span * span) - 1.0))
                .sqrt()
                .max(1e-6);
            (
                w * span / (2.0 * lambda),
                w / 2.0 * (l0 + rise / lambda.tanh()),
            )
        };
        let scale = l0 + chord;
        let resid = |hf: f64, v: f64| {
            let e = eval(w, k, hf, v, l0);
            ((e.x - span).hypot(e.z - rise), e)
        };
        let (mut norm, mut e) = resid(hf, v);
        for it in 1..=MAX_ITERATIONS {
            // x is a product with H (relative rounding), z a sum of terms of the size of L0.
            if (e.x - span).abs() <= 1e-14 * span && (e.z - rise).abs() <= 1e-14 * scale {
                return Ok(done(hf, v, it - 1));
            }
            // Unknowns (ln H, V): ∂/∂ln H = H ∂/∂H.
            let Some((du, dv)) = solve2(
                e.dx_dh * hf,
                e.dx_dv,
                e.dx_dv * hf,
                e.dz_dv,
                span - e.x,
                rise - e.z,
            ) else {
                break;
            };
            let du = du.clamp(-2.0, 2.0);
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let (h2, v2) = (hf * (alpha * du).exp(), v + alpha * dv);
                let (n2, e2) = resid(h2, v2);
                if n2.is_finite() && n2 < norm {
                    (hf, v, norm, e) = (h2, v2, n2, e2);
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        // Accept what rounding allows (sums of the size of L0), never a miss of the chord's size.
        if norm <= 1e-9 * chord + 1e-13 * scale {
            return Ok(done(hf, v, MAX_ITERATIONS));
        }
        Err(not_converged(&format!(
            "given the unstretched length; the end misses by {norm:.3e} m"
        )))
    }

    /// The catenary from `A` to `B` whose tension at `B` is `tension` (N): the direction of the
    /// end force and the unstretched length follow. `guess` is a previous solution's
    /// `(angle of the end force above the horizontal (rad), L0)` to start from (a warm start).
    /// Errors when no taut catenary has that end tension.
    pub fn solve_end_tension(
        &self,
        span: f64,
        rise: f64,
        tension: f64,
        guess: Option<(f64, f64)>,
    ) -> Result<Catenary> {
        let chord = check_ends(span, rise)?;
        if !(tension.is_finite() && tension > 0.0) {
            return Err(Error::Invalid(format!(
                "the end tension must be a positive number of N, got {tension}"
            )));
        }
        let (w, k) = (self.weight_per_length(), self.compliance());
        let done = |h: f64, v: f64, l0: f64, iterations: usize| Catenary {
            span,
            rise,
            unstretched_length: l0,
            horizontal_force: h,
            vertical_force_at_to: v,
            iterations,
            w,
            k,
        };
        if w == 0.0 {
            let l0 = chord / (1.0 + tension * k);
            return Ok(done(tension * span / chord, tension * rise / chord, l0, 0));
        }
        if span <= 1e-12 * chord {
            // Vertical: |rise| = L0 (1 + k (T ∓ w L0 / 2)), a quadratic in L0.
            let (a, b, c) = if rise < 0.0 {
                (k * w / 2.0, 1.0 + k * tension, rise)
            } else {
                (-k * w / 2.0, 1.0 + k * tension, -rise)
            };
            let l0 = if a == 0.0 {
                -c / b
            } else {
                // The root near |rise|, without cancellation: 2c / (−b − √(b² − 4ac)).
                let disc = b * b - 4.0 * a * c;
                if disc < 0.0 {
                    return Err(Error::Invalid(
                        "a vertical cable cannot have that end tension".into(),
                    ));
                }
                2.0 * c / (-b - disc.sqrt())
            };
            let v = if rise < 0.0 { -tension } else { tension };
            if l0.is_nan() || l0 <= 0.0 || (rise > 0.0 && tension < w * l0) {
                return Err(Error::Invalid(format!(
                    "a vertical cable rising {rise} m cannot hold its own weight at an end tension of {tension} N"
                )));
            }
            return Ok(done(0.0, v, l0, 0));
        }
        let (mut phi, mut l0) = guess
            .filter(|(p, l)| p.is_finite() && p.abs() < std::f64::consts::FRAC_PI_2 && *l > 0.0)
            .unwrap_or_else(|| {
                // The chord direction turned by the parabola's sag, and the parabola's length.
                let h0 = tension * span / chord;
                let v0 = h0 * rise / span + w * chord / 2.0;
                let excess = w * w * span.powi(4) / (24.0 * tension * tension * chord);
                (v0.atan2(h0), (chord + excess) / (1.0 + tension * k))
            });
        let scale = chord;
        let resid = |phi: f64, l0: f64| {
            let (s, c) = phi.sin_cos();
            let e = eval(w, k, tension * c, tension * s, l0);
            ((e.x - span).hypot(e.z - rise), e)
        };
        let (mut norm, mut e) = resid(phi, l0);
        for it in 1..=MAX_ITERATIONS {
            if (e.x - span).abs() <= 1e-14 * span && (e.z - rise).abs() <= 1e-14 * scale {
                return Ok(done(tension * phi.cos(), tension * phi.sin(), l0, it - 1));
            }
            let (hf, v) = (tension * phi.cos(), tension * phi.sin());
            // ∂/∂φ = −V ∂/∂H + H ∂/∂V (∂z/∂H = ∂x/∂V).
            let dx_dphi = -v * e.dx_dh + hf * e.dx_dv;
            let dz_dphi = -v * e.dx_dv + hf * e.dz_dv;
            let Some((dphi, dl)) =
                solve2(dx_dphi, e.dx_dl, dz_dphi, e.dz_dl, span - e.x, rise - e.z)
            else {
                break;
            };
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..30 {
                let (p2, l2) = (phi + alpha * dphi, l0 + alpha * dl);
                if p2.abs() < std::f64::consts::FRAC_PI_2 && l2 > 0.0 {
                    let (n2, e2) = resid(p2, l2);
                    if n2.is_finite() && n2 < norm {
                        (phi, l0, norm, e) = (p2, l2, n2, e2);
                        accepted = true;
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !accepted {
                break;
            }
        }
        if norm <= 1e-9 * scale {
            return Ok(done(
                tension * phi.cos(),
                tension * phi.sin(),
                l0,
                MAX_ITERATIONS,
            ));
        }
        Err(not_converged("given the end tension"))
    }
}

impl Catenary {
    /// Where the curve of these forces ends, `(x, z)` from `A`, m: `(span, rise)` for a solved
    /// catenary (the closed forms, weightless or vertical, end there by construction). What a
    /// caller checks a result against.
    pub fn end_point(&self) -> (f64, f64) {
        if self.w == 0.0 || self.horizontal_force == 0.0 {
            return (self.span, self.rise);
        }
        let e = eval(
            self.w,
            self.k,
            self.horizontal_force,
            self.vertical_force_at_to,
            self.unstretched_length,
        );
        (e.x, e.z)
    }

    /// Upward vertical force the frame applies to the cable at `A`, N: `w L0 − V`.
    pub fn vertical_force_at_from(&self) -> f64 {
        self.w * self.unstretched_length - self.vertical_force_at_to
    }

    /// Tension at `A` (the exit), N.
    pub fn tension_from(&self) -> f64 {
        self.horizontal_force
            .hypot(self.vertical_force_at_to - self.w * self.unstretched_length)
    }

    /// Tension at `B` (the platform), N.
    pub fn tension_to(&self) -> f64 {
        self.horizontal_force.hypot(self.vertical_force_at_to)
    }

    /// The larger of the two end tensions, N (the one the tension limits apply to).
    pub fn max_tension(&self) -> f64 {
        self.tension_from().max(self.tension_to())
    }

    /// Weight of the whole cable, N.
    pub fn weight(&self) -> f64 {
        self.w * self.unstretched_length
    }

    /// Stretched (arc) length `L0 + ∫ T ds / EA`, m.
    pub fn stretched_length(&self) -> f64 {
        let (h, v, l0) = (
            self.horizontal_force,
            self.vertical_force_at_to,
            self.unstretched_length,
        );
        if self.k == 0.0 {
            return l0;
        }
        let integral = if self.w == 0.0 {
            h.hypot(v) * l0
        } else {
            let wl = self.w * l0;
            let va = v - wl;
            let (tb, ta) = (h.hypot(v), h.hypot(va));
            let da = if h > 0.0 {
                dasinh(h, v, va, tb, ta, wl)
            } else {
                0.0
            };
            // (V T_B − V_A T_A + H² Δasinh) / 2w with V − V_A = w L0 and T_B − T_A written
            // without cancellation: L0/2 [T_B + V_A (V + V_A)/(T_B + T_A)] + H² Δasinh / 2w.
            let tt = if tb + ta > 0.0 {
                va * (v + va) / (tb + ta)
            } else {
                0.0
            };
            l0 / 2.0 * (tb + tt) + h * h * da / (2.0 * self.w)
        };
        l0 + self.k * integral
    }

    /// The point at unstretched arc length `s` from `A`: `(x, z)`, m (module docs).
    pub fn point(&self, s: f64) -> (f64, f64) {
        let (h, k) = (self.horizontal_force, self.k);
        if self.w == 0.0 {
            let t = self.tension_to();
            let stretch = 1.0 + k * t;
            if t == 0.0 {
                let f = s / self.unstretched_length;
                return (f * self.span, f * self.rise);
            }
            return (
                s * stretch * h / t,
                s * stretch * self.vertical_force_at_to / t,
            );
        }
        let w = self.w;
        let va = self.vertical_force_at_to - w * self.unstretched_length;
        let vs = va + w * s;
        let (ts, ta) = (h.hypot(vs), h.hypot(va));
        let x = if h > 0.0 {
            h * s * k + h / w * dasinh(h, vs, va, ts, ta, w * s)
        } else {
            0.0
        };
        let z = va * s * k
            + w * s * s * k / 2.0
            + if ts + ta > 0.0 {
                s * (vs + va) / (ts + ta)
            } else {
                0.0
            };
        (x, z)
    }

    /// `n ≥ 2` points of the profile, evenly spaced in unstretched arc length, `(x, z)`, m.
    pub fn profile(&self, n: usize) -> Vec<(f64, f64)> {
        let n = n.max(2);
        (0..n)
            .map(|i| self.point(self.unstretched_length * i as f64 / (n - 1) as f64))
            .collect()
    }

    /// The largest vertical distance of the cable below its chord, m (0 for a vertical or a
    /// weightless cable): at the point whose tangent is parallel to the chord.
    pub fn max_sag(&self) -> f64 {
        if self.span <= 0.0 || self.w == 0.0 || self.horizontal_force <= 0.0 {
            return 0.0;
        }
        let h = self.horizontal_force;
        let va = self.vertical_force_at_to - self.w * self.unstretched_length;
        let s = ((h * self.rise / self.span - va) / self.w).clamp(0.0, self.unstretched_length);
        let (x, z) = self.point(s);
        (self.rise / self.span * x - z).max(0.0)
    }

    /// Unit tangent at `B` in the plane, `(H, V)/T`, pointing from `A`'s side towards `B`.
    pub fn tangent_at_to(&self) -> (f64, f64) {
        let t = self.tension_to();
        (self.horizontal_force / t, self.vertical_force_at_to / t)
    }

    /// Angle of the end force at `B` above the horizontal, rad (the warm start of
    /// [`CableMaterial::solve_end_tension`]).
    pub fn end_angle(&self) -> f64 {
        self.vertical_force_at_to.atan2(self.horizontal_force)
    }
}
