//! Kernels on slices of f64: two dot products (one sequential sum, whose order the paper
//! model's fused kernels keep bit for bit, and one in four interleaved partial sums for the
//! long rows of the dense sweeps), axpy for fixed-size accumulators, φ₁ of the exponential
//! integrators, and the dispatch of a kernel to a compile-time size.

/// The dot product of two slices (of equal length).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The dot product of two slices of equal length, in four interleaved partial sums (the rows of
/// the general-A_N sweeps are N = n² long: the four sums run side by side instead of one
/// chain of N additions).
#[inline]
pub(crate) fn dot4(a: &[f64], b: &[f64]) -> f64 {
    let mut s = [0.0f64; 4];
    let (ac, bc) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ac
        .remainder()
        .iter()
        .zip(bc.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ac.zip(bc) {
        for k in 0..4 {
            s[k] += x[k] * y[k];
        }
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// acc += a·x (N values), for the fixed-size kernels.
#[inline(always)]
pub(crate) fn axpy<const N: usize>(acc: &mut [f64; N], a: f64, x: &[f64]) {
    for (s, &v) in acc.iter_mut().zip(x) {
        *s += a * v;
    }
}

/// (1 − eˣ)/(−x) = (eˣ − 1)/x, accurate near 0.
pub(crate) fn phi1(x: f64) -> f64 {
    if x.abs() < 1e-8 {
        1.0 + 0.5 * x
    } else {
        x.exp_m1() / x
    }
}

/// Calls `kernel::<n>(args)` and returns from the enclosing function when n is one of the
/// sizes 1 ..= [`MAX_FIXED_SIZE`] (the per-axis mode counts 2D allows), so the kernel
/// runs with n fixed at compile time; falls through otherwise.
macro_rules! fixed_size {
    ($n:expr, $kernel:ident $args:tt) => {
        fixed_size!(@ $n, $kernel $args, 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16)
    };
    (@ $n:expr, $kernel:ident $args:tt, $($k:literal)*) => {
        match $n {
            $($k => return $kernel::<$k> $args,)*
            _ => {}
        }
    };
}
pub(crate) use fixed_size;

/// The largest size [`fixed_size!`] dispatches to.
pub(crate) const MAX_FIXED_SIZE: usize = 16;
