//! The bound on a sweep's size, one rule for both models: the tape (S at every step) holds at
//! most [`MAX_TAPE_ENTRIES`] numbers, and the linear part of a flow's sweep does at most
//! [`MAX_DENSE_WORK`] multiply-adds, at RK4's stable step ([`rk4_steps_per_interval`]), the
//! most steps any scheme the plan chooses takes.

use super::stiffness::{rk4_steps_per_interval, stiffness, MIN_STEPS_PER_INTERVAL};
use crate::error::{Error, Result};
use crate::format::scenario::Scenario;
use crate::sweep::dense::Path;

/// Bound on N² × (RK4 steps + 1), the numbers of the tape's S_j: 8 bytes × 2²³ = 64 MiB per
/// recorded matrix sequence.
pub const MAX_TAPE_ENTRIES: usize = 1 << 23;

/// Bound on the multiply-adds of the linear part of one sweep (N³·M dense, N²·n·M Kronecker):
/// 2³¹, a few seconds natively.
pub const MAX_DENSE_WORK: usize = 1 << 31;

/// The size of an RK4 sweep of `s` with `n_sub` steps per interval: (tape numbers N²·(M+1),
/// multiply-adds of its linear part, those per step). The work is the sine-basis kernels',
/// which the eigenbasis falls back to; a diagonal A_N costs nothing next to the quadratic
/// term.
fn sweep_size(s: &Scenario, n_sub: usize) -> (usize, usize, usize) {
    let n = s.n_modes();
    let steps = n_sub.saturating_mul(s.intervals);
    let tape = n.saturating_mul(n).saturating_mul(steps.saturating_add(1));
    let per_step = match Path::sine_basis(s) {
        Path::Dense => n * n * n,
        Path::Kronecker => n * n * s.modes,
        Path::Diagonal | Path::Eigenbasis => 0,
    };
    (tape, per_step.saturating_mul(steps), per_step)
}

/// Whether an RK4 sweep of `s` with `n_sub` steps per interval is within the bounds of
/// [`check_size`].
pub fn fits(s: &Scenario, n_sub: usize) -> bool {
    let (tape, work, _) = sweep_size(s, n_sub);
    tape <= MAX_TAPE_ENTRIES && work <= MAX_DENSE_WORK
}

/// Refuses a scenario whose sweep would be too large, naming the field to lower: `modes` when
/// the mode count alone makes it too large (at [`MIN_STEPS_PER_INTERVAL`]), else the field
/// that makes the problem stiff (`diffusivity`, `advection`, or the actuator with the largest
/// gain²/control_weight). Part of [`crate::validate`]; every objective checks it too.
pub fn check_size(s: &Scenario) -> Result<()> {
    let n = s.n_modes();
    let n_sub = rk4_steps_per_interval(s);
    if fits(s, n_sub) {
        return Ok(());
    }
    let (tape, work, per_step) = sweep_size(s, n_sub);
    let steps = n_sub.saturating_mul(s.intervals);
    let (linear, quadratic) = stiffness(s);
    let fewest = MIN_STEPS_PER_INTERVAL * s.intervals;
    let field = if n * n * (fewest + 1) > MAX_TAPE_ENTRIES
        || per_step.saturating_mul(fewest) > MAX_DENSE_WORK
    {
        "modes".to_string()
    } else if linear >= quadratic {
        let np = s.modes as f64 * std::f64::consts::PI;
        if 2.0 * s.diffusivity * np * np * s.dimension as f64 >= 0.5 * linear {
            "diffusivity".to_string()
        } else {
            "advection".to_string()
        }
    } else {
        let gain2_over_r = |k: usize| s.actuators[k].gain.powi(2) / s.actuators[k].control_weight;
        let worst = (0..s.m())
            .max_by(|&i, &j| gain2_over_r(i).total_cmp(&gain2_over_r(j)))
            .unwrap_or(0);
        format!("actuators[{worst}].control_weight")
    };
    let stiff = "fewer modes or intervals, or a less stiff scenario (lower diffusivity, flow, \
                 gain or the state weights, or raise control_weight)";
    // The linear part's work is a bound only where it has any (a flow's dense or Kronecker
    // kernels); a diagonal A_N is bounded by the tape alone.
    let (got_work, allowed_work) = if per_step > 0 {
        (
            format!(" and {work} multiply-adds of the linear part"),
            format!(
                " and at most {MAX_DENSE_WORK} multiply-adds (N³ × steps with a flow in 1D, \
                 N² × n × steps in 2D)"
            ),
        )
    } else {
        (String::new(), String::new())
    };
    Err(Error::invalid(
        field,
        format!(
            "the Riccati sweep would need {steps} RK4 steps on N = {n} modes (stiffness {linear:.3e} \
             from diffusion and flow, {quadratic:.3e} from the actuators' gain²/control_weight): a \
             tape of {tape} numbers{got_work}"
        ),
        format!("a tape of at most {MAX_TAPE_ENTRIES} numbers (N² × steps){allowed_work}: {stiff}"),
    ))
}
