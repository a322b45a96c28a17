//! Small dense least squares, `min |A·x - b|₂`, by Householder QR with column equilibration.
//!
//! Fixed capacity: at most `ROWS` equations and 4 unknowns, on the stack. Used off the hot path
//! only (identification).

/// Why a least-squares system has no unique solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LstsqError {
    /// Fewer equations than unknowns.
    Underdetermined,
    /// The columns are (numerically) linearly dependent, or one is zero.
    RankDeficient,
}

/// Relative size of a pivot, against the largest, below which the system is rank-deficient.
const RANK_TOL: f64 = 1e-10;

/// Solves the least-squares problem for the first `cols` columns of `a` (`1 <= cols <= 4`) over
/// the first `rows` rows. Returns the solution in `x[..cols]`.
pub(crate) fn solve<const ROWS: usize>(
    a: &[[f64; 4]; ROWS],
    b: &[f64; ROWS],
    rows: usize,
    cols: usize,
) -> Result<[f64; 4], LstsqError> {
    let rows = rows.min(ROWS);
    let cols = cols.min(4);
    if rows < cols || cols == 0 {
        return Err(LstsqError::Underdetermined);
    }
    // Column equilibration: scale each column to unit 2-norm.
    let mut scale = [1.0_f64; 4];
    let mut m = *a;
    let mut rhs = *b;
    for (j, s) in scale.iter_mut().enumerate().take(cols) {
        let norm = libm::sqrt(m.iter().take(rows).map(|r| r[j] * r[j]).sum::<f64>());
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(LstsqError::RankDeficient);
        }
        *s = norm;
        for r in m.iter_mut().take(rows) {
            r[j] /= norm;
        }
    }
    // Householder QR, applied to the right-hand side as we go.
    let mut diag = [0.0_f64; 4];
    for k in 0..cols {
        let alpha_sq: f64 = m.iter().take(rows).skip(k).map(|r| r[k] * r[k]).sum();
        let alpha = libm::sqrt(alpha_sq);
        if alpha == 0.0 {
            return Err(LstsqError::RankDeficient);
        }
        let alpha = if m[k][k] > 0.0 { -alpha } else { alpha };
        // v = x - alpha·e1, stored in column k of rows k.., with v_k = m[k][k] - alpha.
        m[k][k] -= alpha;
        let vnorm_sq: f64 = m.iter().take(rows).skip(k).map(|r| r[k] * r[k]).sum();
        if vnorm_sq > 0.0 {
            for j in (k + 1)..cols {
                let dot: f64 = m.iter().take(rows).skip(k).map(|r| r[k] * r[j]).sum();
                let f = 2.0 * dot / vnorm_sq;
                for r in m.iter_mut().take(rows).skip(k) {
                    r[j] -= f * r[k];
                }
            }
            let dot: f64 = m
                .iter()
                .zip(rhs.iter())
                .take(rows)
                .skip(k)
                .map(|(r, y)| r[k] * y)
                .sum();
            let f = 2.0 * dot / vnorm_sq;
            for (r, y) in m.iter().zip(rhs.iter_mut()).take(rows).skip(k) {
                *y -= f * r[k];
            }
        }
        diag[k] = alpha;
    }
    let largest = diag
        .iter()
        .take(cols)
        .fold(0.0_f64, |acc, d| acc.max(d.abs()));
    if diag
        .iter()
        .take(cols)
        .any(|d| d.abs() <= RANK_TOL * largest)
    {
        return Err(LstsqError::RankDeficient);
    }
    // Back substitution on R (diagonal in `diag`, strictly upper part in `m`).
    let mut x = [0.0_f64; 4];
    for k in (0..cols).rev() {
        let mut s = rhs[k];
        for j in (k + 1)..cols {
            s -= m[k][j] * x[j];
        }
        x[k] = s / diag[k];
    }
    for (xj, s) in x.iter_mut().zip(scale.iter()).take(cols) {
        *xj /= s;
    }
    Ok(x)
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are the point of these checks
mod tests {
    use super::*;

    #[test]
    fn exact_square_system() {
        let mut a = [[0.0; 4]; 6];
        let mut b = [0.0; 6];
        a[0] = [2.0, 1.0, 0.0, 0.0];
        a[1] = [1.0, 3.0, 1.0, 0.0];
        a[2] = [0.0, 1.0, 4.0, 0.0];
        // x = (1, -2, 3)
        b[0] = 0.0;
        b[1] = -2.0;
        b[2] = 10.0;
        let x = solve(&a, &b, 3, 3).unwrap();
        assert!(
            (x[0] - 1.0).abs() < 1e-12 && (x[1] + 2.0).abs() < 1e-12 && (x[2] - 3.0).abs() < 1e-12
        );
    }

    #[test]
    fn overdetermined_line_fit_matches_normal_equations() {
        // y = c0 + c1·t through 5 points; normal equations solved by hand.
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [1.1, 2.9, 5.2, 7.1, 8.8];
        let mut a = [[0.0; 4]; 5];
        let mut b = [0.0; 5];
        for i in 0..5 {
            a[i] = [1.0, t[i], 0.0, 0.0];
            b[i] = y[i];
        }
        let x = solve(&a, &b, 5, 2).unwrap();
        let n = 5.0;
        let st: f64 = t.iter().sum();
        let sy: f64 = y.iter().sum();
        let stt: f64 = t.iter().map(|v| v * v).sum();
        let sty: f64 = t.iter().zip(y.iter()).map(|(a, b)| a * b).sum();
        let c1 = (n * sty - st * sy) / (n * stt - st * st);
        let c0 = (sy - c1 * st) / n;
        assert!((x[0] - c0).abs() < 1e-12 && (x[1] - c1).abs() < 1e-12);
    }

    #[test]
    fn detects_rank_deficiency() {
        let mut a = [[0.0; 4]; 4];
        for (i, r) in a.iter_mut().enumerate() {
            let v = i as f64 + 1.0;
            *r = [v, 2.0 * v, 0.0, 0.0];
        }
        assert_eq!(solve(&a, &[1.0; 4], 4, 2), Err(LstsqError::RankDeficient));
        assert_eq!(solve(&a, &[1.0; 4], 1, 2), Err(LstsqError::Underdetermined));
    }
}
