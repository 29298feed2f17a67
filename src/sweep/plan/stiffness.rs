//! How stiff a scenario's Riccati equation is, and the RK4 steps that keep it stable:
//! h·ρ ≤ [`MAX_STIFF_STEP`] for a bound ρ of the right-hand side's Lipschitz constant, split
//! into its linear part (diffusion and flow) and its quadratic part (the actuators), one bound
//! for each model.

use crate::format::scenario::Scenario;
use crate::linalg::vector::phi1;
use crate::model::galerkin;

/// Fewest RK4 steps per guidance interval (the accuracy floor; see the convergence study).
pub const MIN_STEPS_PER_INTERVAL: usize = 5;
/// Largest h·ρ allowed for the stiffness bound ρ of [`stiffness`] (classical RK4 is
/// stable up to about 2.78 on the negative real axis).
pub const MAX_STIFF_STEP: f64 = 2.4;

/// Stiffness bound ρ of the Riccati right-hand side, split into (linear part, quadratic part).
///
/// The paper's model (1D, no flow): the diffusion part 2a(Nπ)² and the quadratic part
/// 2‖S‖‖G‖, with ‖S(t)‖ ≤ w_f + w·t_f (the cost without control bounds it) and
/// ‖G‖ ≤ Σ_i b_i² max_ξ ‖B̂_i(ξ)‖² / R_i, B̂_i the unit-gain input column ([`unit_column_bound`]).
///
/// Flow or the square: the linear part 2‖A_N‖₂ with ‖A_N‖₂ ≤ aπ²·d·n² + (|v_x| + |v_y|)‖C‖₂,
/// and ‖S‖ bounded by the uncontrolled cost (tighter than q_f + q·t_f since A_N's symmetric
/// part is D); in 2D the unit column's squared norm is at most the square of the 1D bound
/// (the column is a product of two 1D columns).
pub fn stiffness(s: &Scenario) -> (f64, f64) {
    if !s.is_extended() {
        let n = s.modes as f64 * std::f64::consts::PI;
        let diffusion = 2.0 * s.diffusivity * n * n;
        let s_bound = s.terminal_weight + s.state_weight * s.horizon;
        let g_bound: f64 = s
            .actuators
            .iter()
            .map(|a| a.gain * a.gain * unit_column_bound(a.half_width, s.modes) / a.control_weight)
            .sum();
        return (diffusion, 2.0 * s_bound * g_bound);
    }
    let n = s.modes;
    let np = n as f64 * std::f64::consts::PI;
    let speed = s.advection.abs()
        + if s.dimension == 2 {
            s.advection_y.abs()
        } else {
            0.0
        };
    let c_norm = if speed > 0.0 { advection_norm(n) } else { 0.0 };
    let linear = 2.0 * (s.diffusivity * np * np * s.dimension as f64 + speed * c_norm);
    // ‖S(τ)‖ ≤ the uncontrolled cost's ‖P(τ)‖ ≤ q_f e^{2μτ} + q (1 − e^{2μτ})/(−2μ), with μ the
    // log-norm of A_N: the largest eigenvalue of its symmetric part D (C is skew), −aπ²d;
    // monotone in τ, so its largest value is at τ = 0 or τ = t_f.
    let mu2 = -2.0 * s.diffusivity * std::f64::consts::PI.powi(2) * s.dimension as f64;
    let e = (mu2 * s.horizon).exp();
    let s_bound = s
        .terminal_weight
        .max(s.terminal_weight * e + s.state_weight * s.horizon * phi1(mu2 * s.horizon));
    let g_bound: f64 = s
        .actuators
        .iter()
        .map(|a| {
            let one = unit_column_bound(a.half_width, n);
            a.gain * a.gain * one.powi(s.dimension as i32) / a.control_weight
        })
        .sum();
    (linear, 2.0 * s_bound * g_bound)
}

/// The bound of [`stiffness`] on max_ξ ‖B̂(ξ)‖² for the unit-gain input column of a footprint
/// of half width `half_width` on `modes` sine modes: sampled on 16·modes + 64 positions (so the
/// highest harmonic turns by at most π/16 between them and the sampled maximum is within about
/// 2 % of the true one), enlarged by 10 %, at most min(2·modes, 1/(2w)) (|⟨φ_n, K⟩| ≤ √2, and
/// Bessel's inequality). Per axis on the square.
pub fn unit_column_bound(half_width: f64, modes: usize) -> f64 {
    let mut col = vec![0.0; modes];
    let mut max_norm2 = 0.0f64;
    let grid = 16 * modes + 64;
    for j in 0..=grid {
        let xi = j as f64 / grid as f64;
        galerkin::input_column(1.0, half_width, xi, &mut col, None);
        max_norm2 = max_norm2.max(col.iter().map(|c| c * c).sum());
    }
    (1.1 * max_norm2).min((2.0 * modes as f64).min(0.5 / half_width))
}

/// The spectral norm of the advection matrix C on n modes (its largest singular value).
fn advection_norm(n: usize) -> f64 {
    let c = galerkin::advection_matrix(n);
    let cm = nalgebra::DMatrix::from_row_slice(n, n, &c);
    let ctc = cm.transpose() * &cm;
    nalgebra::SymmetricEigen::new(ctc)
        .eigenvalues
        .iter()
        .fold(0.0f64, |acc, &v| acc.max(v))
        .sqrt()
}

/// Steps per interval of length `interval` that keep h·ρ ≤ [`MAX_STIFF_STEP`] for the
/// stiffness bound ρ, and at least [`MIN_STEPS_PER_INTERVAL`] (a huge or non-finite bound
/// gives a count that every size check refuses).
fn stable_steps(interval: f64, rho: f64) -> usize {
    let by_stability = (interval * rho / MAX_STIFF_STEP).ceil();
    let by_stability = if by_stability.is_finite() && by_stability < 1e9 {
        by_stability as usize
    } else {
        usize::MAX / 4
    };
    by_stability.max(MIN_STEPS_PER_INTERVAL)
}

/// RK4 steps per guidance interval: at least [`MIN_STEPS_PER_INTERVAL`] (accuracy, see the
/// convergence study in the README), and enough that h·ρ ≤ [`MAX_STIFF_STEP`] for the sum ρ
/// of the two parts of [`stiffness`], which keeps every step inside classical RK4's
/// stability region. Both models.
pub fn rk4_steps_per_interval(s: &Scenario) -> usize {
    let (linear, quadratic) = stiffness(s);
    stable_steps(s.horizon / s.intervals as f64, linear + quadratic)
}

/// Total RK4 steps of the Riccati sweep, K · [`rk4_steps_per_interval`].
pub fn rk4_time_steps(s: &Scenario) -> usize {
    rk4_steps_per_interval(s).saturating_mul(s.intervals)
}
