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
    blocked::<false>(m, k, n, alpha, a, lda, b, b_rs, b_cs, c, ldc);
}

/// [`gemm_acc`] for a sparse `B`: a zero `B[(p, j)]` adds nothing, so its
/// column pass is skipped (same values; only a zero's sign may differ).
/// For factors with many structural zeros, such as `F dt` (eq. (F.1)).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn gemm_acc_sparse_b(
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
    kernel::<false, true>(m, k, n, alpha, a, lda, b, b_rs, b_cs, c, ldc);
}

/// `C[m x n] = alpha * A[m x k] * B[k x n]`, overwriting `C` (which need
/// not be zeroed first: reused scratch). Same layout rules as [`gemm_acc`];
/// `k >= 1`. Each element is summed in the same order as by [`gemm_acc`]
/// onto zeros, so both give the same values (a zero's sign aside).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub fn gemm_into(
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
    debug_assert!(k >= 1);
    blocked::<true>(m, k, n, alpha, a, lda, b, b_rs, b_cs, c, ldc);
}

/// Rows of a register block of [`blocked`].
const RB: usize = 8;
/// Columns of a register block of [`blocked`].
const CB: usize = 3;

/// [`kernel`] in register blocks of `RB` rows by `CB` columns of `C`: each
/// block's sums stay in registers over the whole `k` loop (one load of `A`
/// serves `CB` columns, one store per element at the end) instead of a load
/// and a store of `C` for every term. Every element is summed in the same
/// order as by [`kernel`] (first term, then `p` ascending), so both give the
/// same values bit for bit (tested); a row count that is not a whole number
/// of blocks, and the columns beyond the last full block, go through
/// [`kernel`].
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn blocked<const OVERWRITE: bool>(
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
    if !m.is_multiple_of(RB) {
        // Measured: a remainder of rows costs more through the column
        // kernel than the blocks save (the paper's 23 states: +170
        // instructions per epoch), so only whole blocks of rows are blocked.
        kernel::<OVERWRITE, false>(m, k, n, alpha, a, lda, b, b_rs, b_cs, c, ldc);
        return;
    }
    let nb = n - n % CB;
    for j0 in (0..nb).step_by(CB) {
        for i0 in (0..m).step_by(RB) {
            let mut acc = [[0.0; RB]; CB];
            let mut first = 0;
            if OVERWRITE {
                let a0: &[f64; RB] = a[i0..i0 + RB].try_into().expect("RB rows");
                for (jj, accj) in acc.iter_mut().enumerate() {
                    let s = alpha * b[(j0 + jj) * b_cs];
                    for (x, ai) in accj.iter_mut().zip(a0) {
                        *x = ai * s;
                    }
                }
                first = 1;
            } else {
                for (jj, accj) in acc.iter_mut().enumerate() {
                    let o = (j0 + jj) * ldc + i0;
                    accj.copy_from_slice(&c[o..o + RB]);
                }
            }
            for p in first..k {
                let ap: &[f64; RB] = a[p * lda + i0..p * lda + i0 + RB]
                    .try_into()
                    .expect("RB rows");
                for (jj, accj) in acc.iter_mut().enumerate() {
                    let s = alpha * b[p * b_rs + (j0 + jj) * b_cs];
                    for (x, ai) in accj.iter_mut().zip(ap) {
                        *x += ai * s;
                    }
                }
            }
            for (jj, accj) in acc.iter().enumerate() {
                let o = (j0 + jj) * ldc + i0;
                c[o..o + RB].copy_from_slice(accj);
            }
        }
    }
    if nb < n {
        // The last columns, all rows.
        kernel::<OVERWRITE, false>(
            m,
            k,
            n - nb,
            alpha,
            a,
            lda,
            &b[nb * b_cs..],
            b_rs,
            b_cs,
            &mut c[nb * ldc..],
            ldc,
        );
    }
}

/// The one loop nest behind the three products: `OVERWRITE` makes the
/// first term of each column a store instead of an add, `SKIP_ZERO_B`
/// skips the column pass of a zero `B[(p, j)]` (not combined with
/// `OVERWRITE`: a skipped first term would leave the column unwritten).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn kernel<const OVERWRITE: bool, const SKIP_ZERO_B: bool>(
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
    const { assert!(!(OVERWRITE && SKIP_ZERO_B)) };
    for j in 0..n {
        let cj = &mut c[j * ldc..j * ldc + m];
        // The first term stored, peeled off the loop so the loop stays a
        // plain multiply-add the compiler unrolls.
        let first = if OVERWRITE {
            let s = alpha * b[j * b_cs];
            for (ci, ai) in cj.iter_mut().zip(&a[..m]) {
                *ci = ai * s;
            }
            1
        } else {
            0
        };
        for p in first..k {
            let bpj = b[p * b_rs + j * b_cs];
            if SKIP_ZERO_B && bpj == 0.0 {
                continue;
            }
            let s = alpha * bpj;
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

    #[test]
    fn sparse_b_equals_dense() {
        let a = SMatrix::<f64, 9, 15>::from_fn(|i, j| (i as f64 * 0.37 - j as f64 * 0.11).sin());
        let b = SMatrix::<f64, 15, 25>::from_fn(|i, j| {
            if (i * 7 + j * 3) % 4 == 0 {
                0.0
            } else {
                (i as f64 * 0.13 + j as f64 * 0.7).cos()
            }
        });
        let mut dense = SMatrix::<f64, 9, 25>::from_element(1.0);
        let mut sparse = dense;
        gemm_acc(
            9,
            15,
            25,
            0.5,
            a.as_slice(),
            9,
            b.as_slice(),
            1,
            15,
            dense.as_mut_slice(),
            9,
        );
        gemm_acc_sparse_b(
            9,
            15,
            25,
            0.5,
            a.as_slice(),
            9,
            b.as_slice(),
            1,
            15,
            sparse.as_mut_slice(),
            9,
        );
        assert_eq!(sparse, dense);
    }

    #[test]
    fn into_overwrites_and_equals_acc_onto_zeros() {
        let a = SMatrix::<f64, 9, 15>::from_fn(|i, j| (i as f64 * 0.37 - j as f64 * 0.11).sin());
        let b = SMatrix::<f64, 15, 25>::from_fn(|i, j| (i as f64 * 0.13 + j as f64 * 0.7).cos());
        let mut acc = SMatrix::<f64, 9, 25>::zeros();
        gemm_acc(
            9,
            15,
            25,
            0.5,
            a.as_slice(),
            9,
            b.as_slice(),
            1,
            15,
            acc.as_mut_slice(),
            9,
        );
        // Garbage in the output must not survive.
        let mut into = SMatrix::<f64, 9, 25>::from_element(f64::NAN);
        gemm_into(
            9,
            15,
            25,
            0.5,
            a.as_slice(),
            9,
            b.as_slice(),
            1,
            15,
            into.as_mut_slice(),
            9,
        );
        assert_eq!(into, acc);
    }

    /// The register-blocked loop nest gives the column kernel's values bit
    /// for bit, full blocks and remainders alike, plain and transposed `B`.
    #[test]
    fn blocked_equals_the_column_kernel_bit_for_bit() {
        for &(m, k, n) in &[
            (40, 15, 9),
            (9, 15, 9),
            (16, 4, 7),
            (13, 4, 7),
            (8, 1, 3),
            (5, 2, 2),
        ] {
            let a: Vec<f64> = (0..m * k).map(|i| (i as f64 * 0.37).sin() * 1e3).collect();
            let b: Vec<f64> = (0..k * n).map(|i| (i as f64 * 0.71).cos()).collect();
            let c0: Vec<f64> = (0..m * n).map(|i| (i as f64 * 0.13).sin()).collect();
            for (b_rs, b_cs) in [(1, k), (n, 1)] {
                let (mut x, mut y) = (c0.clone(), c0.clone());
                kernel::<false, false>(m, k, n, 0.7, &a, m, &b, b_rs, b_cs, &mut x, m);
                blocked::<false>(m, k, n, 0.7, &a, m, &b, b_rs, b_cs, &mut y, m);
                assert_eq!(x, y, "acc {m}x{k}x{n}");
                let (mut x, mut y) = (vec![f64::NAN; m * n], vec![f64::NAN; m * n]);
                kernel::<true, false>(m, k, n, 0.7, &a, m, &b, b_rs, b_cs, &mut x, m);
                blocked::<true>(m, k, n, 0.7, &a, m, &b, b_rs, b_cs, &mut y, m);
                assert_eq!(x, y, "into {m}x{k}x{n}");
            }
        }
    }
}
