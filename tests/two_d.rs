//! The square [0, 1]² (`../shared/design/advection-2d.md`): the adjoint gradient against central
//! differences of the same discrete objective on random 2D scenarios with and without flow,
//! the fast kernels against the dense reference, the free decay of every mode, and the
//! symmetries of the square (the mirror x ↦ 1 − x with v_x ↦ −v_x, and the swap x ↔ y with
//! v_x ↔ v_y).

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::model::eigenbasis::Basis;
use diffusion_guidance::sweep::dense::Path;
use diffusion_guidance::sweep::plan::TimeScheme;
use diffusion_guidance::{Criterion, Objective, Scenario};
use serde_json::json;

#[path = "common/fd.rs"]
mod fd;
use fd::{fd_mismatch, test_guidance};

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

/// A random 2D scenario (as JSON, through the parser), with flow unless `still`.
fn random_scenario(rng: &mut Lcg, still: bool) -> Scenario {
    let m = 1 + (rng.next() * 2.0) as usize;
    let acts: Vec<_> = (0..m)
        .map(|_| {
            json!({
                "start": [rng.range(0.1, 0.9), rng.range(0.1, 0.9)],
                "target": [rng.range(0.0, 1.0), rng.range(0.0, 1.0)],
                "gain": rng.range(0.5, 2.0),
                "control_weight": rng.range(0.2, 1.0),
                "drift": if rng.next() < 0.5 { 0.0 } else { rng.range(-1.0, 1.0) },
                "steering": rng.range(0.5, 1.5),
                "guidance_weight": rng.range(0.05, 0.5),
                "position_weight": rng.range(0.0, 1.0),
                "terminal_position_weight": rng.range(0.0, 1.0),
                "half_width": rng.range(0.08, 0.25),
            })
        })
        .collect();
    let v = if still {
        json!([0, 0])
    } else {
        json!([rng.range(-1.0, 1.0), rng.range(-1.0, 1.0)])
    };
    let text = json!({
        "dimension": 2,
        "modes": 2 + (rng.next() * 3.0) as usize,
        "diffusivity": rng.range(0.01, 0.05),
        "advection": v,
        "horizon": rng.range(0.5, 1.0),
        "intervals": 2 + (rng.next() * 3.0) as usize,
        "state_weight": rng.range(0.5, 2.0),
        "terminal_weight": rng.range(0.0, 2.0),
        "ic_norm_squared": rng.range(0.5, 5.0),
        "actuators": acts,
    });
    diffusion_guidance::validate(&text.to_string()).unwrap()
}

#[test]
fn two_d_gradient_matches_central_differences_with_and_without_flow() {
    let mut rng = Lcg(0x2d_0001);
    let mut checked_ap = 0;
    for case in 0..8 {
        let still = case % 3 == 0;
        let s = random_scenario(&mut rng, still);
        // RK4 on the diagonal, eigenbasis or Kronecker kernel, or the splitting (on the
        // sine-basis kernel) where it needs fewer steps (objective::TimeScheme).
        let sine = if still {
            Path::Diagonal
        } else {
            Path::Kronecker
        };
        let (want, splitting) = match TimeScheme::for_scenario(&s).0 {
            TimeScheme::Dense(path) => (path, false),
            _ => (sine, true),
        };
        if !splitting {
            let fast = if !still && Basis::for_scenario(&s).is_some() {
                Path::Eigenbasis
            } else {
                sine
            };
            assert_eq!(want, fast);
        }
        let p = test_guidance(s.intervals * s.width(), case);
        let n = s.n_modes();
        let z0: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.7 + case as f64).sin())
            .collect();
        let mut p1 = Objective::new(&s, Criterion::Known(z0)).unwrap();
        let tape = p1.sweep();
        assert_eq!(
            tape.scheme(),
            if splitting {
                TimeScheme::DenseSplitting
            } else {
                TimeScheme::Dense(want)
            }
        );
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
        checked_ap >= 3,
        "only {checked_ap} cases had a simple top eigenvalue"
    );
}

#[test]
fn the_fast_kernels_agree_with_the_dense_reference_to_1e_10() {
    let mut rng = Lcg(0x2d_0002);
    for case in 0..6 {
        let s = random_scenario(&mut rng, case % 2 == 0);
        let n_sub = 7;
        let p = test_guidance(s.intervals * s.width(), case);
        let fast_path = diffusion_guidance::sweep::plan::dense_path(&s);
        let mut fast = Objective::with_path(&s, Criterion::WorstCase, fast_path, n_sub).unwrap();
        let mut dense = Objective::with_path(&s, Criterion::WorstCase, Path::Dense, n_sub).unwrap();
        fast.smoothing = 0.01;
        dense.smoothing = 0.01;
        let (mut g1, mut g2) = (vec![0.0; p.len()], vec![0.0; p.len()]);
        let a = fast.evaluate_with_gradient(&p, &mut g1).unwrap();
        let b = dense.evaluate_with_gradient(&p, &mut g2).unwrap();
        let (sa, sb) = (fast.s0(), dense.s0());
        let smax = sb.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in sa.iter().zip(sb) {
            assert!(
                (x - y).abs() <= 1e-10 * smax,
                "case {case} ({fast_path:?}): S0 {x} vs {y}"
            );
        }
        assert!((a.objective - b.objective).abs() <= 1e-10 * b.objective.abs());
        let gmax = g2.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in g1.iter().zip(&g2) {
            assert!(
                (x - y).abs() <= 1e-10 * gmax,
                "case {case}: gradient {x} vs {y}"
            );
        }
    }
}

/// A random mild flow (1D or 2D) whose A_N has a real, well-conditioned eigenbasis.
fn mild_flow(rng: &mut Lcg, dimension: usize) -> Scenario {
    let m = 1 + (rng.next() * 2.0) as usize;
    let start = |rng: &mut Lcg| {
        if dimension == 1 {
            json!(rng.range(0.1, 0.9))
        } else {
            json!([rng.range(0.1, 0.9), rng.range(0.1, 0.9)])
        }
    };
    let acts: Vec<_> = (0..m)
        .map(|_| {
            json!({
                "start": start(rng),
                "gain": rng.range(0.5, 2.0),
                "control_weight": rng.range(0.2, 1.0),
                "guidance_weight": rng.range(0.05, 0.5),
                "half_width": rng.range(0.08, 0.25),
            })
        })
        .collect();
    let (modes, v) = if dimension == 1 {
        (4 + (rng.next() * 8.0) as usize, json!(rng.range(-0.5, 0.5)))
    } else {
        (
            2 + (rng.next() * 4.0) as usize,
            json!([rng.range(-0.4, 0.4), rng.range(-0.4, 0.4)]),
        )
    };
    let text = json!({
        "dimension": dimension,
        "modes": modes,
        "diffusivity": rng.range(0.08, 0.15),
        "advection": v,
        "horizon": rng.range(0.5, 1.0),
        "intervals": 2 + (rng.next() * 3.0) as usize,
        "terminal_weight": rng.range(0.0, 2.0),
        "actuators": acts,
    });
    diffusion_guidance::validate(&text.to_string()).unwrap()
}

#[test]
fn the_eigenbasis_path_agrees_with_the_dense_reference_and_with_central_differences() {
    let mut rng = Lcg(0x2d_0003);
    for case in 0..8 {
        let s = mild_flow(&mut rng, 1 + case % 2);
        assert_eq!(
            diffusion_guidance::sweep::plan::dense_path(&s),
            Path::Eigenbasis,
            "case {case}"
        );
        let n_sub = diffusion_guidance::sweep::plan::rk4_steps_per_interval(&s);
        let p = test_guidance(s.intervals * s.width(), case as u64);
        let mut fast =
            Objective::with_path(&s, Criterion::WorstCase, Path::Eigenbasis, n_sub).unwrap();
        let mut dense = Objective::with_path(&s, Criterion::WorstCase, Path::Dense, n_sub).unwrap();
        fast.smoothing = 0.01;
        dense.smoothing = 0.01;
        let (mut g1, mut g2) = (vec![0.0; p.len()], vec![0.0; p.len()]);
        let a = fast.evaluate_with_gradient(&p, &mut g1).unwrap();
        let b = dense.evaluate_with_gradient(&p, &mut g2).unwrap();
        let (sa, sb) = (fast.s0(), dense.s0());
        let smax = sb.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in sa.iter().zip(sb) {
            assert!((x - y).abs() <= 1e-10 * smax, "case {case}: S0 {x} vs {y}");
        }
        assert!((a.objective - b.objective).abs() <= 1e-10 * b.objective.abs());
        let gmax = g2.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (x, y) in g1.iter().zip(&g2) {
            assert!(
                (x - y).abs() <= 1e-10 * gmax,
                "case {case}: gradient {x} vs {y}"
            );
        }
        // P1 on the eigenbasis path against central differences of itself.
        let z0: Vec<f64> = (0..s.n_modes())
            .map(|i| (i as f64 * 0.9 + case as f64).cos())
            .collect();
        let mut p1 =
            Objective::with_path(&s, Criterion::Known(z0), Path::Eigenbasis, n_sub).unwrap();
        let (err, gmax) = fd_mismatch(&mut p1, &p);
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {case} P1: {err:e} vs {gmax:e}"
        );
        // The closed loop reads S_j back in the sine basis.
        let (fast_s, dense_s) = (fast.sweep(), dense.sweep());
        let j = fast_s.steps() / 2;
        for (x, y) in fast_s.s_at(j).iter().zip(dense_s.s_at(j)) {
            assert!((x - y).abs() <= 1e-10 * smax, "case {case}: S_j {x} vs {y}");
        }
    }
}

#[test]
fn without_actuation_every_2d_mode_decays_freely() {
    // Footprint outside the square: S stays diagonal, S_jk(0) = q(1 − e^{2λτ})/(−2λ) + q_f e^{2λτ}
    // with λ = −aπ²(j² + k²), τ = t_f.
    let s = diffusion_guidance::validate(
        &json!({"dimension": 2, "modes": 4, "diffusivity": 0.02, "state_weight": 1.5,
                "terminal_weight": 0.5, "intervals": 20,
                "actuators": [{"start": [1.8, 0.5], "half_width": 0.1}]})
        .to_string(),
    )
    .unwrap();
    let mut obj = Objective::new(&s, Criterion::WorstCase).unwrap();
    obj.evaluate(&vec![0.0; s.intervals * 2]).unwrap();
    let s0 = obj.s0();
    let (n, nn) = (4, 16);
    for j in 1..=n {
        for k in 1..=n {
            let r = (j - 1) * n + (k - 1);
            let lam = -0.02 * std::f64::consts::PI.powi(2) * ((j * j + k * k) as f64);
            let e = (2.0 * lam * s.horizon).exp();
            let exact = 1.5 * (1.0 - e) / (-2.0 * lam) + 0.5 * e;
            assert!(
                (s0[r * nn + r] - exact).abs() < 1e-9 * exact,
                "mode ({j}, {k})"
            );
            for c in 0..nn {
                if c != r {
                    assert_eq!(s0[r * nn + c], 0.0);
                }
            }
        }
    }
}

/// A scenario mapped by the mirror x ↦ 1 − x (v_x ↦ −v_x, p_x ↦ −p_x) or the swap x ↔ y
/// (v_x ↔ v_y, p_x ↔ p_y), and its guidance.
fn transformed(s: &Scenario, p: &[f64], swap: bool) -> (Scenario, Vec<f64>) {
    let mut t = s.clone();
    let mut q = p.to_vec();
    if swap {
        t.advection = s.advection_y;
        t.advection_y = s.advection;
        for i in 0..s.m() {
            let (ax, ay) = (s.actuators[i].clone(), s.actuators_y[i].clone());
            t.actuators[i].start = ay.start;
            t.actuators[i].target = ay.target;
            t.actuators_y[i].start = ax.start;
            t.actuators_y[i].target = ax.target;
        }
        for row in q.chunks_exact_mut(2) {
            row.swap(0, 1);
        }
    } else {
        t.advection = -s.advection;
        for a in &mut t.actuators {
            a.start = 1.0 - a.start;
            a.target = 1.0 - a.target;
        }
        for row in q.chunks_exact_mut(2) {
            row[0] = -row[0];
        }
    }
    (t, q)
}

#[test]
fn worst_case_cost_is_invariant_under_the_mirror_and_the_swap_of_the_square() {
    let mut rng = Lcg(0x2d_0003);
    for case in 0..4 {
        let mut s = random_scenario(&mut rng, false);
        for a in s.actuators.iter_mut().chain(s.actuators_y.iter_mut()) {
            a.position_weight = 0.0;
            a.drift = 0.0;
        }
        let p = test_guidance(s.intervals * s.width(), case);
        let base = Objective::new(&s, Criterion::WorstCase)
            .unwrap()
            .evaluate(&p)
            .unwrap();
        for swap in [false, true] {
            let (t, q) = transformed(&s, &p, swap);
            let ev = Objective::new(&t, Criterion::WorstCase)
                .unwrap()
                .evaluate(&q)
                .unwrap();
            assert!(
                (ev.total - base.total).abs() <= 1e-10 * base.total,
                "case {case} swap {swap}: {} vs {}",
                ev.total,
                base.total
            );
        }
        // And a check that can fail: moving only the x start changes the cost.
        let mut moved = s.clone();
        moved.actuators[0].start = (s.actuators[0].start + 0.2).min(0.95);
        let ev = Objective::new(&moved, Criterion::WorstCase)
            .unwrap()
            .evaluate(&p)
            .unwrap();
        assert!((ev.total - base.total).abs() > 1e-6 * base.total);
    }
}

#[test]
fn a_2d_scenario_reads_back_identically_and_a_1d_one_is_written_as_before() {
    let s = random_scenario(&mut Lcg(0x2d_0004), false);
    assert_eq!(Scenario::from_json(&s.to_json()).unwrap(), s);
    let v: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    assert_eq!(v["dimension"], 2);
    assert!(v["actuators"][0]["start"].is_array() && v["advection"].is_array());
    let one = Scenario::default().to_json();
    assert!(
        !one.contains("dimension") && !one.contains("advection"),
        "{one}"
    );
    let flow = Scenario {
        advection: 0.25,
        ..Scenario::default()
    };
    assert!(flow.to_json().contains("\"advection\": 0.25"));
    assert_eq!(Scenario::from_json(&flow.to_json()).unwrap(), flow);
}

#[test]
fn the_splitting_converges_to_the_dense_rk4_reference_and_its_gradient_is_exact() {
    let mut rng = Lcg(0x2d_0005);
    for case in 0..3 {
        let s = if case == 2 {
            // 1D with flow: the dense exponential.
            diffusion_guidance::validate(
                r#"{"modes": 5, "intervals": 2, "advection": -0.7, "actuators": [{"start": 0.35, "half_width": 0.08}]}"#,
            )
            .unwrap()
        } else {
            let mut s = random_scenario(&mut rng, case == 1);
            s.intervals = 2;
            s.modes = 3;
            diffusion_guidance::validate(&s.to_json()).unwrap()
        };
        let p = test_guidance(s.intervals * s.width(), case);
        let mut reference =
            Objective::with_path(&s, Criterion::WorstCase, Path::Dense, 1024).unwrap();
        reference.evaluate(&p).unwrap();
        let smax = reference.s0().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let mut errors = Vec::new();
        for n_sub in [64, 128, 256, 512] {
            let mut split =
                Objective::with_dense_splitting(&s, Criterion::WorstCase, n_sub).unwrap();
            assert!(
                split.time_scheme().0
                    == diffusion_guidance::sweep::plan::TimeScheme::DenseSplitting
            );
            split.evaluate(&p).unwrap();
            errors.push(
                reference
                    .s0()
                    .iter()
                    .zip(split.s0())
                    .fold(0.0f64, |m, (x, y)| m.max((x - y).abs())),
            );
        }
        // Fourth order: each halving of h divides the error by about 16.
        for w in errors.windows(2) {
            assert!(
                w[1] < w[0] / 8.0 || w[1] < 1e-12 * smax,
                "case {case}: {errors:?}"
            );
        }
        assert!(
            errors[3] <= 1e-10 * smax,
            "case {case}: {errors:?} of {smax:e}"
        );
        // Its own gradient: central differences of the same discrete (split) objective.
        let mut coarse = Objective::with_dense_splitting(&s, Criterion::WorstCase, 4).unwrap();
        coarse.smoothing = 0.02;
        let (err, gmax) = fd_mismatch(&mut coarse, &p);
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {case}: {err:e} vs {gmax:e}"
        );
    }
}

/// The time scheme's error estimate skips a reference guidance that a symmetry of the scenario
/// maps an earlier one onto: each skipped guidance has the λ_max of one that is swept (so the
/// largest error over them is the same), and a scenario without that symmetry sweeps all four.
#[test]
fn the_time_schemes_estimate_skips_only_images_with_the_same_lambda_max() {
    let json = |start_y: f64| {
        format!(
            r#"{{"dimension": 2, "modes": 4, "intervals": 6, "advection": [0.3, 0],
                "actuators": [{{"start": [0.3, {start_y}], "half_width": 0.1}},
                              {{"start": [0.7, 0.5], "half_width": 0.1}}]}}"#
        )
    };
    let mirrored = Scenario::from_json(&json(0.5)).unwrap();
    let broken = Scenario::from_json(&json(0.45)).unwrap();
    let all = TimeScheme::reference_images(&broken);
    assert_eq!(all.len(), 4, "no symmetry: every flip of the axes");
    let kept = TimeScheme::reference_images(&mirrored);
    assert_eq!(kept.len(), 2, "the mirror in y pairs the flips of p_y");
    let mut obj = Objective::new(&mirrored, Criterion::WorstCase).unwrap();
    let lambda = |obj: &mut Objective, p: &[f64]| obj.evaluate(p).unwrap().lambda_max;
    let swept: Vec<f64> = kept.iter().map(|p| lambda(&mut obj, p)).collect();
    let [_, moving] = diffusion_guidance::sweep::plan::reference_guidances(&mirrored);
    for flips in 0..4usize {
        let p: Vec<f64> = moving
            .iter()
            .enumerate()
            .map(|(j, v)| if flips >> (j % 2) & 1 == 1 { -v } else { *v })
            .collect();
        let l = lambda(&mut obj, &p);
        assert!(
            swept.iter().any(|s| (s - l).abs() <= 1e-12 * l.abs()),
            "flips {flips}: λ_max {l} is none of the swept {swept:?}"
        );
    }
}
