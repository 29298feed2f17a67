//! The time-stepping schedules both models' sweeps share, written once.
//!
//! RK4 in reversed time, step j from S_{j+1} to S_j with B at the nodes t = i·h/2: stage st
//! (0..4) reads B at node `2j + RK4_NODE_OFFSET[st]`, takes its input from the first stage's
//! plus [`rk4_stage_step`] times the previous stage's slope, and enters S_j with weight
//! [`rk4_weight`]:
//!
//! ```text
//! X1 = S_{j+1}          k1 = F(X1, t_{j+1})      weight h/6
//! X2 = X1 + h/2 k1      k2 = F(X2, t_j + h/2)    weight h/3
//! X3 = X1 + h/2 k2      k3 = F(X3, t_j + h/2)    weight h/3
//! X4 = X1 + h k3        k4 = F(X4, t_j)          weight h/6
//! ```
//!
//! The splittings are symmetric second-order schemes run at h and 2h; Richardson extrapolation
//! (4 S_h − S_2h)/3 ([`richardson`]) makes them fourth order, and the reverse sweeps seed the
//! two runs with the same weights ([`RICHARDSON_WEIGHTS`]).

/// Where RK4 stage st of step j reads B: node `2j + RK4_NODE_OFFSET[st]`.
pub(crate) const RK4_NODE_OFFSET: [usize; 4] = [2, 1, 1, 0];

/// The step from the first stage's input to stage st's (st = 1, 2, 3): h/2, h/2, h.
#[inline]
pub(crate) fn rk4_stage_step(st: usize, h: f64) -> f64 {
    if st == 3 {
        h
    } else {
        0.5 * h
    }
}

/// The weight of stage st's slope in the step: h/6, h/3, h/3, h/6.
#[inline]
pub(crate) fn rk4_weight(st: usize, h: f64) -> f64 {
    if st == 0 || st == 3 {
        h / 6.0
    } else {
        h / 3.0
    }
}

/// ∂S_0/∂S_h and ∂S_0/∂S_2h of the extrapolation [`richardson`].
pub(crate) const RICHARDSON_WEIGHTS: [f64; 2] = [4.0 / 3.0, -1.0 / 3.0];

/// The extrapolated value (4 S_h − S_2h)/3 from a symmetric second-order scheme's values at
/// step h (`fine`) and 2h (`coarse`), elementwise.
pub(crate) fn richardson(fine: &[f64], coarse: &[f64], out: &mut [f64]) {
    for ((e, &f), &c) in out.iter_mut().zip(fine).zip(coarse) {
        *e = (4.0 * f - c) / 3.0;
    }
}
