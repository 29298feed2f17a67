//! Central differences of an objective, for the gradient checks (tests/gradient.rs natively,
//! tests/numerics.rs natively and in the browser).

use diffusion_guidance::Objective;

/// (max |g − g_FD|, max |g|) for the objective at guidance p, with g its adjoint gradient and
/// g_FD the central differences of the same discrete objective (step 1e-6).
pub fn fd_mismatch(obj: &mut Objective, p: &[f64]) -> (f64, f64) {
    let mut g = vec![0.0; p.len()];
    obj.evaluate_with_gradient(p, &mut g).unwrap();
    let e = 1e-6;
    let mut worst = 0.0f64;
    for i in 0..p.len() {
        let mut pp = p.to_vec();
        pp[i] += e;
        let fp = obj.evaluate(&pp).unwrap().objective;
        pp[i] -= 2.0 * e;
        let fm = obj.evaluate(&pp).unwrap().objective;
        worst = worst.max((g[i] - (fp - fm) / (2.0 * e)).abs());
    }
    (worst, g.iter().fold(0.0f64, |m, x| m.max(x.abs())))
}

/// A smooth, seed-dependent test guidance of `dim` values in [−0.4, 0.4].
#[allow(dead_code)] // not every test file that includes this module draws guidances
pub fn test_guidance(dim: usize, seed: u64) -> Vec<f64> {
    (0..dim)
        .map(|i| 0.4 * ((i as f64 + 1.0) * (seed as f64 * 0.37 + 1.3)).sin())
        .collect()
}
