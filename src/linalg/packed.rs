//! Symmetric N×N matrices stored as their upper triangle, row by row ("packed"):
//! row a holds the entries (a, a), (a, a+1), …, (a, N−1), and starts at
//! off(a) = a·N − a(a−1)/2, so a matrix takes N(N+1)/2 values instead of N².
//!
//! The Riccati solution and its adjoints are symmetric: the splitting ([`crate::sweep::paper::splitting`])
//! records its S_j and S_N(0) in this layout, and its matrix reverse sweep (for a ∂φ/∂S_0 of
//! high rank) works on it without computing or copying the lower half. The forward steps of
//! both schemes work on whole rows, which vectorise better at N = 14. The kernels here are
//! the two that need both halves of a row.

/// Number of stored entries N(N+1)/2.
pub fn len(n: usize) -> usize {
    n * (n + 1) / 2
}

/// Offset of row a.
#[inline]
pub fn row_start(n: usize, a: usize) -> usize {
    a * n - a * a.saturating_sub(1) / 2
}

/// The upper triangle of a row-major N×N matrix.
pub fn pack(n: usize, full: &[f64], out: &mut [f64]) {
    let mut o = 0;
    for a in 0..n {
        let row = &full[a * n + a..(a + 1) * n];
        out[o..o + row.len()].copy_from_slice(row);
        o += row.len();
    }
}

/// The row-major N×N matrix of a packed one (both halves written).
pub fn unpack(n: usize, p: &[f64], out: &mut [f64]) {
    let mut o = 0;
    for a in 0..n {
        for c in a..n {
            out[a * n + c] = p[o];
            out[c * n + a] = p[o];
            o += 1;
        }
    }
}

/// Adds row a of a symmetric matrix X (`row` = X_{a,a..N}) into y = X v:
/// y_a += Σ_{c≥a} X_ac v_c and y_c += X_ac v_a for c > a. Once every row has been added,
/// y = X v (start from y = 0).
#[inline]
pub fn add_row_times(a: usize, row: &[f64], v: &[f64], y: &mut [f64]) {
    let va = v[a];
    let (ya, rest) = y[a..].split_first_mut().expect("row a exists");
    let mut s = row[0] * va;
    for ((yc, &x), &vc) in rest.iter_mut().zip(&row[1..]).zip(&v[a + 1..]) {
        s += x * vc;
        *yc += x * va;
    }
    *ya += s;
}

/// y = X v for packed symmetric X (y overwritten).
pub fn sym_times(n: usize, x: &[f64], v: &[f64], y: &mut [f64]) {
    y[..n].fill(0.0);
    let mut o = 0;
    for a in 0..n {
        add_row_times(a, &x[o..o + n - a], v, y);
        o += n - a;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn packed_product_equals_the_full_one() {
        let n = 7;
        let mut full = vec![0.0; n * n];
        for a in 0..n {
            for c in 0..n {
                full[a * n + c] = ((a + c) as f64).sin() + (a * c) as f64 * 0.1;
            }
        }
        let v: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).cos()).collect();
        let mut p = vec![0.0; len(n)];
        pack(n, &full, &mut p);
        assert_eq!(row_start(n, 3), 7 + 6 + 5);
        let mut y = vec![0.0; n];
        sym_times(n, &p, &v, &mut y);
        for a in 0..n {
            let exact: f64 = (0..n).map(|c| full[a * n + c] * v[c]).sum();
            assert!((y[a] - exact).abs() < 1e-14);
        }
        let mut back = vec![0.0; n * n];
        unpack(n, &p, &mut back);
        assert_eq!(back, full);
    }
}
