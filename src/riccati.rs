//! The Riccati sweep (paper, eqs. 11–12), backward in time, recorded on a tape for the adjoint.
//!
//! ```text
//! −dS/dt = AᵀS + SA + Q − S B R⁻¹ Bᵀ S,   S(t_f) = Q_f
//! ```
//!
//! Two discretisations ([`Scheme`]), both in reversed time τ = t_f − t with M = K·n_sub equal
//! steps h = t_f/M and B(ξ(t)) evaluated at the exact actuator positions at the nodes
//! t = j·h/2:
//!
//! - [`Scheme::Rk4`], classical RK4 (below), whose step is bound by stability once the
//!   scenario is stiff;
//! - [`Scheme::Splitting`], Strang splitting with Richardson extrapolation
//!   ([`crate::splitting`]), which integrates the stiff diffusion exactly and has no step bound.
//!
//! RK4: with F(X, t) = AX + XA + Q − Y R⁻¹ Yᵀ, Y = X B(t) (A diagonal, so AX + XA is
//! (λ_a+λ_b)X_ab, and the quadratic term is a rank-m product), step j goes from S_{j+1} at
//! t_{j+1} to S_j:
//!
//! ```text
//! X1 = S_{j+1}          k1 = F(X1, t_{j+1})
//! X2 = X1 + h/2 k1      k2 = F(X2, t_j + h/2)
//! X3 = X1 + h/2 k2      k3 = F(X3, t_j + h/2)
//! X4 = X1 + h k3        k4 = F(X4, t_j)
//! S_j = X1 + h/6 (k1 + 2k2 + 2k3 + k4)
//! ```
//!
//! Every matrix is symmetric and kept as its upper triangle ([`crate::packed`]); each stage is
//! one pass over that triangle which forms k, adds it to S_j, forms the next stage input and
//! accumulates its product Y = X B. The tape keeps what the reverse sweep in
//! [`crate::adjoint`] needs and nothing else: Y and Z = X ∂B/∂ξ (N×m each) for every stage,
//! and S_j. All buffers are allocated once per tape; the time loop allocates nothing.

use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::galerkin;
use crate::packed::{self, dot};
use crate::scenario::Scenario;
use crate::splitting::Strang;

/// Fewest RK4 steps per guidance interval (the accuracy floor; see the convergence study).
pub const MIN_STEPS_PER_INTERVAL: usize = 5;
/// Largest h·ρ allowed for the stiffness bound ρ of [`stiffness`] (classical RK4 is
/// stable up to about 2.78 on the negative real axis).
pub const MAX_STIFF_STEP: f64 = 2.4;
/// Relative error of S_N(0)'s largest eigenvalue that [`steps_per_interval`] aims at for
/// [`Scheme::Splitting`] (half the 1e-8 that the high-N benchmark is held to).
pub const SPLITTING_TOLERANCE: f64 = 5e-9;
/// Most splitting steps per interval that [`steps_per_interval`] tries.
pub const MAX_SPLITTING_STEPS: usize = 256;

/// How the Riccati equation is integrated in time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Classical RK4; the step is bound by h·ρ ≤ [`MAX_STIFF_STEP`] (stability).
    Rk4,
    /// Strang splitting (exact diagonal exponential, exact rank-m quadratic flow), Richardson
    /// extrapolated to fourth order; the step is set by accuracy alone.
    Splitting,
}

impl Scheme {
    /// The splitting where its step estimate ([`steps_per_interval`]) asks at most
    /// [`SPLITTING_STEP_RATIO`] times RK4's steps per interval, RK4 otherwise. At its own step
    /// the splitting is the more accurate (the paper example, 8 steps against RK4's 5: 1.3e-9
    /// against 2.9e-9 relative in the cost) and a step costs about a quarter of RK4's (one pass
    /// over S against four, and a factored adjoint, [`Strang::reverse_factored`]). With few
    /// long intervals it asks far more steps than RK4's stability bound (K = 8, N = 6: 256
    /// against 19), and RK4 is the cheaper. RK4 stays selectable ([`Tape::with_scheme`]) as
    /// the baseline the benchmarks time it against.
    pub fn for_scenario(s: &Scenario) -> Scheme {
        if default_splitting_steps(s).is_some() {
            Scheme::Splitting
        } else {
            Scheme::Rk4
        }
    }
}

/// [`Scheme::for_scenario`] takes the splitting while its steps per interval are at most this
/// many times RK4's: per step per interval the paper example's cost and gradient takes
/// 0.064 ms with the splitting (0.51 ms at 8) and 0.43 ms with RK4 (2.1 ms at 5)
/// (`cargo run --release --example sweep_time`).
pub const SPLITTING_STEP_RATIO: usize = 4;

/// Steps per guidance interval for `scheme` on scenario `s`.
///
/// RK4: [`rk4_steps_per_interval`] (the stability bound). Splitting: set by accuracy, a
/// step-halving estimate made once per model, so the objective stays one smooth function of
/// the guidance and of the starts. The estimate sweeps [`estimate_scenario`] (the actuators
/// started evenly spread) under two reference guidances (none, and a sine that moves each
/// actuator by ±0.25) at n = 2, 4, 8, … steps per interval and takes
/// the first n whose λ_max(S_N(0)) differs from the one at 2n by at most
/// [`SPLITTING_TOLERANCE`] relative, for both (the extrapolated scheme is fourth order, so that
/// difference is 15/16 of the error at n).
///
/// For the default choice ([`Scheme::for_scenario`]) the estimate stops at
/// [`SPLITTING_STEP_RATIO`] times RK4's steps; it is a pure function of the model, and one
/// solve asks it several times (the objective, the closed loop, the parked cost, the error
/// estimate), as does each re-solve of a drag, so each thread remembers the last few answers
/// ([`ESTIMATES_REMEMBERED`]). Asked for the splitting where the default is RK4, it runs on up
/// to [`MAX_SPLITTING_STEPS`].
pub fn steps_per_interval(s: &Scenario, scheme: Scheme) -> usize {
    match scheme {
        Scheme::Rk4 => rk4_steps_per_interval(s),
        Scheme::Splitting => default_splitting_steps(s).unwrap_or_else(|| {
            splitting_estimate(&estimate_scenario(s), MAX_SPLITTING_STEPS)
                .unwrap_or(MAX_SPLITTING_STEPS)
        }),
    }
}

/// How many default step choices [`steps_per_interval`] remembers per thread.
pub const ESTIMATES_REMEMBERED: usize = 4;

/// The splitting's steps per interval if they are at most [`SPLITTING_STEP_RATIO`] times
/// RK4's, remembered per thread.
fn default_splitting_steps(s: &Scenario) -> Option<usize> {
    thread_local! {
        static ESTIMATES: std::cell::RefCell<Vec<(Scenario, Option<usize>)>> =
            const { std::cell::RefCell::new(Vec::new()) };
    }
    let key = estimate_scenario(s);
    if let Some(n) = ESTIMATES.with_borrow(|m| m.iter().find(|(k, _)| *k == key).map(|&(_, n)| n)) {
        return n;
    }
    let n = splitting_estimate(&key, SPLITTING_STEP_RATIO * rk4_steps_per_interval(&key));
    ESTIMATES.with_borrow_mut(|m| {
        if m.len() == ESTIMATES_REMEMBERED {
            m.remove(0);
        }
        m.push((key, n));
    });
    n
}

/// The scenario the splitting's step estimate sweeps: `s` with its actuators started evenly
/// spread, actuator i of m at (i + 1)/(m + 1) (the paper example's 0.5 for one), and what the
/// Riccati sweep never reads (the mobility weights and targets, the initial condition) set to
/// their defaults. The step is then a property of the model, not of where the actuators
/// start or what moving them costs: one estimate serves a whole drag of a start, or a scrubbed
/// weight, and the objective is one smooth function of the starts (a step count that changed
/// along a drag would move the cost by its time error, about 10⁻⁹, in a jump).
pub fn estimate_scenario(s: &Scenario) -> Scenario {
    let mut key = s.clone();
    let m = key.actuators.len();
    let mobility = crate::scenario::Actuator::default();
    for (i, a) in key.actuators.iter_mut().enumerate() {
        a.start = (i + 1) as f64 / (m + 1) as f64;
        a.guidance_weight = mobility.guidance_weight;
        a.position_weight = mobility.position_weight;
        a.terminal_position_weight = mobility.terminal_position_weight;
        a.target = mobility.target;
    }
    key.initial_condition = None;
    key
}

/// The step-halving estimate of [`steps_per_interval`] for the splitting: the first n ≤
/// `limit` that meets [`SPLITTING_TOLERANCE`], or `None` (also if a sweep fails).
fn splitting_estimate(s: &Scenario, limit: usize) -> Option<usize> {
    let references = reference_guidances(s);
    let top = |n_sub: usize| -> Option<[f64; 2]> {
        let mut tape = Tape::with_scheme(s, Scheme::Splitting, n_sub);
        let motion = crate::motion::Motion::with_steps_per_interval(s, n_sub);
        let mut bounds = vec![0.0; (s.intervals + 1) * s.m()];
        let mut nodes = vec![0.0; motion.node_count() * s.m()];
        let mut out = [0.0; 2];
        for (r, p) in references.iter().enumerate() {
            motion.boundaries(p, &mut bounds);
            motion.nodes(p, &bounds, &mut nodes);
            tape.set_positions(&nodes, false);
            tape.sweep().ok()?;
            out[r] = crate::spectrum::Spectrum::new(tape.s0(), s.modes)
                .ok()?
                .max();
        }
        Some(out)
    };
    let differ = |a: [f64; 2], b: [f64; 2]| {
        a.iter()
            .zip(&b)
            .fold(0.0f64, |d, (x, y)| d.max((x - y).abs() / y.abs()))
    };
    let mut n_sub = 2;
    let mut coarse = top(n_sub)?;
    while n_sub <= limit && n_sub < MAX_SPLITTING_STEPS {
        let fine = top(2 * n_sub)?;
        if differ(coarse, fine) <= SPLITTING_TOLERANCE {
            return Some(n_sub);
        }
        n_sub *= 2;
        coarse = fine;
    }
    None
}

/// The two reference guidances of a splitting's step estimate (K × m·d values, row k, actuator
/// i, axis c at `k·m·d + i·d + c`): none (drift only), and one that moves every actuator by
/// ±0.25 on each axis and back twice over the horizon.
pub fn reference_guidances(s: &Scenario) -> [Vec<f64>; 2] {
    let (k, width, d) = (s.intervals, s.width(), s.dimension);
    let w = 4.0 * std::f64::consts::PI / s.horizon;
    let mut moving = vec![0.0; k * width];
    for row in 0..k {
        let t = (row as f64 + 0.5) * s.horizon / k as f64;
        for (i, a) in s.actuators.iter().enumerate() {
            if a.steering.abs() > 1e-12 {
                for c in 0..d {
                    moving[row * width + i * d + c] = 0.25 * w * (w * t).cos() / a.steering;
                }
            }
        }
    }
    [vec![0.0; k * width], moving]
}

/// Bound on N² × (number of RK4 steps): the Riccati tape holds four N×N matrices per step,
/// so this caps it at 4 × 8 bytes × 2²³ = 256 MiB.
pub const MAX_TAPE_ENTRIES: usize = 1 << 23;

/// The paper's model's bound (a 2D or advection scenario has [`crate::dense::check_size`];
/// [`crate::objective::check_size`] takes the one that applies).
///
/// Refuses a scenario whose RK4 sweep ([`rk4_time_steps`] on N modes) would pass
/// [`MAX_TAPE_ENTRIES`], naming the field that makes it stiff (the diffusivity, or the
/// actuator with the largest gain²/control_weight) and what to lower. Part of
/// [`crate::validate`]; every objective checks it too.
pub fn check_size(s: &Scenario) -> Result<()> {
    let steps = rk4_time_steps(s);
    let entries = steps.saturating_mul(s.modes * s.modes);
    if entries > MAX_TAPE_ENTRIES {
        let (diffusion, quadratic) = stiffness(s);
        let field = if diffusion >= quadratic {
            "diffusivity".to_string()
        } else {
            let worst = (0..s.m())
                .max_by(|&i, &j| {
                    let r = |k: usize| s.actuators[k].gain.powi(2) / s.actuators[k].control_weight;
                    r(i).total_cmp(&r(j))
                })
                .unwrap_or(0);
            format!("actuators[{worst}].control_weight")
        };
        return Err(Error::invalid(
                field,
                format!(
                    "the Riccati sweep would need {steps} RK4 steps on {} modes (stiffness {:.3e} from \
                     diffusivity × modes², {:.3e} from gain²/control_weight)",
                    s.modes, diffusion, quadratic
                ),
                format!(
                    "modes² × RK4 steps ≤ {MAX_TAPE_ENTRIES}; lower modes, intervals, diffusivity, \
                     gain or the state weights, or raise control_weight"
                ),
            ));
    }
    Ok(())
}

/// Stiffness bound ρ of the Riccati right-hand side, split into its diffusion part
/// 2a(Nπ)² and its quadratic part 2‖S‖‖G‖, with ‖S(t)‖ ≤ w_f + w·t_f (the cost without
/// control bounds it) and ‖G‖ ≤ Σ_i b_i² max_ξ ‖B̂_i(ξ)‖² / R_i, B̂_i the unit-gain input
/// column. The maximum over ξ ∈ [0, 1] is taken on 16N + 64 equally spaced positions (so the
/// highest harmonic turns by at most π/16 between them and the sampled maximum is within
/// about 2 % of the true one) and enlarged by 10 %; it never exceeds min(2N, 1/(2w_i))
/// (|⟨φ_n, K_i⟩| ≤ √2, and Bessel's inequality).
pub fn stiffness(s: &Scenario) -> (f64, f64) {
    let n = s.modes as f64 * std::f64::consts::PI;
    let diffusion = 2.0 * s.diffusivity * n * n;
    let s_bound = s.terminal_weight + s.state_weight * s.horizon;
    let g_bound: f64 = s
        .actuators
        .iter()
        .map(|a| a.gain * a.gain * unit_column_bound(a.half_width, s.modes) / a.control_weight)
        .sum();
    (diffusion, 2.0 * s_bound * g_bound)
}

/// The bound of [`stiffness`] on max_ξ ‖B̂(ξ)‖² for the unit-gain input column of a footprint
/// of half width `half_width` on `modes` sine modes: sampled on 16·modes + 64 positions,
/// enlarged by 10 %, at most min(2·modes, 1/(2w)). [`crate::dense::stiffness`] uses it per axis.
pub(crate) fn unit_column_bound(half_width: f64, modes: usize) -> f64 {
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

/// Steps per interval of length `interval` that keep h·ρ ≤ [`MAX_STIFF_STEP`] for the
/// stiffness bound ρ, and at least [`MIN_STEPS_PER_INTERVAL`] (a huge or non-finite bound
/// gives a count that every size check refuses).
pub(crate) fn stable_steps(interval: f64, rho: f64) -> usize {
    let by_stability = (interval * rho / MAX_STIFF_STEP).ceil();
    let by_stability = if by_stability.is_finite() && by_stability < 1e9 {
        by_stability as usize
    } else {
        usize::MAX / 4
    };
    by_stability.max(MIN_STEPS_PER_INTERVAL)
}

/// RK4 steps per guidance interval: at least [`MIN_STEPS_PER_INTERVAL`]
/// (accuracy, see the convergence study in the README), and enough that h·ρ ≤
/// [`MAX_STIFF_STEP`] for the stiffness bound ρ of [`stiffness`],
/// which keeps every step inside classical RK4's stability region.
pub fn rk4_steps_per_interval(s: &Scenario) -> usize {
    let (d, q) = stiffness(s);
    stable_steps(s.horizon / s.intervals as f64, d + q)
}

/// Total RK4 steps of the Riccati sweep, K · [`rk4_steps_per_interval`] (the bound on the
/// tape's size that validation applies).
pub fn rk4_time_steps(s: &Scenario) -> usize {
    rk4_steps_per_interval(s).saturating_mul(s.intervals)
}

/// Recorded Riccati sweep: the model, the input matrices at every node, and every stage.
#[derive(Debug, Clone)]
pub struct Tape {
    pub(crate) n: usize,
    pub(crate) m: usize,
    pub(crate) steps: usize,
    n_sub: usize,
    pub(crate) h: f64,
    scheme: Scheme,
    pub(crate) lam: Vec<f64>,
    pub(crate) q: f64,
    pub(crate) qf: f64,
    pub(crate) rinv: Vec<f64>,
    /// Each actuator's input columns ([`galerkin::Footprint`]).
    footprints: Vec<galerkin::Footprint>,
    /// B at node j (t = j·h/2), column i: `b[j·nm + i·n + a]`.
    pub(crate) b: Vec<f64>,
    /// dB/dξ_i at node j, same layout (filled only when derivatives are requested).
    pub(crate) db: Vec<f64>,
    /// Whether the last [`Tape::set_positions`] filled `db` (and so the sweep records Z).
    pub(crate) derivative: bool,
    /// RK4: S_j at t_j = j·h, j = 0..=M, row-major (the splitting's sweeps do not record
    /// theirs; [`Tape::s_at`] makes them on demand).
    pub(crate) sp: Vec<f64>,
    /// S_N(0), row-major (for the splitting, the extrapolated value).
    s0: Vec<f64>,
    /// Splitting: the S_j of the step-h sweep, row-major, made on the first [`Tape::s_at`]
    /// after a sweep.
    full: OnceLock<Vec<f64>>,
    /// RK4: Y = X B of the four stages of step j, `y[(4j + st)·nm]`.
    pub(crate) y: Vec<f64>,
    /// RK4: Z = X ∂B/∂ξ, same layout (with derivatives only).
    pub(crate) z: Vec<f64>,
    /// RK4 scratch: two stage inputs and one k row.
    xs: [Vec<f64>; 2],
    krow: Vec<f64>,
    /// Splitting: the sweep at h and the one at 2h, combined as (4 S_h − S_2h)/3.
    pub(crate) strang: Vec<Strang>,
}

impl Tape {
    /// Allocates a tape for the scenario, with [`Scheme::for_scenario`] and its
    /// [`steps_per_interval`].
    pub fn new(s: &Scenario) -> Tape {
        let scheme = Scheme::for_scenario(s);
        Tape::with_scheme(s, scheme, steps_per_interval(s, scheme))
    }

    /// Allocates an RK4 tape with a given number of steps per guidance interval (for
    /// convergence studies; [`Tape::new`] chooses the scheme and the step).
    pub fn with_steps_per_interval(s: &Scenario, n_sub: usize) -> Tape {
        Tape::with_scheme(s, Scheme::Rk4, n_sub)
    }

    /// Allocates a tape for `scheme` with `n_sub` steps per guidance interval (the splitting
    /// needs an even count, for its half-resolution sweep; an odd one is raised by one).
    pub fn with_scheme(s: &Scenario, scheme: Scheme, n_sub: usize) -> Tape {
        let n = s.modes;
        let m = s.m();
        let n_sub = match scheme {
            Scheme::Rk4 => n_sub.max(1),
            Scheme::Splitting => n_sub.max(2).next_multiple_of(2),
        };
        let steps = n_sub * s.intervals;
        let nodes = 2 * steps + 1;
        // RK4's adjoint reads S_j (whole rows: at N = 14 they vectorise better than triangle
        // rows); the splitting's does not (its S_j are made on demand).
        let per_step = if scheme == Scheme::Rk4 { n * n } else { 0 };
        let h = s.horizon / steps as f64;
        let lam = galerkin::eigenvalues(n, s.diffusivity);
        let rinv: Vec<f64> = s.actuators.iter().map(|a| 1.0 / a.control_weight).collect();
        let rk4_stages = if scheme == Scheme::Rk4 { 4 * steps } else { 0 };
        let strang = match scheme {
            Scheme::Rk4 => Vec::new(),
            Scheme::Splitting => vec![
                Strang::new(&lam, s.state_weight, steps, h, 2, m),
                Strang::new(&lam, s.state_weight, steps / 2, 2.0 * h, 4, m),
            ],
        };
        Tape {
            n,
            m,
            steps,
            n_sub,
            h,
            scheme,
            lam,
            q: s.state_weight,
            qf: s.terminal_weight,
            rinv,
            footprints: s
                .actuators
                .iter()
                .map(|a| galerkin::Footprint::new(a.gain, a.half_width, n))
                .collect(),
            b: vec![0.0; nodes * n * m],
            db: vec![0.0; nodes * n * m],
            derivative: false,
            sp: vec![0.0; (steps + 1) * per_step],
            s0: vec![0.0; n * n],
            full: OnceLock::new(),
            y: vec![0.0; rk4_stages * n * m],
            z: vec![0.0; rk4_stages * n * m],
            xs: [vec![0.0; n * n], vec![0.0; n * n]],
            krow: vec![0.0; n],
            strang,
        }
    }

    /// The time discretisation.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// Number of steps M.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// Steps per guidance interval (the motion must be sampled at the same nodes).
    pub fn steps_per_interval(&self) -> usize {
        self.n_sub
    }

    /// Step size h.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// S at t_j = j·h (row-major N×N). For the splitting, the sweep at step h (S_N(0) itself
    /// is [`Tape::s0`], the extrapolated value).
    pub fn s_at(&self, j: usize) -> &[f64] {
        let n = self.n;
        let (n2, np) = (n * n, packed::len(n));
        if self.scheme == Scheme::Rk4 {
            return &self.sp[j * n2..(j + 1) * n2];
        }
        // The optimiser's sweeps do not record S_j; the first call after a sweep runs the step-h
        // sweep again, on a copy, with its trajectory (the same arithmetic, so the same S_j).
        let full = self.full.get_or_init(|| {
            let mut sp = vec![0.0; (self.steps + 1) * np];
            let mut fine = self.strang[0].clone();
            fine.sweep(
                n,
                self.qf,
                &self.rinv,
                &self.b,
                &self.db,
                false,
                Some(&mut sp),
            )
            .expect("the sweep succeeded once");
            let mut f = vec![0.0; (self.steps + 1) * n2];
            for (dst, src) in f.chunks_exact_mut(n2).zip(sp.chunks_exact(np)) {
                packed::unpack(n, src, dst);
            }
            f
        });
        &full[j * n2..(j + 1) * n2]
    }

    /// S_N(0), row-major.
    pub fn s0(&self) -> &[f64] {
        &self.s0
    }

    /// B at node j (t = j·h/2), the m columns one after the other, at a node the scheme uses
    /// ([`Tape::uses_node`]; others are not filled).
    pub fn b_at(&self, node: usize) -> &[f64] {
        debug_assert!(self.uses_node(node), "node {node} is not filled");
        let nm = self.n * self.m;
        &self.b[node * nm..(node + 1) * nm]
    }

    /// Whether the sweep reads B at node j: RK4 at every node (step ends and midpoints), the
    /// splitting at the midpoints of its two sweeps' steps only (odd nodes, and nodes 4k + 2),
    /// 3 of every 4.
    pub fn uses_node(&self, node: usize) -> bool {
        node_used(self.scheme, node)
    }

    /// Fills B (and dB/dξ if `derivative`) at every node the scheme uses from the positions
    /// `xi_nodes[j·m + i]`.
    pub fn set_positions(&mut self, xi_nodes: &[f64], derivative: bool) {
        /// Columns made side by side ([`galerkin::Footprint::columns`]).
        const LANES: usize = 4;
        let (n, m) = (self.n, self.m);
        self.derivative = derivative;
        let scheme = self.scheme;
        let nodes = (0..2 * self.steps + 1).filter(|&j| node_used(scheme, j));
        let (b, db) = (&mut self.b[..], &mut self.db[..]);
        for (i, footprint) in self.footprints.iter().enumerate() {
            let mut batch = [0; LANES];
            let mut len = 0;
            for j in nodes.clone() {
                batch[len] = j;
                len += 1;
                if len == LANES {
                    let xi = batch.map(|j| xi_nodes[j * m + i]);
                    let at = batch.map(|j| (j * m + i) * n);
                    footprint.columns(xi, b, derivative.then_some(&mut *db), at);
                    len = 0;
                }
            }
            for &j in &batch[..len] {
                let o = (j * m + i) * n;
                let dcol = derivative.then(|| &mut db[o..o + n]);
                footprint.column(xi_nodes[j * m + i], &mut b[o..o + n], dcol);
            }
        }
    }

    /// Runs the backward sweep from S(t_f) = Q_f, using the input matrices set by
    /// [`Tape::set_positions`]. Fails with [`Error::NonFinite`] if S stops being finite.
    pub fn sweep(&mut self) -> Result<()> {
        self.full = OnceLock::new();
        match self.scheme {
            Scheme::Rk4 => {
                self.sweep_rk4()?;
                let n2 = self.n * self.n;
                self.s0.copy_from_slice(&self.sp[..n2]);
            }
            Scheme::Splitting => {
                let [fine, coarse] = &mut self.strang[..] else {
                    unreachable!("two splitting sweeps")
                };
                let (b, db) = (&self.b[..], &self.db[..]);
                let d = self.derivative;
                fine.sweep(self.n, self.qf, &self.rinv, b, db, d, None)?;
                coarse.sweep(self.n, self.qf, &self.rinv, b, db, d, None)?;
                let (f, c) = (fine.s_end(), coarse.s_end());
                let ex = &mut self.xs[0];
                for ((e, &f), &c) in ex.iter_mut().zip(f).zip(c) {
                    *e = (4.0 * f - c) / 3.0;
                }
                packed::unpack(self.n, ex, &mut self.s0);
            }
        }
        if self.s0.iter().any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                stage: "Riccati sweep",
                time: 0.0,
            });
        }
        Ok(())
    }

    fn sweep_rk4(&mut self) -> Result<()> {
        let (n, m, h) = (self.n, self.m, self.h);
        let (nm, np) = (n * m, n * n);
        let steps = self.steps;
        let derivative = self.derivative;
        {
            let last = &mut self.sp[steps * np..];
            last.fill(0.0);
            for a in 0..n {
                last[a * n + a] = self.qf;
            }
            // Y, Z of the first stage of the last step: S_M = q_f I.
            let node = 2 * steps;
            let o = 4 * (steps - 1) * nm;
            for idx in 0..nm {
                self.y[o + idx] = self.qf * self.b[node * nm + idx];
                self.z[o + idx] = if derivative {
                    self.qf * self.db[node * nm + idx]
                } else {
                    0.0
                };
            }
        }
        let [xa, xb] = &mut self.xs;
        let krow = &mut self.krow;
        let model = PackedModel {
            n,
            m,
            lam: &self.lam,
            q: self.q,
            rinv: &self.rinv,
        };
        for j in (0..steps).rev() {
            let (s_lo, s_hi) = self.sp.split_at_mut((j + 1) * np);
            let x1 = &s_hi[..np];
            let acc = &mut s_lo[j * np..];
            let (y_lo, y_hi) = self.y.split_at_mut(4 * j * nm);
            let (z_lo, z_hi) = self.z.split_at_mut(4 * j * nm);
            let (y1, rest) = y_hi.split_at_mut(nm);
            let (y2, rest) = rest.split_at_mut(nm);
            let (y3, rest) = rest.split_at_mut(nm);
            let y4 = &mut rest[..nm];
            let (_, rest) = z_hi.split_at_mut(nm);
            let (z2, rest) = rest.split_at_mut(nm);
            let (z3, rest) = rest.split_at_mut(nm);
            let z4 = &mut rest[..nm];
            let node_b = |node: usize| &self.b[node * nm..(node + 1) * nm];
            let node_db = |node: usize| {
                if derivative {
                    Some(&self.db[node * nm..(node + 1) * nm])
                } else {
                    None
                }
            };
            let (b_mid, b_start) = (node_b(2 * j + 1), node_b(2 * j));
            let (db_mid, db_start) = (node_db(2 * j + 1), node_db(2 * j));
            // Stage 1: S_j = X1 + h/6 k1, X2 = X1 + h/2 k1.
            model.stage(
                x1,
                y1,
                x1,
                acc,
                true,
                h / 6.0,
                Next::Stage(xa, 0.5 * h),
                b_mid,
                db_mid,
                y2,
                z2,
                krow,
            );
            model.stage(
                xa,
                y2,
                x1,
                acc,
                false,
                h / 3.0,
                Next::Stage(xb, 0.5 * h),
                b_mid,
                db_mid,
                y3,
                z3,
                krow,
            );
            model.stage(
                xb,
                y3,
                x1,
                acc,
                false,
                h / 3.0,
                Next::Stage(xa, h),
                b_start,
                db_start,
                y4,
                z4,
                krow,
            );
            // Stage 4 completes S_j and starts the next step's first stage (node 2j).
            let (y_next, z_next) = if j > 0 {
                let o = 4 * (j - 1) * nm;
                (&mut y_lo[o..o + nm], &mut z_lo[o..o + nm])
            } else {
                (&mut [][..], &mut [][..])
            };
            model.stage(
                xa,
                y4,
                x1,
                acc,
                false,
                h / 6.0,
                Next::Final,
                b_start,
                db_start,
                y_next,
                z_next,
                krow,
            );
            let trace: f64 = (0..n).map(|a| acc[a * n + a]).sum();
            if !trace.is_finite() {
                return Err(Error::NonFinite {
                    stage: "Riccati sweep",
                    time: j as f64 * h,
                });
            }
        }
        Ok(())
    }
}

/// [`Tape::uses_node`] for a scheme.
fn node_used(scheme: Scheme, node: usize) -> bool {
    scheme == Scheme::Rk4 || node % 2 == 1 || node % 4 == 2
}

/// What an RK4 stage pass writes besides its share of S_j.
enum Next<'a> {
    /// The next stage input X' = X1 + c·k.
    Stage(&'a mut [f64], f64),
    /// Nothing: this is stage 4, and S_j itself is the next step's first stage input.
    Final,
}

/// The RK4 right-hand side on packed matrices.
struct PackedModel<'a> {
    n: usize,
    m: usize,
    lam: &'a [f64],
    q: f64,
    rinv: &'a [f64],
}

impl PackedModel<'_> {
    /// One stage in one pass over the rows (whole rows: the X' row is done when its Y' entry
    /// is taken), for stage input X with Y = X B:
    ///
    /// ```text
    /// k_ac = (λ_a + λ_c) X_ac + q δ_ac − Σ_i Y_ai Y_ci / R_i
    /// acc  = X1 + w k   (first stage)   or   acc += w k
    /// X'   = X1 + c k   (Next::Stage)   or   X' = acc (Next::Final)
    /// Y'   = X' B',  Z' = X' ∂B'/∂ξ     (row by row; skipped if y_next is empty)
    /// ```
    #[allow(clippy::too_many_arguments)]
    fn stage(
        &self,
        x: &[f64],
        y: &[f64],
        x1: &[f64],
        acc: &mut [f64],
        first: bool,
        w: f64,
        mut next: Next,
        b_next: &[f64],
        db_next: Option<&[f64]>,
        y_next: &mut [f64],
        z_next: &mut [f64],
        krow: &mut [f64],
    ) {
        let (n, m) = (self.n, self.m);
        let accumulate = !y_next.is_empty();
        for a in 0..n {
            let o = a * n;
            let k = &mut krow[..n];
            let la = self.lam[a];
            for ((kc, &xc), &lc) in k.iter_mut().zip(&x[o..o + n]).zip(self.lam) {
                *kc = (la + lc) * xc;
            }
            for i in 0..m {
                let yi = &y[i * n..(i + 1) * n];
                let wa = yi[a] * self.rinv[i];
                for (kc, &yc) in k.iter_mut().zip(yi) {
                    *kc -= wa * yc;
                }
            }
            k[a] += self.q;
            let x1r = &x1[o..o + n];
            let accr = &mut acc[o..o + n];
            if first {
                for ((s, &x1c), &kc) in accr.iter_mut().zip(x1r).zip(k.iter()) {
                    *s = x1c + w * kc;
                }
            } else {
                for (s, &kc) in accr.iter_mut().zip(k.iter()) {
                    *s += w * kc;
                }
            }
            let row: &[f64] = match &mut next {
                Next::Stage(xn, c) => {
                    let xr = &mut xn[o..o + n];
                    for ((xo, &x1c), &kc) in xr.iter_mut().zip(x1r).zip(k.iter()) {
                        *xo = x1c + *c * kc;
                    }
                    xr
                }
                Next::Final => accr,
            };
            if accumulate {
                for i in 0..m {
                    y_next[i * n + a] = dot(row, &b_next[i * n..(i + 1) * n]);
                    if let Some(db) = db_next {
                        z_next[i * n + a] = dot(row, &db[i * n..(i + 1) * n]);
                    }
                }
            }
        }
    }
}

/// The pieces of the Riccati right-hand side that do not change along the sweep (full
/// row-major matrices; the closed-loop simulation uses it on the recorded S_j).
pub(crate) struct Model<'a> {
    pub n: usize,
    pub m: usize,
    pub lam: &'a [f64],
    pub q: f64,
    pub rinv: &'a [f64],
}

impl Model<'_> {
    /// Y = X B and F(X) = (λ_a + λ_b) X_ab + q δ_ab − Σ_i Y_ai Y_bi / R_i, for symmetric X.
    pub fn rhs(&self, x: &[f64], b: &[f64], y: &mut [f64], f: &mut [f64]) {
        let n = self.n;
        for i in 0..self.m {
            let bi = &b[i * n..(i + 1) * n];
            let yi = &mut y[i * n..(i + 1) * n];
            for a in 0..n {
                yi[a] = dot(&x[a * n..(a + 1) * n], bi);
            }
        }
        // Row by row, so that the inner loops vectorise: F_a· = (λ_a + λ_·) X_a· − Σ_i (Y_ai/R_i) Y_i·.
        for a in 0..n {
            let xa = &x[a * n..(a + 1) * n];
            let fa = &mut f[a * n..(a + 1) * n];
            let la = self.lam[a];
            for ((fc, &xc), &lc) in fa.iter_mut().zip(xa).zip(self.lam) {
                *fc = (la + lc) * xc;
            }
            for i in 0..self.m {
                let w = y[i * n + a] * self.rinv[i];
                for (fc, &yc) in fa.iter_mut().zip(&y[i * n..(i + 1) * n]) {
                    *fc -= w * yc;
                }
            }
            fa[a] += self.q;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // In the browser build the same tests run under wasm-bindgen-test (see lib.rs).
    use crate::scenario::{Actuator, Scenario};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A parked actuator (positions fixed), N = 1: the scalar Riccati equation
    /// −ṡ = 2λs + q − g s², g = B²/R, s(T) = q_f, has the closed form
    /// s(t) = s₊ + (s₋ − s₊)... written here through the roots r± of g s² − 2λ s − q = 0.
    fn scalar_closed_form(lam: f64, q: f64, g: f64, qf: f64, t: f64) -> f64 {
        // ds/dτ = q + 2λ s − g s², τ = T − t. Roots of −g s² + 2λ s + q: s1 > 0 > s2.
        let disc = (lam * lam + g * q).sqrt();
        let s1 = (lam + disc) / g;
        let s2 = (lam - disc) / g;
        // (s − s1)/(s − s2) = C e^{−g (s1 − s2) τ}
        let c = (qf - s1) / (qf - s2);
        let e = c * (-g * (s1 - s2) * t).exp();
        (s1 - e * s2) / (1.0 - e)
    }

    #[test]
    fn scalar_riccati_matches_its_closed_form() {
        let s = Scenario {
            modes: 1,
            diffusivity: 0.05,
            intervals: 60,
            state_weight: 2.0,
            terminal_weight: 0.3,
            actuators: vec![Actuator {
                start: 0.4,
                half_width: 0.1,
                control_weight: 0.2,
                gain: 1.5,
                ..Actuator::default()
            }],
            ..Scenario::default()
        };
        // RK4 along the sweep; both schemes at t = 0 (the splitting's S_j in between are its
        // second-order step-h sweep, S_N(0) the fourth-order extrapolation).
        let rk4 = Tape::with_steps_per_interval(&s, rk4_steps_per_interval(&s));
        for mut tape in [rk4, Tape::new(&s)] {
            let xi = vec![0.4; 2 * tape.steps() + 1];
            tape.set_positions(&xi, false);
            tape.sweep().unwrap();
            let b = tape.b_at(1)[0];
            let g = b * b / 0.2;
            let lam = tape.lam[0];
            let along = if tape.scheme() == Scheme::Rk4 {
                vec![0, tape.steps() / 2, tape.steps()]
            } else {
                vec![]
            };
            for j in along {
                let tau = s.horizon - j as f64 * tape.step_size();
                let exact = scalar_closed_form(lam, 2.0, g, 0.3, tau);
                let got = tape.s_at(j)[0];
                assert!(
                    (got - exact).abs() < 1e-10 * exact,
                    "j={j}: {got} vs {exact}"
                );
            }
            let exact = scalar_closed_form(lam, 2.0, g, 0.3, s.horizon);
            let got = tape.s0()[0];
            let scheme = tape.scheme();
            // the splitting's step is chosen for SPLITTING_TOLERANCE
            let tol = if scheme == Scheme::Rk4 {
                1e-10
            } else {
                SPLITTING_TOLERANCE
            };
            assert!(
                (got - exact).abs() < tol * exact,
                "{scheme:?} S(0): {got} vs {exact}"
            );
        }
    }

    #[test]
    fn without_actuation_each_mode_decays_freely() {
        // B = 0 (footprint outside the domain): S is diagonal with
        // S_nn(t) = q (1 − e^{2λτ})/(−2λ) + q_f e^{2λτ}, τ = T − t.
        let s = Scenario {
            modes: 6,
            diffusivity: 0.03,
            actuators: vec![Actuator {
                start: 1.5,
                ..Actuator::default()
            }],
            ..Scenario::default()
        };
        let mut tape = Tape::new(&s);
        tape.set_positions(&vec![1.5; 2 * tape.steps() + 1], false);
        tape.sweep().unwrap();
        let s0 = tape.s0();
        for n in 0..6 {
            let lam = tape.lam[n];
            let e = (2.0 * lam * s.horizon).exp();
            let exact = (1.0 - e) / (-2.0 * lam) + e;
            assert!((s0[n * 6 + n] - exact).abs() < 1e-11, "mode {}", n + 1);
            for c in 0..6 {
                if c != n {
                    assert_eq!(s0[n * 6 + c], 0.0);
                }
            }
        }
    }

    #[test]
    fn a_sweep_too_large_is_refused_naming_the_field_that_makes_it_stiff() {
        for (text, want) in [
            (
                r#"{"modes": 64, "intervals": 1000, "diffusivity": 1}"#,
                "diffusivity: the Riccati sweep would need",
            ),
            (
                r#"{"actuators": [{"control_weight": 1e-6}]}"#,
                "actuators[0].control_weight: the Riccati sweep would need",
            ),
        ] {
            // The format accepts it; validation for solving does not.
            let s = Scenario::from_json(text).unwrap();
            let e = crate::validate(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text}: {e}");
            assert!(crate::objective::Objective::new(&s, crate::Criterion::WorstCase).is_err());
        }
    }

    /// The splitting's step is a property of the model: the same wherever the actuators start
    /// and whatever moving them costs (it is the estimate at the evenly spread starts). Swept
    /// at each start instead, the paper example's estimate is 16 for ξ0 in 0.3–0.6 but 8 at
    /// 0.5 and outside that band, so a drag's cost jumped by its time error where it changed.
    #[test]
    fn the_splitting_step_does_not_depend_on_the_starts_or_the_mobility_cost() {
        let at = |starts: &[f64], weight: f64| {
            let mut s = Scenario::default();
            let one = s.actuators[0].clone();
            s.actuators = starts
                .iter()
                .map(|&start| Actuator {
                    start,
                    guidance_weight: weight,
                    position_weight: weight,
                    ..one.clone()
                })
                .collect();
            assert_eq!(Scheme::for_scenario(&s), Scheme::Splitting);
            steps_per_interval(&s, Scheme::Splitting)
        };
        let one = at(&[0.5], 1.0);
        assert_eq!(one, 8, "the paper example's step");
        for xi in [0.05, 0.3, 0.45, 0.51, 0.6, 0.95] {
            for weight in [0.0, 1.0, 10.0] {
                assert_eq!(at(&[xi], weight), one, "ξ0 = {xi}, weights {weight}");
            }
        }
        let two = at(&[1.0 / 3.0, 2.0 / 3.0], 1.0);
        for starts in [[0.1, 0.2], [0.3, 0.7], [0.8, 0.5]] {
            assert_eq!(at(&starts, 0.1), two, "starts {starts:?}");
        }
        let mut s = Scenario::default();
        s.actuators[0].start = 0.3;
        assert_eq!(
            estimate_scenario(&s),
            estimate_scenario(&Scenario::default())
        );
    }

    #[test]
    fn paper_example_time_step_is_set_by_accuracy_not_stability() {
        let s = Scenario::default();
        assert_eq!(rk4_steps_per_interval(&s), MIN_STEPS_PER_INTERVAL);
    }

    /// What the step bound h·ρ ≤ [`MAX_STIFF_STEP`] is for: on a scenario whose step is set by
    /// stability (a = 1, N = 32: the fastest mode of S decays at 2a(Nπ)²), RK4 at the chosen
    /// step is stable and accurate (S_N(0) within 1e-6 of RK4 at 4× the steps, relative to
    /// ‖S_N(0)‖), while a step past RK4's stability limit on the negative real axis (h·2a(Nπ)²
    /// = 3.2 > 2.785, amplification |R(−3.2)| = 1.83 a step) blows the sweep up.
    #[test]
    fn the_stiff_step_bound_keeps_rk4_stable_and_accurate() {
        let stiff = Scenario {
            diffusivity: 1.0,
            modes: 32,
            ..Scenario::default()
        };
        let n_ok = rk4_steps_per_interval(&stiff);
        assert!(
            n_ok > MIN_STEPS_PER_INTERVAL,
            "the step is set by stability"
        );
        let sweep = |n_sub: usize| -> Result<Vec<f64>> {
            let mut tape = Tape::with_scheme(&stiff, Scheme::Rk4, n_sub);
            let motion = crate::motion::Motion::with_steps_per_interval(&stiff, n_sub);
            let p = vec![0.0; stiff.intervals];
            let mut bounds = vec![0.0; stiff.intervals + 1];
            let mut nodes = vec![0.0; motion.node_count()];
            motion.boundaries(&p, &mut bounds);
            motion.nodes(&p, &bounds, &mut nodes);
            tape.set_positions(&nodes, false);
            tape.sweep()?;
            Ok(tape.s0().to_vec())
        };
        let (d, q) = stiffness(&stiff);
        let interval = stiff.horizon / stiff.intervals as f64;
        println!(
            "{n_ok} steps per interval: h·2a(Nπ)² = {:.3}, h·ρ = {:.3}",
            interval / n_ok as f64 * d,
            interval / n_ok as f64 * (d + q)
        );
        let at = sweep(n_ok).unwrap();
        let fine = sweep(4 * n_ok).unwrap();
        let scale = fine.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = at
            .iter()
            .zip(&fine)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(
            err <= 1e-6 * scale,
            "S_N(0) {err:e} from 4× the steps (scale {scale})"
        );
        let n_bad = (interval * d / 3.2).floor() as usize;
        assert!(n_bad < n_ok && n_bad >= MIN_STEPS_PER_INTERVAL);
        match sweep(n_bad) {
            Err(Error::NonFinite { .. }) => {}
            Ok(s0) => {
                let err = s0
                    .iter()
                    .zip(&fine)
                    .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
                panic!("{n_bad} steps per interval gave S_N(0) {err:e} from the reference");
            }
            Err(e) => panic!("{e}"),
        }
    }

    /// Where the stiffness of the N = 64, K = 200 benchmark comes from (docs in
    /// [`crate::splitting`]): the diffusion's 2a(Nπ)² against the quadratic term's bound
    /// 2‖S‖‖G‖ of [`stiffness`] and its actual largest value along an RK4 sweep with
    /// the actuator moved by zero guidance (‖·‖ spectral norms, S and G both ⪰ 0).
    #[test]
    #[cfg(not(target_arch = "wasm32"))]
    fn stiffness_comes_from_the_quadratic_term_at_64_modes() {
        use crate::spectrum::Spectrum;
        let s = Scenario {
            modes: 64,
            intervals: 200,
            ..Scenario::default()
        };
        let (diffusion, bound) = stiffness(&s);
        let mut tape = Tape::with_scheme(&s, Scheme::Rk4, rk4_steps_per_interval(&s));
        let motion = crate::motion::Motion::with_steps_per_interval(&s, tape.steps_per_interval());
        let p = vec![0.0; s.intervals];
        let mut bounds = vec![0.0; s.intervals + 1];
        let mut nodes = vec![0.0; motion.node_count()];
        motion.boundaries(&p, &mut bounds);
        motion.nodes(&p, &bounds, &mut nodes);
        tape.set_positions(&nodes, false);
        tape.sweep().unwrap();
        let n = s.modes;
        let (mut s_max, mut g_max, mut sg_max) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..=tape.steps() {
            let sn = Spectrum::new(tape.s_at(j), n).unwrap().max();
            let b = tape.b_at(2 * j);
            let gn = dot(b, b) * tape.rinv[0];
            s_max = s_max.max(sn);
            g_max = g_max.max(gn);
            sg_max = sg_max.max(2.0 * sn * gn);
        }
        println!(
            "N = {n}: diffusion 2a(Nπ)² = {diffusion:.3e}; quadratic bound 2‖S‖‖G‖ = {bound:.3e}; \
             actual max ‖S‖ = {s_max:.4}, max ‖G‖ = {g_max:.3e}, max 2‖S(t)‖‖G(t)‖ = {sg_max:.3e}; \
             RK4 steps per interval {}",
            rk4_steps_per_interval(&s)
        );
        assert!(sg_max <= bound && sg_max > diffusion);
    }
}
