//! 1D advection (`../shared/design/advection-2d.md`): the adjoint gradient against central
//! differences of the same discrete objective on random scenarios, the dense reference
//! against the paper's diagonal sweep at v = 0, and the mirror symmetry (v, ξ0, p) ↔
//! (−v, 1 − ξ0, −p).

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::sweep::dense::Path;
use diffusion_guidance::{Actuator, Criterion, Objective, Scenario};

#[path = "common/fd.rs"]
mod fd;
use fd::{fd_mismatch, test_guidance};

/// A small deterministic generator (the tests do not depend on a random-number crate).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn random_scenario(rng: &mut Lcg) -> Scenario {
    let m = 1 + (rng.next() * 2.0) as usize;
    let actuators = (0..m)
        .map(|_| Actuator {
            start: rng.range(0.05, 0.95),
            gain: rng.range(0.5, 2.0),
            control_weight: rng.range(0.1, 1.0),
            drift: if rng.next() < 0.5 {
                0.0
            } else {
                rng.range(-1.0, 1.0)
            },
            steering: rng.range(0.5, 1.5),
            guidance_weight: rng.range(0.05, 0.5),
            position_weight: rng.range(0.0, 1.0),
            terminal_position_weight: rng.range(0.0, 1.0),
            target: rng.range(0.0, 1.0),
            half_width: rng.range(0.03, 0.2),
        })
        .collect();
    Scenario {
        modes: 3 + (rng.next() * 5.0) as usize,
        diffusivity: rng.range(0.01, 0.05),
        advection: rng.range(-1.0, 1.0),
        horizon: rng.range(0.5, 1.2),
        intervals: 2 + (rng.next() * 5.0) as usize,
        state_weight: rng.range(0.5, 2.0),
        terminal_weight: rng.range(0.0, 2.0),
        ic_norm_squared: rng.range(0.5, 5.0),
        actuators,
        ..Scenario::default()
    }
}

#[test]
fn advection_gradient_matches_central_differences_on_random_scenarios() {
    let mut rng = Lcg(0xad_0001);
    let mut checked_ap = 0;
    for case in 0..10 {
        let s = random_scenario(&mut rng);
        assert!(s.is_extended());
        let p = test_guidance(s.intervals * s.m(), case);
        let z0: Vec<f64> = (0..s.modes)
            .map(|i| (i as f64 + 0.3 * case as f64).cos())
            .collect();
        let mut p1 = Objective::new(&s, Criterion::Known(z0)).unwrap();
        // 1D with flow: RK4 in the eigenbasis where it is real and well conditioned, else
        // dense, or the splitting (on the dense kernel) where it needs fewer steps.
        use diffusion_guidance::sweep::plan::TimeScheme;
        let (want, splitting) = match TimeScheme::for_scenario(&s).0 {
            TimeScheme::Dense(path) => (path, false),
            _ => (Path::Dense, true),
        };
        let tape = p1.sweep();
        assert_eq!(
            tape.scheme(),
            if splitting {
                TimeScheme::DenseSplitting
            } else {
                TimeScheme::Dense(want)
            }
        );
        if diffusion_guidance::model::eigenbasis::Basis::for_scenario(&s).is_none() {
            assert_eq!(want, Path::Dense);
        }
        let (err, gmax) = fd_mismatch(&mut p1, &p);
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {case} P1: {err:e} vs {gmax:e}"
        );

        let mut ap = Objective::new(&s, Criterion::WorstCase).unwrap();
        let ev = ap.evaluate(&p).unwrap();
        if ev.eigen_gap > 1e-3 * ev.lambda_max {
            let (err, gmax) = fd_mismatch(&mut ap, &p);
            assert!(
                err <= 1e-6 * gmax.max(1e-3),
                "case {case} AP: {err:e} vs {gmax:e}"
            );
            checked_ap += 1;
        }
        ap.smoothing = 0.05 * ev.lambda_max;
        let (err, gmax) = fd_mismatch(&mut ap, &p);
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {case} smoothed AP: {err:e} vs {gmax:e}"
        );
    }
    assert!(
        checked_ap >= 5,
        "only {checked_ap} cases had a simple top eigenvalue"
    );
}

#[test]
fn the_gradient_with_respect_to_the_start_matches_central_differences() {
    let mut rng = Lcg(0xad_0002);
    let mut s = random_scenario(&mut rng);
    s.advection = 0.6;
    let p = test_guidance(s.intervals * s.m(), 3);
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    obj.smoothing = 0.01;
    let mut g = vec![0.0; p.len()];
    obj.evaluate_with_gradient(&p, &mut g).unwrap();
    let g0 = obj.gradient_start().to_vec();
    for (i, &gi) in g0.iter().enumerate() {
        let e = 1e-6;
        let mut f = [0.0; 2];
        for (r, sign) in [1.0, -1.0].into_iter().enumerate() {
            let mut t = s.clone();
            t.actuators[i].start += sign * e;
            obj.set_starts(&t);
            f[r] = obj.evaluate(&p).unwrap().objective;
        }
        obj.set_starts(&s);
        let fd = (f[0] - f[1]) / (2.0 * e);
        assert!(
            (gi - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
            "actuator {i}: {gi} vs {fd}"
        );
    }
}

#[test]
fn the_dense_reference_at_zero_advection_is_the_papers_sweep() {
    let mut rng = Lcg(0xad_0003);
    for case in 0..4 {
        let mut s = random_scenario(&mut rng);
        s.advection = 0.0;
        let n_sub = 6;
        let p = test_guidance(s.intervals * s.m(), case);
        let mut paper =
            Objective::with_steps_per_interval(&s, Criterion::WorstCase, n_sub).unwrap();
        let mut dense = Objective::with_path(&s, Criterion::WorstCase, Path::Dense, n_sub).unwrap();
        let (mut g1, mut g2) = (vec![0.0; p.len()], vec![0.0; p.len()]);
        let a = paper.evaluate_with_gradient(&p, &mut g1).unwrap();
        let b = dense.evaluate_with_gradient(&p, &mut g2).unwrap();
        assert!(
            (a.total - b.total).abs() <= 1e-12 * a.total,
            "{} vs {}",
            a.total,
            b.total
        );
        let gmax = g1.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in g1.iter().zip(&g2) {
            assert!((x - y).abs() <= 1e-11 * gmax.max(1e-3), "{x} vs {y}");
        }
    }
}

/// x ↦ 1 − x maps φ_j to (−1)^(j+1) φ_j and the flow v to −v: the worst-case cost of
/// (v, ξ0, p, ξ_f) equals that of (−v, 1 − ξ0, −p, 1 − ξ_f) when the position cost is off
/// (q ξ² is not mirror-symmetric).
#[test]
fn worst_case_cost_is_symmetric_under_the_mirror_with_the_flow_reversed() {
    let mut rng = Lcg(0xad_0004);
    for case in 0..4 {
        let mut s = random_scenario(&mut rng);
        for a in &mut s.actuators {
            a.position_weight = 0.0;
            a.drift = 0.0;
        }
        let p = test_guidance(s.intervals * s.m(), case);
        let mut mirror = s.clone();
        mirror.advection = -s.advection;
        for a in &mut mirror.actuators {
            a.start = 1.0 - a.start;
            a.target = 1.0 - a.target;
        }
        let pm: Vec<f64> = p.iter().map(|x| -x).collect();
        let a = Objective::new(&s, Criterion::WorstCase)
            .unwrap()
            .evaluate(&p)
            .unwrap();
        let b = Objective::new(&mirror, Criterion::WorstCase)
            .unwrap()
            .evaluate(&pm)
            .unwrap();
        assert!(
            (a.total - b.total).abs() <= 1e-10 * a.total,
            "case {case}: {} vs {}",
            a.total,
            b.total
        );
        assert!((a.lambda_max - b.lambda_max).abs() <= 1e-10 * a.lambda_max);
    }
}

#[test]
fn advection_changes_the_cost_and_its_sign_matters_off_centre() {
    // Not a symmetry: an actuator left of centre against a flow to the right and to the left.
    let base = Scenario {
        modes: 6,
        intervals: 4,
        actuators: vec![Actuator {
            start: 0.3,
            half_width: 0.05,
            ..Actuator::default()
        }],
        ..Scenario::default()
    };
    let cost = |v: f64| {
        let s = Scenario {
            advection: v,
            ..base.clone()
        };
        Objective::new(&s, Criterion::WorstCase)
            .unwrap()
            .evaluate(&[0.0; 4])
            .unwrap()
            .total
    };
    let (c0, cp, cm) = (cost(0.0), cost(0.5), cost(-0.5));
    assert!((cp - c0).abs() > 1e-4 * c0 && (cm - c0).abs() > 1e-4 * c0);
    assert!((cp - cm).abs() > 1e-4 * c0, "{cp} vs {cm}");
}
