//! An independent discretisation of the same PDE: the closed-loop (optimal LQ) cost of a fixed
//! guidance computed on a finite-difference grid, against the Galerkin value Z0ᵀ S_N(0) Z0.
//!
//! The FD model (written here, sharing no code with the library): interior points
//! x_i = i/(M+1), the 3-point Laplacian, central differences for −v ∂z/∂x, the footprint as its
//! average over each grid cell, Q = w·Δx·I (so that zᵀQz ≈ ∫ w z² dx), and its Riccati equation
//! by plain dense RK4. The actuator path of the fixed guidance is the exact motion ξ(t) =
//! ξ0 + β p t on each interval (α = 0). As M and n grow both values converge to the PDE's; the
//! table this test prints (`cargo test --release --test finite_difference -- --nocapture`) is
//! in the README.

#![cfg(not(target_arch = "wasm32"))]

use diffusion_guidance::{validate, Criterion, Objective};
use std::f64::consts::{PI, SQRT_2};

const A: f64 = 0.02;
const V: f64 = 0.6;
const W: f64 = 0.1;
const XI0: f64 = 0.3;
const P: [f64; 4] = [0.4, 0.2, -0.3, -0.1];
const R: f64 = 0.1;
const B: f64 = 1.0;

fn z0(x: f64) -> f64 {
    (PI * x).sin() + 0.5 * (2.0 * PI * x).sin()
}

/// The actuator's position at time t under the guidance P on 4 equal intervals of [0, 1].
fn xi(t: f64) -> f64 {
    let mut x = XI0;
    for (k, &p) in P.iter().enumerate() {
        let (t0, t1) = (k as f64 / 4.0, (k + 1) as f64 / 4.0);
        if t >= t1 {
            x += p * (t1 - t0);
        } else {
            return x + p * (t - t0).max(0.0);
        }
    }
    x
}

/// Z0ᵀ P(0) Z0 of the FD model on M interior points with `steps` RK4 steps.
fn fd_cost(m: usize, steps: usize) -> f64 {
    let dx = 1.0 / (m + 1) as f64;
    let mut a = vec![0.0; m * m];
    for i in 0..m {
        a[i * m + i] = -2.0 * A / (dx * dx);
        if i > 0 {
            a[i * m + i - 1] = A / (dx * dx) + V / (2.0 * dx);
        }
        if i + 1 < m {
            a[i * m + i + 1] = A / (dx * dx) - V / (2.0 * dx);
        }
    }
    let column = |t: f64| -> Vec<f64> {
        let (l, r) = ((xi(t) - W).max(0.0), (xi(t) + W).min(1.0));
        (0..m)
            .map(|i| {
                let x = (i + 1) as f64 * dx;
                let (cl, cr) = (x - 0.5 * dx, x + 0.5 * dx);
                let overlap = (cr.min(r) - cl.max(l)).max(0.0);
                B / (2.0 * W) * overlap / dx
            })
            .collect()
    };
    // F(P) = AᵀP + PA + Q − P b bᵀ P / R in reversed time.
    let f = |p: &[f64], b: &[f64]| -> Vec<f64> {
        let pb: Vec<f64> = (0..m)
            .map(|i| (0..m).map(|j| p[i * m + j] * b[j]).sum())
            .collect();
        let mut out = vec![0.0; m * m];
        for i in 0..m {
            for j in 0..m {
                let mut v = 0.0;
                for k in 0..m {
                    v += a[k * m + i] * p[k * m + j] + p[i * m + k] * a[k * m + j];
                }
                out[i * m + j] = v - pb[i] * pb[j] / R + if i == j { dx } else { 0.0 };
            }
        }
        out
    };
    let h = 1.0 / steps as f64;
    let mut p = vec![0.0; m * m];
    for i in 0..m {
        p[i * m + i] = dx;
    }
    for j in (0..steps).rev() {
        let (t1, tm, t0) = ((j + 1) as f64 * h, (j as f64 + 0.5) * h, j as f64 * h);
        let (b1, bm, b0) = (column(t1), column(tm), column(t0));
        let add = |x: &[f64], k: &[f64], c: f64| -> Vec<f64> {
            x.iter().zip(k).map(|(a, b)| a + c * b).collect()
        };
        let k1 = f(&p, &b1);
        let k2 = f(&add(&p, &k1, 0.5 * h), &bm);
        let k3 = f(&add(&p, &k2, 0.5 * h), &bm);
        let k4 = f(&add(&p, &k3, h), &b0);
        for idx in 0..m * m {
            p[idx] += h / 6.0 * (k1[idx] + 2.0 * k2[idx] + 2.0 * k3[idx] + k4[idx]);
        }
    }
    let z: Vec<f64> = (1..=m).map(|i| z0(i as f64 * dx)).collect();
    (0..m)
        .map(|i| (0..m).map(|j| z[i] * p[i * m + j] * z[j]).sum::<f64>())
        .sum()
}

/// Z0ᵀ S_N(0) Z0 of the library's Galerkin model on n modes, same guidance.
fn galerkin_cost(n: usize) -> f64 {
    let s = validate(&format!(
        r#"{{"modes": {n}, "intervals": 4, "diffusivity": {A}, "advection": {V},
            "actuators": [{{"start": {XI0}, "half_width": {W}, "control_weight": {R}, "gain": {B}}}]}}"#
    ))
    .unwrap();
    let mut c = vec![0.0; n];
    c[0] = 1.0 / SQRT_2;
    c[1] = 0.5 / SQRT_2;
    Objective::new(&s, Criterion::Known(c))
        .unwrap()
        .evaluate(&P)
        .unwrap()
        .pde
}

#[test]
fn the_galerkin_cost_and_an_independent_finite_difference_cost_converge_to_each_other() {
    let fd: Vec<(usize, f64)> = [20, 40, 80]
        .into_iter()
        .map(|m| (m, fd_cost(m, 8 * m)))
        .collect();
    let gal: Vec<(usize, f64)> = [4, 8, 16, 32]
        .into_iter()
        .map(|n| (n, galerkin_cost(n)))
        .collect();
    println!("| method | size | Z0ᵀ S(0) Z0 |\n|---|---|---|");
    for (m, v) in &fd {
        println!("| finite differences | M = {m} points | {v:.8} |");
    }
    for (n, v) in &gal {
        println!("| Galerkin | n = {n} modes | {v:.8} |");
    }
    // FD is second order in Δx: Richardson from M = 40 and 80.
    let extrapolated = fd[2].1 + (fd[2].1 - fd[1].1) / 3.0;
    println!("| finite differences, Richardson from M = 40, 80 | | {extrapolated:.8} |");
    let best_fd = fd.last().unwrap().1;
    let best_gal = gal.last().unwrap().1;
    println!(
        "relative difference, extrapolated FD vs n = 32: {:.2e}",
        (extrapolated - best_gal).abs() / best_gal
    );
    assert!((extrapolated - best_gal).abs() < 5e-4 * best_gal);
    println!(
        "relative difference at the finest sizes: {:.2e}",
        (best_fd - best_gal).abs() / best_gal
    );
    // Each refinement brings FD closer to the finest Galerkin value, and the two meet.
    let d: Vec<f64> = fd.iter().map(|(_, v)| (v - best_gal).abs()).collect();
    assert!(d[1] < d[0] && d[2] < d[1], "{d:?}");
    let e: Vec<f64> = gal.iter().map(|(_, v)| (v - best_fd).abs()).collect();
    assert!(e[1] < e[0], "{e:?}");
    assert!(
        (best_fd - best_gal).abs() < 5e-3 * best_gal,
        "{best_fd} vs {best_gal}"
    );
}
