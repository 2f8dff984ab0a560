//! Small dense products written so the compiler vectorises them: every
//! inner loop runs down a column of the (column-major) output and of the
//! left factor, contiguous in memory; the right factor is read one scalar at
//! a time with any strides (so a transposed factor costs nothing). Used by
//! the structured filter equations (docs/filter.md, "Cost"), which test
//! against the plain nalgebra products.

/// `C[m x n] += alpha * A[m x k] * B[k x n]`. `a`: column-major with leading
/// dimension `lda`; `c`: column-major with leading dimension `ldc`; `B[(p, j)]`
/// is `b[p * b_rs + j * b_cs]`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn gemm_acc(
    m: usize,
    k: usize,
    n: usize,
    alpha: f64,
    a: &[f64],
    lda: usize,
    b: &[f64],
    b_rs: usize,
    b_cs: usize,
    c: &mut [f64],
    ldc: usize,
) {
    for j in 0..n {
        let cj = &mut c[j * ldc..j * ldc + m];
        for p in 0..k {
            let s = alpha * b[p * b_rs + j * b_cs];
            let ap = &a[p * lda..p * lda + m];
            for (ci, ai) in cj.iter_mut().zip(ap) {
                *ci += ai * s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::SMatrix;

    #[test]
    fn matches_nalgebra_plain_and_transposed() {
        let a = SMatrix::<f64, 9, 15>::from_fn(|i, j| (i as f64 * 0.37 - j as f64 * 0.11).sin());
        let b = SMatrix::<f64, 15, 25>::from_fn(|i, j| (i as f64 * 0.13 + j as f64 * 0.7).cos());
        let mut c = SMatrix::<f64, 9, 25>::zeros();
        gemm_acc(
            9,
            15,
            25,
            1.0,
            a.as_slice(),
            9,
            b.as_slice(),
            1,
            15,
            c.as_mut_slice(),
            9,
        );
        assert!((c - a * b).norm() < 1e-12);
        // C += A * A^T: B = A^T, B[(p, j)] = A[(j, p)] = a[j + 9 p].
        let mut d = SMatrix::<f64, 9, 9>::zeros();
        gemm_acc(
            9,
            15,
            9,
            0.5,
            a.as_slice(),
            9,
            a.as_slice(),
            9,
            1,
            d.as_mut_slice(),
            9,
        );
        assert!((d - 0.5 * a * a.transpose()).norm() < 1e-12);
    }
}
