//! Following a drag: what a re-solve takes over from the solve before it, the prediction of
//! the next optimum, and the mirror images of earlier ones.

use crate::format::scenario::Scenario;
use crate::linalg::vector::dot;
use crate::objective::Criterion;
use crate::optimize::run::Curvature;

/// What a re-solve takes over from the solve before it, so that a drag or a scrubbed field is
/// followed in a few iterations ([`MultistartRun::trail`](crate::optimize::MultistartRun::trail), [`MultistartRun::follow`](crate::optimize::MultistartRun::follow)): that
/// solve's best guidance, the guidance that solve itself followed (when it was a re-solve),
/// and the L-BFGS curvature pairs of the run that found the best.
///
/// A re-solve from a trail starts at the lowest-cost of up to three points (one cost
/// evaluation each): the last optimum p_k; the prediction of the optimum for the edited
/// scenario from the trail's last few optima; and the image of an earlier optimum of the drag
/// under a symmetry of the model that takes its scenario near the edited one (below). Its
/// initial Hessian model is the last run's curvature pairs: its first step is then the
/// quasi-Newton correction −H⁻¹∇J of the optimum to the edit.
///
/// The prediction: while the edits move the scenario's numbers θ ([`parameters`]) along one
/// line (the same field dragged or scrubbed), the optima p_k, p_{k−1}, p_{k−2} at θ_k, θ_{k−1},
/// θ_{k−2} are extrapolated to the new θ by the polynomial through them in the position
/// along that line ([`TRAIL_HISTORY`] earlier optima: quadratic). Steps of any size are
/// followed, and a step back lands on the optimum found there. On the paper example, ξ0
/// stepped by 0.01, the quadratic's start is 1.5e-6 above the new optimum where the secant
/// 2p_k − p_{k−1}'s was 1.2e-3 and p_k's 2e-2 (relative); stepped back and forth, a re-solve
/// takes 3 evaluations (`cargo run --release --example warm_trace [alternate]`,
/// `tests::following_a_drag_takes_fewer_evaluations`).
///
/// The images: the mirror x ↦ 1 − x takes the paper's example at ξ0 onto the one at 1 − ξ0,
/// and an AP optimum onto an optimum ([`crate::model::symmetry`]). A drag that crosses the middle has
/// passed near the mirror image of where it is, and the image of the optimum found there is a
/// start as close as the last optimum, and on the image of the branch it followed (the global
/// minimum, where the drag's own minimum is another beyond the middle, 5 – 15 % higher, until
/// it folds). The trail keeps the drag's last [`TRAIL_ARCHIVE`] optima for this. Dragged from
/// 0.1 to 0.9 by 0.04, the re-solves take 147 fine evaluations against 307 without the
/// images, and each past the middle 6 – 7 (`cargo run --release --example drag_path`,
/// `tests::a_drag_past_the_middle_starts_from_the_mirror_image_of_the_optimum_it_passed`).
#[derive(Clone)]
pub struct Trail {
    pub(super) guidance: Vec<f64>,
    /// θ of the scenario `guidance` is the optimum of.
    pub(super) at: Vec<f64>,
    /// Earlier optima of the drag and their θ, the newest first, at most [`TRAIL_HISTORY`].
    pub(super) history: Vec<(Vec<f64>, Vec<f64>)>,
    pub(super) curvature: Curvature,
    /// The drag's optima before this one with their scenarios, the newest first, at most
    /// [`TRAIL_ARCHIVE`]: a re-solve also tries the image of the one that a symmetry of the
    /// model takes nearest its scenario ([`Trail::image_start`]).
    pub(super) archive: Vec<(Scenario, Vec<f64>)>,
}

/// How many optima before a trail's own it keeps for the prediction ([`Trail`]).
pub const TRAIL_HISTORY: usize = 2;

/// How many earlier optima of a drag a [`Trail`] keeps for their images.
pub const TRAIL_ARCHIVE: usize = 64;

/// How far (in the actuators' starts) the image of an earlier optimum's scenario may land
/// from the scenario re-solved for the image to be tried as its start ([`Trail`]): about
/// the length of a fast drag's step.
pub const IMAGE_REACH: f64 = 0.05;

/// The largest step, in units of the span of the optima it extrapolates from, that
/// [`Trail`]'s prediction takes (beyond it the re-solve starts at p_k).
pub const MAX_EXTRAPOLATION: f64 = 4.0;

/// The numbers of a scenario as its file writes them, in one fixed order (θ of [`Trail`]).
pub fn parameters(s: &Scenario) -> Vec<f64> {
    pub(super) fn walk(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Number(n) => out.extend(n.as_f64()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    if let Ok(v) = serde_json::to_value(s) {
        walk(&v, &mut out);
    }
    out
}

/// a − b, if they have one length (scenarios of one shape).
pub(super) fn sub(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    (a.len() == b.len()).then(|| a.iter().zip(b).map(|(x, y)| x - y).collect())
}

impl Trail {
    /// The prediction of [`Trail`] for a scenario with numbers `theta` ([`predict`]).
    pub(super) fn predict(&self, theta: &[f64]) -> Option<Vec<f64>> {
        predict(&self.guidance, &self.at, &self.history, theta)
    }

    /// The best guidance of the solve it was taken from (K·m values).
    pub fn guidance(&self) -> &[f64] {
        &self.guidance
    }

    /// The image of the archived optimum whose scenario a symmetry of the model takes
    /// nearest `s` (within [`IMAGE_REACH`]; [`crate::model::symmetry::nearly_between`], which asks
    /// every field but the starts to agree, so K, m and the guidance's length).
    pub(super) fn image_start(&self, s: &Scenario, criterion: &Criterion) -> Option<Vec<f64>> {
        let (sym, g, _) = self
            .archive
            .iter()
            .filter_map(|(a, g)| {
                let (sym, d) =
                    crate::model::symmetry::nearly_between(a, s, criterion, IMAGE_REACH)?;
                Some((sym, g, d))
            })
            .min_by(|x, y| x.2.total_cmp(&y.2))?;
        Some(sym.guidance(s, g))
    }
}

/// The optimum at numbers `theta` predicted from the optimum `guidance` at `at` and the
/// earlier ones of `history` (newest first), as [`Trail`] says; `None` when no earlier optimum
/// lies on the line of this edit, or the edit is too long for them.
pub(super) fn predict(
    guidance: &[f64],
    at: &[f64],
    history: &[(Vec<f64>, Vec<f64>)],
    theta: &[f64],
) -> Option<Vec<f64>> {
    let d = sub(theta, at)?;
    let dd = dot(&d, &d);
    if dd == 0.0 {
        return None;
    }
    // Positions along the edit: p_k at 0, the new scenario at 1.
    let mut points: Vec<(f64, &[f64])> = vec![(0.0, guidance)];
    for (g, at_j) in history {
        let Some(u) = sub(at_j, at).filter(|_| g.len() == guidance.len()) else {
            break;
        };
        let (uu, ud) = (dot(&u, &u), dot(&u, &d));
        // not on the line of this edit (|cos| < 0.999): neither are the ones before
        if uu == 0.0 || ud * ud < 0.998 * uu * dd {
            break;
        }
        let s = ud / dd;
        // the same place again (back and forth): the newer optimum stands for it
        if points.iter().all(|(t, _)| (t - s).abs() > 1e-9) {
            points.push((s, g));
        }
    }
    let span = points.iter().map(|(s, _)| s.abs()).fold(0.0, f64::max);
    if points.len() < 2 || span * MAX_EXTRAPOLATION < 1.0 {
        return None;
    }
    // Lagrange's polynomial through the points, at 1.
    let mut out = vec![0.0; guidance.len()];
    for (j, (sj, pj)) in points.iter().enumerate() {
        let w: f64 = points
            .iter()
            .enumerate()
            .filter(|&(i, _)| i != j)
            .map(|(_, (si, _))| (1.0 - si) / (sj - si))
            .product();
        for (o, v) in out.iter_mut().zip(pj.iter()) {
            *o += w * v;
        }
    }
    out.iter().all(|v| v.is_finite()).then_some(out)
}
