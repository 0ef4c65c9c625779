//! One elastic cable: a unilateral spring-damper between its exit point and its platform point.
//!
//! A cable of axial stiffness `EA` whose winch holds the unstretched length `L0` is a spring of
//! rate `k = EA / L0`. At the length `l` it pulls with
//!
//! ```text
//! T = max(0, k (l − L0) + c (l̇ − L̇0))   when l > L0,   T = 0 when l ≤ L0 (slack),
//! ```
//!
//! where `l̇ − L̇0` is the rate of stretch (`l̇` when the winch stands still). A cable pushes never,
//! and a slack cable pulls never (not even while it is being stretched back), so the damper only
//! ever takes energy out: with the elastic energy `½ k max(0, l − L0)²` the total energy of a
//! system with still winches cannot grow.
//!
//! The damping is given as a coefficient `c` (N·s/m) or as a ratio `ζ`: `c = 2 ζ √(k m / N)`, the
//! critical damping of the cable's share `m / N` of the moving mass on its own spring.

/// How the cables are damped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Damping ratio ζ (dimensionless, ≥ 0): `c_i = 2 ζ √(k_i m / N)`.
    Ratio(f64),
    /// The same coefficient `c` for every cable, N·s/m.
    Coefficient(f64),
}

impl Damping {
    /// The coefficient `c` (N·s/m) of a cable of rate `k` carrying the mass share `mass_share`.
    pub fn coefficient(&self, k: f64, mass_share: f64) -> f64 {
        match *self {
            Damping::Ratio(z) => 2.0 * z * (k * mass_share).sqrt(),
            Damping::Coefficient(c) => c,
        }
    }

    /// The damping ratio of a cable of rate `k` carrying `mass_share` (for the stable step).
    pub fn ratio(&self, k: f64, mass_share: f64) -> f64 {
        match *self {
            Damping::Ratio(z) => z,
            Damping::Coefficient(c) => c / (2.0 * (k * mass_share).sqrt()),
        }
    }
}

/// The tension of a cable stretched by `stretch` (m, `l − L0`) at the rate `stretch_rate` (m/s),
/// with spring rate `k` (N/m) and damping `c` (N·s/m): zero when slack, never negative.
#[inline]
pub fn tension(stretch: f64, stretch_rate: f64, k: f64, c: f64) -> f64 {
    if stretch <= 0.0 {
        0.0
    } else {
        (k * stretch + c * stretch_rate).max(0.0)
    }
}

/// The unstretched length that carries `tension` at the length `length`: `l / (1 + T/EA)`.
#[inline]
pub fn unstretched_length(length: f64, tension: f64, axial_stiffness: f64) -> f64 {
    length / (1.0 + tension / axial_stiffness)
}

/// The elastic energy `½ k max(0, l − L0)²` of a cable, J.
#[inline]
pub fn elastic_energy(stretch: f64, k: f64) -> f64 {
    if stretch > 0.0 {
        0.5 * k * stretch * stretch
    } else {
        0.0
    }
}
