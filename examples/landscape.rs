//! Why the AP multistart needs many iterations: per start, the L-BFGS iterations AP and P1
//! take on the paper example, and the spectrum of AP's Hessian (central differences of the
//! adjoint gradient) at the minimum of one start, with the eigen-gap there.
//!
//! `cargo run --release --example landscape [START_INDEX]` (default 7, "sine 3 +");
//! the figures are quoted in docs/performance.md.

use diffusion_guidance::optimize::{criterion_for, default_starts, Options, Run};
use diffusion_guidance::{Criterion, Objective, Scenario};
use nalgebra::{DMatrix, SymmetricEigen};

fn iterations(s: &Scenario, criterion: &Criterion) -> usize {
    let mut total = 0;
    for start in default_starts(s) {
        let objective = Objective::new(s, criterion.clone()).expect("valid");
        let mut run = Run::new(objective, &start.guidance, Options::default()).expect("runs");
        let end = run.run_to_end().expect("runs");
        println!(
            "  {:<12} {:>4} iterations {:>4} evaluations  cost {:.10}",
            start.label, end.iteration, end.evaluations, end.cost
        );
        total += end.iteration;
    }
    total
}

fn main() {
    let which: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("a start index"))
        .unwrap_or(7);
    let s = Scenario::default();
    let ap = criterion_for(&s, false).expect("AP");
    // A smooth problem on the same scenario: P1 with z0 = φ1 + φ3/2.
    let mut z0 = vec![0.0; s.modes];
    (z0[0], z0[2]) = (1.0, 0.5);
    let p1 = Criterion::Known(z0);
    println!("AP (λ_max of S_N(0)):");
    let a = iterations(&s, &ap);
    println!("P1 (z0 = φ1 + φ3/2):");
    let b = iterations(&s, &p1);
    println!("total iterations: AP {a}, P1 {b}");

    let start = &default_starts(&s)[which];
    let objective = Objective::new(&s, ap.clone()).expect("valid");
    let mut run = Run::new(objective, &start.guidance, Options::default()).expect("runs");
    run.run_to_end().expect("runs");
    let p = run.guidance().to_vec();
    let mut obj = Objective::new(&s, ap).expect("valid");
    let ev = obj.evaluate(&p).expect("evaluates");
    let n = p.len();
    let (eps, mut h) = (1e-5, DMatrix::zeros(n, n));
    let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
    for j in 0..n {
        let mut q = p.clone();
        q[j] += eps;
        obj.evaluate_with_gradient(&q, &mut gp).expect("evaluates");
        q[j] -= 2.0 * eps;
        obj.evaluate_with_gradient(&q, &mut gm).expect("evaluates");
        for i in 0..n {
            h[(i, j)] = (gp[i] - gm[i]) / (2.0 * eps);
        }
    }
    let h = (&h + h.transpose()) * 0.5;
    let mut eig: Vec<f64> = SymmetricEigen::new(h).eigenvalues.iter().copied().collect();
    eig.sort_by(|x, y| y.total_cmp(x));
    println!(
        "AP minimum from \"{}\": cost {:.10}, eigen-gap {:.3e} ({:.2e} of λ_max)",
        start.label,
        ev.total,
        ev.eigen_gap,
        ev.eigen_gap / ev.lambda_max
    );
    println!(
        "Hessian eigenvalues, largest: {:.4e} {:.4e} {:.4e}",
        eig[0], eig[1], eig[2]
    );
    println!(
        "Hessian eigenvalues, smallest: {:.4e} {:.4e}",
        eig[n - 2],
        eig[n - 1]
    );
}
