//! The statistics of a robustness run: Wilson intervals for proportions,
//! quantiles, Spearman's rank correlation.

use serde::Serialize;

/// z of a two-sided 95 % interval (the 0.975 quantile of the standard normal).
pub const Z95: f64 = 1.959_963_984_540_054;

/// A proportion `k / n` with its 95 % Wilson score interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    /// Successes (samples where it happened).
    pub count: usize,
    /// Trials (samples with a verdict).
    pub n: usize,
    /// `count / n` (`None` for `n = 0`).
    pub estimate: Option<f64>,
    /// Lower end of the 95 % interval.
    pub lo: Option<f64>,
    /// Upper end of the 95 % interval.
    pub hi: Option<f64>,
}

/// The Wilson score interval (Wilson 1927) of `k` in `n` at `z`: the values
/// of p whose normal test does not reject `k / n`. Unlike the textbook
/// `p +- z sqrt(p (1 - p) / n)`, it stays inside [0, 1] and is not of zero width
/// at 0 or n successes (0 of 100 gives 0-3.7 %), which is where a robustness run
/// of a good gait lands.
pub fn wilson(k: usize, n: usize, z: f64) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At k = 0 or k = n the formula gives 0 or 1 up to rounding: make it exact.
    let lo = if k == 0.0 { 0.0 } else { (centre - half).max(0.0) };
    let hi = if k == n { 1.0 } else { (centre + half).min(1.0) };
    Some((lo, hi))
}

impl Proportion {
    /// `count` of `n`, with its 95 % Wilson interval.
    pub fn new(count: usize, n: usize) -> Proportion {
        let ci = wilson(count, n, Z95);
        Proportion {
            count,
            n,
            estimate: (n > 0).then(|| count as f64 / n as f64),
            lo: ci.map(|c| c.0),
            hi: ci.map(|c| c.1),
        }
    }
}

/// Order statistics of a sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Quantiles {
    /// Values.
    pub n: usize,
    /// Smallest.
    pub min: Option<f64>,
    /// 5 %.
    pub p05: Option<f64>,
    /// 25 %.
    pub p25: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 75 %.
    pub p75: Option<f64>,
    /// 95 %.
    pub p95: Option<f64>,
    /// Largest.
    pub max: Option<f64>,
}

/// The `q` quantile of sorted values: linear between order statistics (type 7,
/// R's and numpy's default).
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    Some(sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo]))
}

impl Quantiles {
    /// Of the finite values in `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Quantiles {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let q = |p: f64| quantile(&v, p);
        Quantiles {
            n: v.len(),
            min: v.first().copied(),
            p05: q(0.05),
            p25: q(0.25),
            p50: q(0.5),
            p75: q(0.75),
            p95: q(0.95),
            max: v.last().copied(),
        }
    }
}

/// Ranks 1..=n, ties given their mean rank.
pub fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut out = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            out[k] = rank;
        }
        i = j + 1;
    }
    out
}

/// Pearson's correlation; `None` when either side does not vary.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    if x.len() != y.len() || x.len() < 2 {
        return None;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's rank correlation (Pearson's on mean ranks); `None` when either side is constant.
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&ranks(x), &ranks(y))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_the_closed_form() {
        // Independent reference: the Wilson bounds solve (p_hat - p)^2 = z^2 p (1 - p) / n,
        // i.e. (1 + z^2/n) p^2 - (2 p_hat + z^2/n) p + p_hat^2 = 0: the quadratic's roots.
        for (k, n) in [(3usize, 100usize), (50, 100), (97, 100), (1, 7), (12, 40)] {
            let (ph, nf, z) = (k as f64 / n as f64, n as f64, Z95);
            let a = 1.0 + z * z / nf;
            let b = -(2.0 * ph + z * z / nf);
            let c = ph * ph;
            let d = (b * b - 4.0 * a * c).sqrt();
            let (r1, r2) = ((-b - d) / (2.0 * a), (-b + d) / (2.0 * a));
            let (lo, hi) = wilson(k, n, z).unwrap();
            assert!((lo - r1).abs() < 1e-12 && (hi - r2).abs() < 1e-12, "{k}/{n}: {lo} {hi} vs {r1} {r2}");
        }
        // Published values: 0 of 10 gives 0 - 0.2775 (Newcombe 1998, table I: 0.0000-0.2775).
        let (lo, hi) = wilson(0, 10, Z95).unwrap();
        assert_eq!(lo, 0.0);
        assert!((hi - 0.2775).abs() < 5e-5, "{hi}");
        // 81 of 263: 0.2553-0.3662 (Newcombe 1998, table I).
        let (lo, hi) = wilson(81, 263, Z95).unwrap();
        assert!((lo - 0.2553).abs() < 5e-5 && (hi - 0.3662).abs() < 5e-5, "{lo} {hi}");
        assert_eq!(wilson(10, 10, Z95).unwrap().1, 1.0);
        assert!(wilson(0, 0, Z95).is_none());
    }

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let q = Quantiles::of([4.0, 1.0, 3.0, 2.0, f64::NAN]);
        assert_eq!(q.n, 4);
        assert_eq!(q.p50, Some(2.5));
        assert_eq!(q.p25, Some(1.75));
        assert_eq!((q.min, q.max), (Some(1.0), Some(4.0)));
        assert_eq!(Quantiles::of([]).p50, None);
    }

    #[test]
    fn spearman_of_monotone_ties_and_constants() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(spearman(&x, &[1.0, 8.0, 27.0, 64.0, 125.0]), Some(1.0));
        assert_eq!(spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(ranks(&[10.0, 20.0, 10.0, 30.0]), vec![1.5, 3.0, 1.5, 4.0]);
        assert_eq!(spearman(&x, &[1.0; 5]), None);
        // A textbook case (ties): x = 1..6, y = 2 1 4 3 6 5: rho = 1 - 6 * 6 / (6 * 35) = 0.8286.
        let r = spearman(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], &[2.0, 1.0, 4.0, 3.0, 6.0, 5.0]).unwrap();
        assert!((r - (1.0 - 36.0 / 210.0)).abs() < 1e-12, "{r}");
    }
}
