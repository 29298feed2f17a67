//! The paper's example (Section IV-A) at a given start and a_IC², for the tests.

use diffusion_guidance::{Actuator, Scenario};

/// The paper example with ξ0 = `xi0` and a_IC² = `aic2`.
pub fn paper(xi0: f64, aic2: f64) -> Scenario {
    Scenario {
        ic_norm_squared: aic2,
        actuators: vec![Actuator {
            start: xi0,
            ..Actuator::default()
        }],
        ..Scenario::default()
    }
}
