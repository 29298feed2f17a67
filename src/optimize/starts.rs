//! The documented multistart set, and where a warm start goes in it.

use std::f64::consts::PI;

use crate::format::scenario::Scenario;

/// A named starting guidance.
#[derive(Debug, Clone, PartialEq)]
pub struct Start {
    /// E.g. `"sine 2 −"`.
    pub label: String,
    /// K·m values.
    pub guidance: Vec<f64>,
}

/// Displacement scale of the default starts, as a fraction of the domain.
pub const START_DISPLACEMENT: f64 = 0.2;

/// The documented multistart set. Each start prescribes a displacement d(t) for every
/// actuator and sets p = d'(t)/β at the interval midpoints (p = 0 where β = 0); actuator i's
/// displacement is multiplied by (−1)^i so that a team starts spreading out:
///
/// - `parked`: d ≡ 0;
/// - `constant ±`: d = ±D t/t_f;
/// - `sine k ±`, k = 1, 2, 3: d = ±D sin(kπ t/t_f),
///
/// with D = [`START_DISPLACEMENT`]. The set is closed under d → −d, which mirrors a start
/// about the actuator's position, so mirrored scenarios get mirrored starts.
///
/// In 2D (rows of m·2 values, actuator-major) each displacement is along one axis: `parked`,
/// then `x constant ±`, `x sine 1 ±`, `x sine 2 ±` (the displacement on x, none on y), then
/// the same six on y — 13 starts, with the (−1)^i factor as in 1D. The set is closed under
/// the mirror of either axis and under the swap x ↔ y, the symmetries of the square.
pub fn default_starts(s: &Scenario) -> Vec<Start> {
    if s.dimension == 2 {
        return default_starts_2d(s);
    }
    let (k, m, t) = (s.intervals, s.m(), s.horizon);
    let d = START_DISPLACEMENT;
    let make = |label: String, rate: &dyn Fn(f64) -> f64| -> Start {
        let mut g = vec![0.0; k * m];
        for row in 0..k {
            let tm = (row as f64 + 0.5) * t / k as f64;
            for (i, a) in s.actuators.iter().enumerate() {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                g[row * m + i] = if a.steering.abs() > 1e-12 {
                    sign * rate(tm) / a.steering
                } else {
                    0.0
                };
            }
        }
        Start { label, guidance: g }
    };
    let mut starts = vec![make("parked".into(), &|_| 0.0)];
    for (sign, name) in [(1.0, "+"), (-1.0, "−")] {
        starts.push(make(format!("constant {name}"), &|_| sign * d / t));
    }
    for freq in 1..=3 {
        for (sign, name) in [(1.0, "+"), (-1.0, "−")] {
            let w = freq as f64 * PI / t;
            starts.push(make(format!("sine {freq} {name}"), &move |x| {
                sign * d * w * (w * x).cos()
            }));
        }
    }
    starts
}

fn default_starts_2d(s: &Scenario) -> Vec<Start> {
    let (k, m, t) = (s.intervals, s.m(), s.horizon);
    let d = START_DISPLACEMENT;
    let make = |label: String, axis: usize, rate: &dyn Fn(f64) -> f64| -> Start {
        let mut g = vec![0.0; k * m * 2];
        for row in 0..k {
            let tm = (row as f64 + 0.5) * t / k as f64;
            for (i, a) in s.actuators.iter().enumerate() {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                if a.steering.abs() > 1e-12 {
                    g[row * m * 2 + 2 * i + axis] = sign * rate(tm) / a.steering;
                }
            }
        }
        Start { label, guidance: g }
    };
    let mut starts = vec![make("parked".into(), 0, &|_| 0.0)];
    for (axis, name) in [(0, "x"), (1, "y")] {
        for (sign, sn) in [(1.0, "+"), (-1.0, "−")] {
            starts.push(make(format!("{name} constant {sn}"), axis, &|_| {
                sign * d / t
            }));
        }
        for freq in 1..=2 {
            for (sign, sn) in [(1.0, "+"), (-1.0, "−")] {
                let w = freq as f64 * PI / t;
                starts.push(make(format!("{name} sine {freq} {sn}"), axis, &move |x| {
                    sign * d * w * (w * x).cos()
                }));
            }
        }
    }
    starts
}

/// The starts of an interactive solve: `warm` (K·m values, e.g. the previous optimum) first,
/// labelled `"warm start"`, when it has the right length and is finite; then the default set
/// when `multistart` is set or there is no usable warm start.
pub fn starts_with_warm(s: &Scenario, warm: Option<Vec<f64>>, multistart: bool) -> Vec<Start> {
    let mut starts = Vec::new();
    if let Some(w) = warm {
        if w.len() == s.intervals * s.width() && w.iter().all(|v| v.is_finite()) {
            starts.push(Start {
                label: "warm start".into(),
                guidance: w,
            });
        }
    }
    if multistart || starts.is_empty() {
        starts.extend(default_starts(s));
    }
    starts
}
