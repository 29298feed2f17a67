//! Which PDE cost a problem asks for: the worst case over initial conditions of norm a_IC
//! (problem AP) or a known initial condition (problem P1).

/// Which PDE cost the objective uses.
#[derive(Debug, Clone, PartialEq)]
pub enum Criterion {
    /// The worst case over initial conditions of norm a_IC: a_IC² λ_max(S_N(0)).
    WorstCase,
    /// A known initial condition with these N mode coefficients: Z0ᵀ S_N(0) Z0.
    Known(Vec<f64>),
}
