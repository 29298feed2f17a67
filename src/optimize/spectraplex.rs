//! The small concave quadratic programme over the spectraplex {Y ⪰ 0, tr Y = 1} that both the
//! crossing step ([`super::crossing`]) and the certificate ([`super::eigenspace`]) solve.
//!
//! With U = [u_1 … u_r] a basis of the top eigenspace of S_N(0), vectors v_0 (the part of the
//! gradient that does not depend on Y) and v_ab = v_ba (a ≤ b, one per pair), and a
//! symmetric r × r matrix C, it is
//!
//! ```text
//! maximise  φ(Y) = ⟨C, Y⟩ − ½ ‖v_0 + Σ_ab Y_ab v_ab‖²_M   over Y ⪰ 0, tr Y = 1,
//! ```
//!
//! in a positive semidefinite inner product M, given by the Gram matrix of the vectors
//! (v_0 first, then the pairs in [`pairs`] order). The coefficients of the combination are
//! c̃(Y) = (1, Y_aa for a = b, 2 Y_ab for a < b). For the certificate, C = 0 and M the
//! Euclidean product: the smallest subgradient. For the crossing step, C = a_IC² diag(λ) and M
//! the inverse Hessian model: the dual of Overton's subproblem.
//!
//! It is solved by accelerated projected gradient, then exactly on the face of the spectraplex
//! its answer lies on (the KKT system of the equality-constrained problem on that face; where
//! the face's solution is positive semidefinite it is the optimum, since φ is concave).

use nalgebra::{DMatrix, DVector, SymmetricEigen};

/// The pairs (a, b), a ≤ b, of an r × r symmetric matrix, in the order of the vectors.
pub fn pairs(r: usize) -> Vec<(usize, usize)> {
    (0..r).flat_map(|a| (a..r).map(move |b| (a, b))).collect()
}

/// c̃(Y): 1, then Y_aa or 2 Y_ab for each pair.
pub fn coefficients(y: &DMatrix<f64>) -> Vec<f64> {
    let r = y.nrows();
    std::iter::once(1.0)
        .chain(
            pairs(r)
                .into_iter()
                .map(|(a, b)| if a == b { y[(a, b)] } else { 2.0 * y[(a, b)] }),
        )
        .collect()
}

/// φ(Y) for the Gram matrix `gram` and the linear term `c`.
pub fn value(gram: &DMatrix<f64>, c: &DMatrix<f64>, y: &DMatrix<f64>) -> f64 {
    let k = DVector::from_vec(coefficients(y));
    c.dot(y) - 0.5 * k.dot(&(gram * &k))
}

/// The projection onto the spectraplex in the Frobenius norm: the eigenvalues projected onto
/// the unit simplex.
pub fn project(y: &DMatrix<f64>) -> DMatrix<f64> {
    let sym = (y + y.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym);
    let mut v: Vec<f64> = eig.eigenvalues.iter().copied().collect();
    let mut sorted = v.clone();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let (mut acc, mut theta) = (0.0, 0.0);
    for (k, &x) in sorted.iter().enumerate() {
        acc += x;
        let t = (acc - 1.0) / (k + 1) as f64;
        if x - t > 0.0 {
            theta = t;
        }
    }
    for x in &mut v {
        *x = (*x - theta).max(0.0);
    }
    let d = DMatrix::from_diagonal(&DVector::from_vec(v));
    &eig.eigenvectors * d * eig.eigenvectors.transpose()
}

/// ∂φ/∂Y (symmetric).
fn ascent(gram: &DMatrix<f64>, c: &DMatrix<f64>, y: &DMatrix<f64>) -> DMatrix<f64> {
    let r = y.nrows();
    let mk = gram * DVector::from_vec(coefficients(y));
    let mut d = c.clone();
    for (k, (a, b)) in pairs(r).into_iter().enumerate() {
        d[(a, b)] -= mk[1 + k];
        if a != b {
            d[(b, a)] -= mk[1 + k];
        }
    }
    d
}

/// Accelerated projected-gradient iterations before the exact solve on the face.
const ITERATIONS: usize = 400;

/// The maximiser of φ over the spectraplex (r = `c.nrows()`; `gram` is (1 + r(r+1)/2)²).
pub fn maximise(gram: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let r = c.nrows();
    let mut best = DMatrix::zeros(r, r);
    best[(0, 0)] = 1.0;
    if r == 1 {
        return best;
    }
    // A bound on the curvature of φ: ‖c̃ − c̃′‖² ≤ 2‖Y − Y′‖²_F.
    let q = gram.nrows();
    let lip = 2.0 * (1..q).map(|i| gram[(i, i)].max(0.0)).sum::<f64>();
    let mut candidates = vec![best.clone(), DMatrix::identity(r, r) / r as f64];
    if lip > 0.0 {
        let mut y = DMatrix::identity(r, r) / r as f64;
        let mut z = y.clone();
        let mut t = 1.0f64;
        for _ in 0..ITERATIONS {
            let next = project(&(&z + ascent(gram, c, &z) / lip));
            let t_next = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
            z = &next + (&next - &y) * ((t - 1.0) / t_next);
            let moved = (&next - &y).norm();
            y = next;
            t = t_next;
            if moved <= 1e-15 {
                break;
            }
        }
        candidates.push(y.clone());
        // The face the iterate lies on: the eigenvectors of its non-negligible eigenvalues.
        let eig = SymmetricEigen::new(y.clone());
        let top = eig.eigenvalues.max();
        let keep: Vec<usize> = (0..r)
            .filter(|&i| eig.eigenvalues[i] > 1e-6 * top)
            .collect();
        let v = DMatrix::from_fn(r, keep.len(), |i, j| eig.eigenvectors[(i, keep[j])]);
        candidates.extend(on_face(gram, c, &v));
    }
    candidates.extend(on_face(gram, c, &DMatrix::identity(r, r)));
    for y in candidates {
        if value(gram, c, &y) > value(gram, c, &best) {
            best = y;
        }
    }
    best
}

/// The maximiser of φ over {Y = V Z Vᵀ, tr Z = 1} (V: r × ρ with orthonormal columns) from its
/// KKT system, if that system is regular and its Z positive semidefinite.
fn on_face(gram: &DMatrix<f64>, c: &DMatrix<f64>, v: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let rho = v.ncols();
    if rho == 0 {
        return None;
    }
    // Z = Σ_j z_j B_j: B_j = e_c e_cᵀ, or e_c e_dᵀ + e_d e_cᵀ for c < d.
    let basis: Vec<DMatrix<f64>> = pairs(rho)
        .into_iter()
        .map(|(a, b)| {
            let mut m = DMatrix::zeros(rho, rho);
            m[(a, b)] = 1.0;
            m[(b, a)] = 1.0;
            m
        })
        .collect();
    let images: Vec<DMatrix<f64>> = basis.iter().map(|b| v * b * v.transpose()).collect();
    let j = basis.len();
    let q = gram.nrows();
    // T: the coefficients (without the constant) of each image.
    let t = DMatrix::from_fn(q - 1, j, |k, col| coefficients(&images[col])[1 + k]);
    let m1 = gram.view((1, 1), (q - 1, q - 1)).into_owned();
    let m0 = gram.view((1, 0), (q - 1, 1)).into_owned();
    let tm = t.transpose() * &m1 * &t;
    let rhs_lin: Vec<f64> = (0..j)
        .map(|col| c.dot(&images[col]) - (t.column(col).transpose() * &m0)[(0, 0)])
        .collect();
    let tau: Vec<f64> = basis.iter().map(|b| b.trace()).collect();
    let mut kkt = DMatrix::zeros(j + 1, j + 1);
    kkt.view_mut((0, 0), (j, j)).copy_from(&tm);
    for col in 0..j {
        kkt[(col, j)] = tau[col];
        kkt[(j, col)] = tau[col];
    }
    let mut rhs = DVector::zeros(j + 1);
    for col in 0..j {
        rhs[col] = rhs_lin[col];
    }
    rhs[j] = 1.0;
    let z = kkt.lu().solve(&rhs)?;
    if z.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let mut zm = DMatrix::zeros(rho, rho);
    for (col, b) in basis.iter().enumerate() {
        zm += b * z[col];
    }
    let eig = SymmetricEigen::new(zm.clone());
    if eig.eigenvalues.min() < -1e-12 {
        return None;
    }
    Some(v * zm * v.transpose())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn gram_of(vectors: &[Vec<f64>]) -> DMatrix<f64> {
        let q = vectors.len();
        DMatrix::from_fn(q, q, |i, j| {
            vectors[i].iter().zip(&vectors[j]).map(|(a, b)| a * b).sum()
        })
    }

    /// Against a scan of the disc Y = [[a, b], [b, 1 − a]], (a − ½)² + b² ≤ ¼, for r = 2 with a
    /// linear term: the maximiser may not be below the scan's best.
    #[test]
    fn the_maximiser_is_at_least_as_good_as_a_fine_scan_of_the_disc() {
        let mut seed = 0x1234_u64;
        let mut rand = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for case in 0..8 {
            let vectors: Vec<Vec<f64>> = (0..4).map(|_| (0..6).map(|_| rand()).collect()).collect();
            let gram = gram_of(&vectors);
            let mut c = DMatrix::zeros(2, 2);
            if case % 2 == 1 {
                c[(1, 1)] = -0.3 * rand().abs();
            }
            let y = maximise(&gram, &c);
            assert!((y.trace() - 1.0).abs() < 1e-12);
            assert!(SymmetricEigen::new(y.clone()).eigenvalues.min() > -1e-12);
            let best = value(&gram, &c, &y);
            let steps = 400;
            let mut scan = f64::NEG_INFINITY;
            for i in 0..=steps {
                let a = i as f64 / steps as f64;
                let rad = (a * (1.0 - a)).max(0.0).sqrt();
                for jj in 0..=steps {
                    let b = rad * (2.0 * jj as f64 / steps as f64 - 1.0);
                    let yy = DMatrix::from_row_slice(2, 2, &[a, b, b, 1.0 - a]);
                    scan = scan.max(value(&gram, &c, &yy));
                }
            }
            assert!(best >= scan - 1e-12, "case {case}: {best} < scan {scan}");
        }
    }

    /// On a face: when the optimum puts no weight on a direction, the exact face solve finds it
    /// to rounding (a 3 × 3 case built so that the third eigenvalue is inactive).
    #[test]
    fn an_inactive_eigenvalue_gets_no_weight() {
        // v_0 = −(e1 + e2)/2 is balanced by Y = diag(½, ½, 0) with v_aa = e_a: φ = 0 there, and
        // the linear term −1 on Y_33 makes the third direction cost.
        let e = |i: usize| -> Vec<f64> { (0..3).map(|k| if k == i { 1.0 } else { 0.0 }).collect() };
        let zero = vec![0.0; 3];
        let mut vectors = vec![vec![-0.5, -0.5, 0.0]];
        for (a, b) in pairs(3) {
            vectors.push(if a == b && a < 2 {
                e(a)
            } else if a == b {
                vec![0.0, 0.0, 0.2]
            } else {
                zero.clone()
            });
        }
        let gram = gram_of(&vectors);
        let mut c = DMatrix::zeros(3, 3);
        c[(2, 2)] = -1.0;
        let y = maximise(&gram, &c);
        assert!(
            (y[(0, 0)] - 0.5).abs() < 1e-12 && (y[(1, 1)] - 0.5).abs() < 1e-12,
            "{y}"
        );
        assert!(y[(2, 2)].abs() < 1e-12, "{y}");
    }
}
