//! The one interface the objective, the closed loop, the error estimate and the plan use for
//! a Riccati sweep, whichever model is behind it. The paper's diagonal model keeps its fused
//! packed kernels ([`Tape`]); a flow or the square has the dense sweep ([`DenseTape`]).

use crate::error::Result;
use crate::format::scenario::Scenario;
use crate::model::galerkin;
use crate::sweep::dense::{DenseTape, Path};
use crate::sweep::paper::adjoint::AdjointWork;
use crate::sweep::paper::{Model, Scheme, Tape};

/// How a sweep integrates the Riccati equation in time: the model's kernels and the time
/// scheme. [`TimeScheme::for_scenario`](crate::sweep::plan) chooses one, with its steps per
/// guidance interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeScheme {
    /// The paper's model (1D, no flow): [`crate::sweep::paper`] with this scheme.
    Paper(Scheme),
    /// 2D or flow: RK4 on this kernel of [`crate::sweep::dense`].
    Dense(Path),
    /// 2D or flow: the Strang splitting of [`crate::sweep::dense::splitting`].
    DenseSplitting,
}

impl TimeScheme {
    /// The scheme in words, as a result's provenance names it: `splitting` or `rk4` (the
    /// paper's model), `dense splitting`, `dense rk4 (kronecker kernel)`.
    pub fn label(&self) -> String {
        match self {
            TimeScheme::Paper(Scheme::Splitting) => "splitting".into(),
            TimeScheme::Paper(Scheme::Rk4) => "rk4".into(),
            TimeScheme::Dense(path) => {
                format!("dense rk4 ({} kernel)", format!("{path:?}").to_lowercase())
            }
            TimeScheme::DenseSplitting => "dense splitting".into(),
        }
    }
}

/// A recorded Riccati sweep of either model:
///
/// ```text
/// −dS/dt = A_Nᵀ S + S A_N + Q_N − S B_N(ξ(t)) R⁻¹ B_N(ξ(t))ᵀ S,   S(t_f) = Q_fN
/// ```
///
/// on M = K·n_sub steps h = t_f/M, B_N evaluated at the nodes t = j·h/2. Positions and their
/// gradients are per node, actuator and axis: `[j·m·d + i·d + c]`.
// One sweep per objective, built once and never moved in a loop: boxing a variant would only
// add an indirection.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum Sweep {
    /// The paper's model, with the work space of its reverse sweep.
    Paper {
        /// The tape of [`crate::sweep::paper`].
        tape: Tape,
        /// Buffers of its reverse sweep.
        work: AdjointWork,
    },
    /// A flow or the square.
    Dense(DenseTape),
}

/// The generator A_N of the Galerkin model, for products A_N z.
#[derive(Debug, Clone)]
pub enum Generator {
    /// A_N diagonal: its entries.
    Diagonal(Vec<f64>),
    /// A_N row-major, N×N.
    Dense(Vec<f64>),
}

impl Generator {
    /// Row r of A_N z.
    #[inline]
    pub fn row_times(&self, r: usize, z: &[f64]) -> f64 {
        match self {
            Generator::Diagonal(lam) => lam[r] * z[r],
            Generator::Dense(a) => {
                let n = z.len();
                crate::linalg::vector::dot(&a[r * n..(r + 1) * n], z)
            }
        }
    }
}

impl Sweep {
    /// A sweep of `s` on `scheme` with `n_sub` steps per guidance interval (the splittings
    /// round an odd count up). The scheme must be one of the scenario's model:
    /// [`TimeScheme::Paper`] for 1D without flow, the others for a flow or the square.
    pub fn new(s: &Scenario, scheme: TimeScheme, n_sub: usize) -> Sweep {
        match scheme {
            TimeScheme::Paper(scheme) => Sweep::Paper {
                tape: Tape::with_scheme(s, scheme, n_sub),
                work: AdjointWork::new(s.modes, s.m()),
            },
            TimeScheme::Dense(path) => Sweep::Dense(DenseTape::new(s, path, n_sub)),
            TimeScheme::DenseSplitting => Sweep::Dense(DenseTape::splitting(s, n_sub)),
        }
    }

    /// Fills B_N (and its derivatives if `derivative`) at every node from the positions.
    pub fn set_positions(&mut self, nodes: &[f64], derivative: bool) {
        match self {
            Sweep::Paper { tape, .. } => tape.set_positions(nodes, derivative),
            Sweep::Dense(t) => t.set_positions(nodes, derivative),
        }
    }

    /// The backward sweep from S(t_f) = Q_fN to S_N(0).
    pub fn sweep(&mut self) -> Result<()> {
        match self {
            Sweep::Paper { tape, .. } => tape.sweep(),
            Sweep::Dense(t) => t.sweep(),
        }
    }

    /// The reverse (adjoint) sweep: from `l0` = ∂φ/∂S_N(0) (symmetric, row-major) writes
    /// ∂φ/∂ξ at every node into `g_nodes`. Needs a sweep after
    /// [`Sweep::set_positions`] with derivatives.
    pub fn reverse(&mut self, l0: &[f64], g_nodes: &mut [f64]) {
        match self {
            Sweep::Paper { tape, work } => tape.reverse(l0, work, g_nodes),
            Sweep::Dense(t) => t.reverse(l0, g_nodes),
        }
    }

    /// S_N(0) of the last sweep (row-major N×N).
    pub fn s0(&self) -> &[f64] {
        match self {
            Sweep::Paper { tape, .. } => tape.s0(),
            Sweep::Dense(t) => t.s0(),
        }
    }

    /// S at t_j = j·h (row-major N×N).
    pub fn s_at(&self, j: usize) -> &[f64] {
        match self {
            Sweep::Paper { tape, .. } => tape.s_at(j),
            Sweep::Dense(t) => t.s_at(j),
        }
    }

    /// B_N at node j (t = j·h/2), the m columns one after the other.
    pub fn b_at(&self, node: usize) -> &[f64] {
        match self {
            Sweep::Paper { tape, .. } => tape.b_at(node),
            Sweep::Dense(t) => t.b_at(node),
        }
    }

    /// The number of steps M.
    pub fn steps(&self) -> usize {
        match self {
            Sweep::Paper { tape, .. } => tape.steps(),
            Sweep::Dense(t) => t.steps(),
        }
    }

    /// Steps per guidance interval (the motion is sampled at the same nodes).
    pub fn steps_per_interval(&self) -> usize {
        match self {
            Sweep::Paper { tape, .. } => tape.steps_per_interval(),
            Sweep::Dense(t) => t.steps_per_interval(),
        }
    }

    /// The step h.
    pub fn step_size(&self) -> f64 {
        match self {
            Sweep::Paper { tape, .. } => tape.step_size(),
            Sweep::Dense(t) => t.step_size(),
        }
    }

    /// The time scheme this sweep runs.
    pub fn scheme(&self) -> TimeScheme {
        match self {
            Sweep::Paper { tape, .. } => TimeScheme::Paper(tape.scheme()),
            Sweep::Dense(t) if t.is_splitting() => TimeScheme::DenseSplitting,
            Sweep::Dense(t) => TimeScheme::Dense(t.path()),
        }
    }

    /// The right-hand side F(X) = A_NᵀX + X A_N + Q − X B R⁻¹ Bᵀ X for symmetric X (row-major)
    /// and the m columns `b` (so that dS/dt = −F(S)); `y` is scratch of N·m values.
    pub fn riccati_rhs(&self, x: &[f64], b: &[f64], y: &mut [f64], out: &mut [f64]) {
        match self {
            Sweep::Paper { tape, .. } => Model {
                n: tape.n,
                m: tape.m,
                lam: &tape.lam,
                q: tape.q,
                rinv: &tape.rinv,
            }
            .rhs(x, b, y, out),
            Sweep::Dense(t) => t.riccati_rhs(x, b, out),
        }
    }

    /// The generator A_N of `s`'s model (diagonal for the paper's).
    pub fn generator(&self, s: &Scenario) -> Generator {
        match self {
            Sweep::Paper { tape, .. } => Generator::Diagonal(tape.lam.clone()),
            Sweep::Dense(_) => Generator::Dense(galerkin::system_matrix(s)),
        }
    }

    /// The paper's tape, for the analyses that read its internals (the paper's own method).
    pub fn paper_tape(&self) -> Option<&Tape> {
        match self {
            Sweep::Paper { tape, .. } => Some(tape),
            Sweep::Dense(_) => None,
        }
    }
}
