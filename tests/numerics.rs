//! The numerical core against values that are not its own output, compiled twice: natively
//! (`cargo test --test numerics`) and for the browser (`wasm-pack test --headless --chrome
//! -- --test numerics`), so the same assertions hold in headless Chromium.
//!
//! - closed forms: A_N's Galerkin matrix by quadrature, the footprint integral in product form,
//!   the free decay of the closed loop and of the Riccati solution without actuation;
//! - the discrete-adjoint gradient against central differences on a fixed set of scenarios;
//! - the paper example's optimum as stored values (AP at a_IC² = 1 and 10, P1 at AP's worst
//!   case): the code's own output, kept so that a change shows; what makes them more than that
//!   is checked beside them: the optimum's cost re-evaluated with another time scheme at a
//!   fine step (RK4 at 8× its steps), its PDE part against the closed loop, its mobility part
//!   by hand, and P1's minimum reached from P1's own starts;
//! - Proposition 1 where it says something: P1 solved from its own starts ends at or below
//!   V(AP); where P1 is started at AP's optimum, its gradient there is AP's gradient and its
//!   end point is first-order optimal.

use std::f64::consts::{PI, SQRT_2};

use diffusion_guidance::analysis::compare;
use diffusion_guidance::analysis::simulate::simulate;
use diffusion_guidance::model::galerkin::{eigenvalues, field, input_column};
use diffusion_guidance::optimize::{default_starts, solve, Options, Problem, COST_TIE};
use diffusion_guidance::{Actuator, Criterion, Objective, Scenario};

// In the browser the same functions are registered with wasm-bindgen-test's runner.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

#[path = "common/fd.rs"]
mod fd;
#[path = "common/paper.rs"]
mod paper;
use fd::fd_mismatch;
use paper::paper;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

// ---------------------------------------------------------------- closed forms

/// ⟨φ_m, a φ_n''⟩ by composite Simpson quadrature, with φ_n sampled through the library's
/// field evaluation and φ_n'' by central differences: the Galerkin matrix of a ∂²/∂x² on the
/// sine basis, computed without the formula the library uses for it.
fn galerkin_entry(a: f64, m: usize, n: usize, modes: usize) -> f64 {
    let unit = |k: usize| {
        let mut c = vec![0.0; modes];
        c[k - 1] = 1.0;
        c
    };
    let (cm, cn) = (unit(m), unit(n));
    let cells = 4000;
    let h = 1.0 / cells as f64;
    let d = 1e-4;
    let xs: Vec<f64> = (0..=cells).map(|j| j as f64 * h).collect();
    let shifted = |delta: f64| xs.iter().map(|x| x + delta).collect::<Vec<_>>();
    let (phi_m, phi_n) = (field(&cm, &xs), field(&cn, &xs));
    let (plus, minus) = (field(&cn, &shifted(d)), field(&cn, &shifted(-d)));
    let mut sum = 0.0;
    for j in 0..=cells {
        let second = (plus[j] - 2.0 * phi_n[j] + minus[j]) / (d * d);
        let w = if j == 0 || j == cells {
            1.0
        } else if j % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * phi_m[j] * a * second;
    }
    sum * h / 3.0
}

#[test]
fn the_galerkin_matrix_of_diffusion_is_diagonal_with_the_eigenvalues_of_a_n() {
    let (a, modes) = (0.01, 8);
    let lam = eigenvalues(modes, a);
    for m in 1..=modes {
        for n in 1..=modes {
            let q = galerkin_entry(a, m, n, modes);
            if m == n {
                // −a (nπ)², written here independently of the library
                let exact = -a * (n as f64).powi(2) * PI * PI;
                assert!(
                    rel(q, exact) < 1e-6,
                    "A[{n},{n}] by quadrature {q} vs {exact}"
                );
                assert!(rel(lam[n - 1], exact) < 1e-14, "{} vs {exact}", lam[n - 1]);
            } else {
                assert!(q.abs() < 1e-6, "A[{m},{n}] by quadrature {q} should vanish");
            }
        }
    }
}

#[test]
fn the_footprint_integral_has_its_product_closed_form() {
    // Inside the domain, b ⟨φ_n, 1/(2w) 1_[ξ−w, ξ+w]⟩ = b √2 sin(nπξ) sin(nπw) / (nπw).
    for &(xi, w, b) in &[(0.5, 0.005, 1.0), (0.3, 0.1, 2.5), (0.77, 0.02, -0.4)] {
        let mut col = vec![0.0; 40];
        input_column(b, w, xi, &mut col, None);
        for (i, &c) in col.iter().enumerate() {
            let k = (i + 1) as f64 * PI;
            let exact = b * SQRT_2 * (k * xi).sin() * (k * w).sin() / (k * w);
            assert!(
                (c - exact).abs() < 1e-12 * (1.0 + exact.abs()),
                "ξ={xi} w={w} n={}: {c} vs {exact}",
                i + 1
            );
        }
    }
    // A footprint over the boundary keeps the part inside: ∫_0^{ξ+w} √2 sin(nπx)/(2w) dx.
    let (xi, w) = (0.02, 0.05);
    let mut col = vec![0.0; 10];
    input_column(1.0, w, xi, &mut col, None);
    for (i, &c) in col.iter().enumerate() {
        let k = (i + 1) as f64 * PI;
        let exact = SQRT_2 * (1.0 - (k * (xi + w)).cos()) / (2.0 * w * k);
        assert!(
            (c - exact).abs() < 1e-12 * (1.0 + exact.abs()),
            "n={}",
            i + 1
        );
    }
}

/// An actuator with no gain: the PDE decays freely. With a(Nπ)² h ≈ 0.07 the RK4 sweeps'
/// relative error is about 1e-8 on the fastest mode, which sets the tolerances below.
fn uncontrolled() -> Scenario {
    Scenario {
        modes: 6,
        diffusivity: 0.01,
        horizon: 2.0,
        intervals: 20,
        state_weight: 0.7,
        terminal_weight: 1.3,
        actuators: vec![Actuator {
            gain: 0.0,
            start: 0.3,
            ..Actuator::default()
        }],
        ..Scenario::default()
    }
}

#[test]
fn without_gain_the_closed_loop_decays_freely_and_costs_the_lyapunov_closed_form() {
    let s = uncontrolled();
    let z0 = [0.9, -0.4, 0.3, 0.0, 0.2, -0.1];
    let p: Vec<f64> = (0..s.intervals).map(|k| 0.3 * (k as f64).sin()).collect();
    let sim = simulate(&s, &p, &z0, 11).unwrap();
    let decay = |n: usize, t: f64| (-s.diffusivity * (n as f64 * PI).powi(2) * t).exp();
    for (t, norm_t) in sim.times.iter().zip(&sim.norms) {
        let exact = z0
            .iter()
            .enumerate()
            .map(|(i, c)| (c * decay(i + 1, *t)).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(rel(*norm_t, exact) < 1e-7, "t={t}: ‖Z‖ {norm_t} vs {exact}");
    }
    // J = Σ z_n² [w ∫_0^T e^{2λt} dt + w_f e^{2λT}], λ = −a(nπ)².
    let exact_cost: f64 = z0
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let l = -s.diffusivity * ((i + 1) as f64 * PI).powi(2);
            let e = (2.0 * l * s.horizon).exp();
            c * c * (s.state_weight * (e - 1.0) / (2.0 * l) + s.terminal_weight * e)
        })
        .sum();
    assert!(
        rel(sim.cost, exact_cost) < 1e-7,
        "{} vs {exact_cost}",
        sim.cost
    );
    assert!(
        rel(sim.predicted_cost, exact_cost) < 1e-7,
        "{} vs {exact_cost}",
        sim.predicted_cost
    );
    // and the field at the end is that decay, sampled: z(x, T) = √2 Σ z_n e^{λ_n T} sin(nπx)
    let last = sim.field.last().unwrap();
    for (x, z) in sim.grid.iter().zip(last) {
        let exact: f64 = z0
            .iter()
            .enumerate()
            .map(|(i, c)| SQRT_2 * c * decay(i + 1, s.horizon) * ((i + 1) as f64 * PI * x).sin())
            .sum();
        assert!((z - exact).abs() < 1e-7, "x={x}: {z} vs {exact}");
    }
}

#[test]
fn without_gain_the_worst_case_is_the_slowest_mode() {
    // S(0) is diagonal; its largest entry belongs to mode 1, which decays slowest.
    let s = uncontrolled();
    let mut o = Objective::new(&s, Criterion::WorstCase).unwrap();
    let ev = o.evaluate(&vec![0.0; s.intervals]).unwrap();
    let l = -s.diffusivity * PI * PI;
    let e = (2.0 * l * s.horizon).exp();
    let exact = s.state_weight * (e - 1.0) / (2.0 * l) + s.terminal_weight * e;
    assert!(
        rel(ev.lambda_max, exact) < 1e-9,
        "{} vs {exact}",
        ev.lambda_max
    );
    assert!(
        (ev.top_vector[0].abs() - 1.0).abs() < 1e-12,
        "{:?}",
        ev.top_vector
    );
}

// ---------------------------------------------------------------- gradients

/// A fixed set covering what the random native check covers: several actuators, drift,
/// position weights, footprints over the boundary, several modes and intervals.
fn gradient_cases() -> Vec<Scenario> {
    let act = |start, drift, q, qf, w| Actuator {
        start,
        drift,
        position_weight: q,
        terminal_position_weight: qf,
        target: 0.4,
        half_width: w,
        steering: 1.3,
        gain: 1.2,
        ..Actuator::default()
    };
    vec![
        Scenario {
            modes: 6,
            intervals: 8,
            diffusivity: 0.02,
            actuators: vec![act(0.3, 0.0, 0.0, 0.0, 0.05)],
            ..Scenario::default()
        },
        Scenario {
            modes: 5,
            intervals: 6,
            horizon: 0.8,
            actuators: vec![
                act(0.02, -0.8, 0.5, 1.0, 0.05),
                act(0.7, 0.4, 0.0, 0.0, 0.2),
            ],
            ..Scenario::default()
        },
        Scenario {
            modes: 8,
            intervals: 5,
            state_weight: 1.7,
            terminal_weight: 0.3,
            ic_norm_squared: 4.0,
            actuators: vec![
                act(0.15, 0.3, 0.2, 0.0, 0.01),
                act(0.5, 0.0, 0.0, 2.0, 0.1),
                act(0.97, -1.2, 1.0, 0.5, 0.05),
            ],
            ..Scenario::default()
        },
    ]
}

fn guidance(s: &Scenario, seed: f64) -> Vec<f64> {
    (0..s.intervals * s.m())
        .map(|i| 0.4 * ((i as f64 + 1.0) * seed).sin())
        .collect()
}

#[test]
fn p1_gradient_matches_central_differences_on_a_fixed_set() {
    for (c, s) in gradient_cases().iter().enumerate() {
        let z0: Vec<f64> = (0..s.modes).map(|i| (i as f64 * 0.9 + 0.3).cos()).collect();
        let mut o = Objective::new(s, Criterion::Known(z0)).unwrap();
        let (err, gmax) = fd_mismatch(&mut o, &guidance(s, 1.7));
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {c}: {err:e} vs max|g| {gmax:e}"
        );
    }
}

#[test]
fn ap_gradient_matches_central_differences_where_lambda_max_is_simple() {
    let mut checked = 0;
    for (c, s) in gradient_cases().iter().enumerate() {
        let mut o = Objective::new(s, Criterion::WorstCase).unwrap();
        let p = guidance(s, 2.3);
        let ev = o.evaluate(&p).unwrap();
        if ev.eigen_gap > 1e-3 * ev.lambda_max {
            let (err, gmax) = fd_mismatch(&mut o, &p);
            assert!(
                err <= 1e-6 * gmax.max(1e-3),
                "case {c}: {err:e} vs max|g| {gmax:e}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 2, "only {checked} cases had a simple λ_max");
}

#[test]
fn smoothed_ap_gradient_matches_central_differences_everywhere() {
    for (c, s) in gradient_cases().iter().enumerate() {
        let mut o = Objective::new(s, Criterion::WorstCase).unwrap();
        let p = guidance(s, 0.6);
        o.smoothing = 0.05 * o.evaluate(&p).unwrap().lambda_max;
        let (err, gmax) = fd_mismatch(&mut o, &p);
        assert!(
            err <= 1e-6 * gmax.max(1e-3),
            "case {c}: {err:e} vs max|g| {gmax:e}"
        );
    }
}

#[test]
fn start_gradient_matches_central_differences() {
    // ∂f/∂ξ0 from the same reverse pass (what a dragged start's sensitivity is made of).
    for (c, s) in gradient_cases().iter().enumerate() {
        let z0: Vec<f64> = (0..s.modes).map(|i| (i as f64 * 0.7 + 0.1).sin()).collect();
        let p = guidance(s, 0.9);
        let mut o = Objective::new(s, Criterion::Known(z0)).unwrap();
        let mut g = vec![0.0; p.len()];
        o.evaluate_with_gradient(&p, &mut g).unwrap();
        let g_start = o.gradient_start().to_vec();
        assert_eq!(g_start.len(), s.m());
        let e = 1e-6;
        for (i, &g_i) in g_start.iter().enumerate() {
            let mut moved = s.clone();
            moved.actuators[i].start += e;
            o.set_starts(&moved);
            let fp = o.evaluate(&p).unwrap().objective;
            moved.actuators[i].start -= 2.0 * e;
            o.set_starts(&moved);
            let fm = o.evaluate(&p).unwrap().objective;
            o.set_starts(s);
            let fd = (fp - fm) / (2.0 * e);
            assert!(
                (g_i - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                "case {c}, actuator {i}: ∂f/∂ξ0 {g_i} vs {fd}"
            );
        }
    }
}

#[test]
fn p1_gradient_at_the_worst_case_initial_condition_is_the_ap_gradient() {
    // With z0 = a_IC v and λ_max simple, ∂(z0ᵀ S z0) = a_IC² vᵀ ∂S v = a_IC² ∂λ_max: the two
    // objectives share value and gradient at every guidance, not only at an optimum.
    for (c, s) in gradient_cases().iter().enumerate() {
        let p = guidance(s, 1.1);
        let mut ap = Objective::new(s, Criterion::WorstCase).unwrap();
        let mut g_ap = vec![0.0; p.len()];
        let ev = ap.evaluate_with_gradient(&p, &mut g_ap).unwrap();
        if ev.eigen_gap <= 1e-3 * ev.lambda_max {
            continue;
        }
        let a = s.ic_norm_squared.sqrt();
        let z0: Vec<f64> = ev.top_vector.iter().map(|v| a * v).collect();
        let mut p1 = Objective::new(s, Criterion::Known(z0)).unwrap();
        let mut g_p1 = vec![0.0; p.len()];
        let ev1 = p1.evaluate_with_gradient(&p, &mut g_p1).unwrap();
        assert!(
            rel(ev1.total, ev.total) < 1e-12,
            "case {c}: {} vs {}",
            ev1.total,
            ev.total
        );
        let diff: Vec<f64> = g_ap.iter().zip(&g_p1).map(|(x, y)| x - y).collect();
        assert!(
            norm(&diff) <= 1e-9 * norm(&g_ap),
            "case {c}: ‖∇AP − ∇P1‖ = {:e}, ‖∇AP‖ = {:e}",
            norm(&diff),
            norm(&g_ap)
        );
    }
}

// ---------------------------------------------------------------- the paper example, stored

/// Stored values: the AP optimum of the paper example at ξ0 = 0.5 (README, `dg solve`), the
/// best of the multistart, as this code computed it (not an independent value; what is
/// independent is checked beside it, see [`independent_checks_of_the_ap_optimum`]).
/// Tolerance 1e-9 relative: the optimiser stops when the cost changes by less
/// than 1e-10 relative, and the nine starts' end points spread over 1e-8 (the best of them
/// agrees with this value to 2e-11). These are the splitting's values (the default time
/// scheme, at the steps the time plan chooses for its tolerance: 8 per interval at a_IC² = 1,
/// 22 at a_IC² = 10, where 8 left a time error of 3.1e-8 relative and gave 3.6410863908);
/// RK4 at its 5 steps per interval, the baseline, gives 0.5871611267 at a_IC² = 1, its
/// larger time error (2.9e-9 relative against 1.3e-9).
const V_AP_1: f64 = 0.5871611258;
const V_AP_10: f64 = 3.6410865009;
/// Stored value: P1 at AP's worst-case initial condition a_IC·v, a_IC² = 1 (README, `dg
/// compare`), as this code computes it natively and in the browser.
/// V(P1) depends to first order on AP's end point through v (README, the sweep), and AP's
/// minimum is flat: its starts end 1e-3 apart in ξ(t) at costs 1e-10 apart. When the best was
/// the lowest of them, which one ranked first depended on the last bits of the arithmetic (the
/// wasm build picked "constant −", 0.4536931430; the native build "sine 2 −", 0.4536922483).
/// Costs that tie within `COST_TIE` now rank in start order, so both builds take "constant +"
/// whatever rounding does; its run still ends a little elsewhere in each (native 0.4536931207,
/// wasm 0.4536931402: its end point is known to the certificate's stationarity, 5e-8, and
/// polishing it to 6e-9 moves V(P1) to 0.4536931335; with the handover to the crossing step,
/// native 0.4536930899), hence 7 digits (1e-7 relative).
const V_P1_1: f64 = 0.4536931207;

#[test]
fn the_paper_example_ap_optimum_is_pinned_at_a_ic2_1() {
    let ms = solve(
        &paper(0.5, 1.0),
        Criterion::WorstCase,
        &[],
        Options::default(),
    )
    .unwrap();
    let v = ms.best.cost.total;
    assert!(rel(v, V_AP_1) < 1e-9, "V(AP) = {v:.12} vs pinned {V_AP_1}");
    assert_eq!(ms.best.problem, Problem::AP);
    independent_checks_of_the_ap_optimum(&paper(0.5, 1.0), &ms.best);
    // the trajectory leaves the centre
    let end = ms.best.trajectory.last().unwrap()[0];
    assert!(
        (end - 0.5).abs() > 0.05,
        "the optimal actuator ends at {end}"
    );
}

#[test]
fn the_paper_example_ap_optimum_is_pinned_at_a_ic2_10() {
    let ms = solve(
        &paper(0.5, 10.0),
        Criterion::WorstCase,
        &[],
        Options::default(),
    )
    .unwrap();
    let v = ms.best.cost.total;
    assert!(
        rel(v, V_AP_10) < 1e-9,
        "V(AP) = {v:.12} vs pinned {V_AP_10}"
    );
    independent_checks_of_the_ap_optimum(&paper(0.5, 10.0), &ms.best);
}

/// What is not the code's own output about a stored AP optimum (the paper's 1D model, q = q_f
/// = 0, so J_m = Σ_k γ p_k² t_f/K exactly, p piecewise constant):
/// - the time-converged cost at its guidance: RK4 (not the splitting the solver uses) at 32×
///   its steps, and the splitting at 32× its steps, agree to 1e-12 (measured 1e-13); the
///   solver's cost at its default step is within 5e-8 of it, the splitting's time error
///   there (measured 1.3e-9 at a_IC² = 1, 3.1e-8 at a_IC² = 10);
/// - its PDE part a_IC² λ_max against the closed loop of the LQ feedback from the worst case
///   a_IC·v (which integrates Z′ = (A − BR⁻¹BᵀS)Z, not the Riccati equation): with the
///   guidance intervals split in 2, 4, 8 (the same guidance, finer steps) the closed loop
///   converges to the time-converged PDE part as h⁴ (measured at a_IC² = 1: 9.3e-9, 5.7e-10,
///   3.6e-11, 2.2e-12; each split must gain a factor 8), to 1e-10 at 8 (2.2e-12, 2.8e-11);
///   at the solver's own step it is within 3e-7 of the solver's PDE part (7.5e-9, 1.5e-7);
/// - its mobility part is Σ_k γ p_k² Δt, by hand from the guidance.
fn independent_checks_of_the_ap_optimum(
    s: &Scenario,
    best: &diffusion_guidance::optimize::Solution,
) {
    use diffusion_guidance::sweep::paper::Scheme;
    use diffusion_guidance::sweep::plan::{rk4_steps_per_interval, steps_per_interval};
    let p = best.flat_guidance();
    let at = |scheme, n_sub| {
        Objective::with_scheme(s, Criterion::WorstCase, scheme, n_sub)
            .unwrap()
            .evaluate(&p)
            .unwrap()
    };
    let rk4 = at(Scheme::Rk4, 32 * rk4_steps_per_interval(s));
    let split = at(
        Scheme::Splitting,
        32 * steps_per_interval(s, Scheme::Splitting),
    );
    assert!(
        rel(rk4.total, split.total) < 1e-12,
        "RK4 {} and the splitting {} at 32× their steps",
        rk4.total,
        split.total
    );
    assert!(
        rel(best.cost.total, rk4.total) < 5e-8,
        "the solver's {:.13} vs time-converged {:.13} ({:.2e})",
        best.cost.total,
        rk4.total,
        rel(best.cost.total, rk4.total)
    );
    let mut errors = Vec::new();
    for split_in in [1usize, 2, 4, 8] {
        let fine = Scenario {
            intervals: s.intervals * split_in,
            ..s.clone()
        };
        let q: Vec<f64> = p
            .iter()
            .flat_map(|v| std::iter::repeat_n(*v, split_in))
            .collect();
        let sim = simulate(&fine, &q, &best.worst_case_ic, 11).unwrap();
        if split_in == 1 {
            assert!(
                rel(sim.cost, best.cost.pde) < 3e-7,
                "closed loop {} vs a_IC² λ_max {}",
                sim.cost,
                best.cost.pde
            );
        }
        errors.push(rel(sim.cost, rk4.pde));
    }
    println!(
        "a_IC² = {}: solver {:.2e} from time-converged; closed loop from it at K·1, 2, 4, 8: {:?}",
        s.ic_norm_squared,
        rel(best.cost.total, rk4.total),
        errors
            .iter()
            .map(|e| format!("{e:.2e}"))
            .collect::<Vec<_>>()
    );
    for w in errors.windows(2) {
        assert!(
            w[1] < w[0] / 8.0,
            "the closed loop converges as h⁴: {errors:?}"
        );
    }
    assert!(errors[3] < 1e-10, "{errors:?}");
    let a = &s.actuators[0];
    assert!(a.position_weight == 0.0 && a.terminal_position_weight == 0.0);
    let dt = s.horizon / s.intervals as f64;
    let by_hand: f64 = p.iter().map(|v| a.guidance_weight * v * v * dt).sum();
    assert!(
        rel(best.cost.mobility, by_hand) < 1e-12,
        "J_m {} vs Σ γ p² Δt {by_hand}",
        best.cost.mobility
    );
}

#[test]
fn p1_at_the_worst_case_is_pinned_first_order_optimal_and_below_ap() {
    let s = paper(0.5, 1.0);
    let (ap, p1) = compare(&s, Options::default()).unwrap();
    let v_p1 = p1.best.cost.total;
    assert!(
        rel(v_p1, V_P1_1) < 1e-7,
        "V(P1) = {v_p1:.12} vs pinned {V_P1_1} (AP from {} at {:.13})",
        ap.best.start,
        ap.best.cost.total
    );
    assert!(rel(ap.best.cost.total, V_AP_1) < 1e-9);
    // The tie rule's choice: the first start of those whose costs tie with the lowest.
    let tied: Vec<&str> = ap
        .runs
        .iter()
        .filter(|r| r.cost <= ap.best.cost.total * (1.0 + COST_TIE))
        .map(|r| r.start.as_str())
        .collect();
    assert!(tied.len() > 2, "runs {:?}", ap.runs);
    assert_eq!(ap.best.start, tied[0], "runs {:?}", ap.runs);
    // What starting at AP's optimum cannot give by itself: P1's end point is first-order
    // optimal for P1 (its gradient a tiny fraction of the gradient at a default start)...
    let z0 = ap.best.worst_case_ic.clone();
    let mut o = Objective::new(&s, Criterion::Known(z0.clone())).unwrap();
    let mut g = vec![0.0; o.dim()];
    o.evaluate_with_gradient(&p1.best.flat_guidance(), &mut g)
        .unwrap();
    let mut g0 = vec![0.0; o.dim()];
    o.evaluate_with_gradient(&default_starts(&s)[1].guidance, &mut g0)
        .unwrap();
    assert!(
        norm(&g) <= 1e-4 * norm(&g0),
        "‖∇P1‖ at its end {:e} vs {:e} at a start",
        norm(&g),
        norm(&g0)
    );
    // ... and P1 solved from its own starts only, never from AP's optimum, finds the same
    // minimum and so ends below V(AP): Proposition 1 as an outcome, not by construction.
    let own = solve(&s, Criterion::Known(z0), &[], Options::default()).unwrap();
    // Which start won: in `compare` one of P1's own (not "AP optimum", which would give
    // V(P1) ≤ V(AP) by construction), the one that wins without AP's optimum too.
    assert_ne!(p1.best.start, "AP optimum", "P1's runs {:?}", p1.runs);
    assert_eq!(p1.best.start, own.best.start, "P1's runs {:?}", p1.runs);
    assert!(
        rel(own.best.cost.total, v_p1) < 1e-9,
        "P1 from its own starts {:.12}, from AP's optimum too {v_p1:.12}",
        own.best.cost.total
    );
    assert!(
        own.best.cost.total <= ap.best.cost.total * (1.0 + 1e-9),
        "P1 from its own starts {} > V(AP) {}",
        own.best.cost.total,
        ap.best.cost.total
    );
}
