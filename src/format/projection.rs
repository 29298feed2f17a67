//! An initial condition given as samples (on [0, 1], or a grid on the square), projected onto
//! the orthonormal sine modes φ_n(x) = √2 sin(nπx) (φ_jk = φ_j(x) φ_k(y) on the square):
//! exactly, the coefficients of the piecewise-linear (bilinear) interpolant of the samples.

use std::f64::consts::{PI, SQRT_2};

/// Projects a 2D grid of samples (rows at y = b/(R−1), first row y = 0; columns at
/// x = a/(C−1)) onto the n² modes: the coefficients of the bilinear interpolant, exactly
/// (the interpolant is a tensor product of hat functions, so this is [`project_samples`] along
/// x on every row, then along y on every column of the result).
pub fn project_grid(rows: &[Vec<f64>], n: usize) -> Vec<f64> {
    // r[b][j] = ⟨row b, φ_j⟩ in x
    let r: Vec<Vec<f64>> = rows.iter().map(|row| project_samples(row, n)).collect();
    let mut c = vec![0.0; n * n];
    for j in 0..n {
        let column: Vec<f64> = r.iter().map(|rb| rb[j]).collect();
        let p = project_samples(&column, n);
        for k in 0..n {
            c[j * n + k] = p[k];
        }
    }
    c
}

/// Projects samples z_j = z(j/(S−1)), j = 0..S−1, onto the first `modes` sine modes:
/// c_n = ⟨ẑ, φ_n⟩ for the piecewise-linear interpolant ẑ of the samples, computed exactly
/// (integration by parts: ∫ ẑ sin(kx) = [−ẑ cos(kx)/k]₀¹ + Σ_segments slope·Δsin(kx)/k²).
pub fn project_samples(samples: &[f64], modes: usize) -> Vec<f64> {
    let s = samples.len();
    if s < 2 {
        return vec![0.0; modes];
    }
    let dx = 1.0 / (s - 1) as f64;
    (1..=modes)
        .map(|n| {
            let k = n as f64 * PI;
            let mut acc = (samples[0] - samples[s - 1] * k.cos()) / k;
            let mut sin_prev = 0.0;
            for j in 0..s - 1 {
                let sin_next = (k * (j + 1) as f64 * dx).sin();
                let slope = (samples[j + 1] - samples[j]) / dx;
                acc += slope * (sin_next - sin_prev) / (k * k);
                sin_prev = sin_next;
            }
            SQRT_2 * acc
        })
        .collect()
}
