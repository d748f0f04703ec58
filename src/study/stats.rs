//! The study's mean ± SE (the sample standard deviation, n − 1, over √n) and the paired
//! t-test of the paper's human study (NOPA's speedup with humans vs with the
//! planner, paired over episodes: t(9) = 0.87, p = 0.40), with Student's t distribution
//! from the regularised incomplete beta function (continued fraction, Numerical Recipes
//! §6.4) on `libm`, the same bits natively and in wasm.

use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TTest {
    pub t: f64,
    pub df: usize,
    /// Two-sided.
    pub p: f64,
    /// Mean difference (A − B).
    pub mean: f64,
    pub n: usize,
}

/// A mean with its standard error over `n` values (episodes, or answers).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SampleMean {
    pub mean: f64,
    /// The sample standard deviation (n − 1) over √n; `None` below n = 2, where the sample
    /// says nothing about its spread (a 0 would read as certainty).
    pub se: Option<f64>,
    pub n: usize,
}

/// The study's mean ± SE, `None` for no values. Not `eval::metrics::mean_se`: the benchmark's
/// tables follow the original's numpy SE (ddof 0), a human sample is reported with n − 1.
pub fn sample_mean_se(v: &[f64]) -> Option<SampleMean> {
    let n = v.len();
    if n == 0 {
        return None;
    }
    let mean = v.iter().sum::<f64>() / n as f64;
    let se = (n >= 2).then(|| (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64 / n as f64).sqrt());
    Some(SampleMean { mean, se, n })
}

/// Paired t-test of A − B; `None` with fewer than 2 pairs or no variance.
pub fn paired_t(a: &[f64], b: &[f64]) -> Option<TTest> {
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let n = d.len();
    if n < 2 {
        return None;
    }
    let m = d.iter().sum::<f64>() / n as f64;
    let var = d.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64;
    if var <= 0.0 {
        return None;
    }
    let t = m / (var / n as f64).sqrt();
    let df = n - 1;
    Some(TTest { t, df, p: t_two_sided(t, df as f64), mean: m, n })
}

/// P(|T| ≥ |t|) for Student's t with `df` degrees of freedom.
pub fn t_two_sided(t: f64, df: f64) -> f64 {
    betai(df / 2.0, 0.5, df / (df + t * t))
}

/// The regularised incomplete beta function I_x(a, b).
pub fn betai(a: f64, b: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    if x >= 1.0 {
        return 1.0;
    }
    let ln_front = libm::lgamma(a + b) - libm::lgamma(a) - libm::lgamma(b) + a * libm::log(x) + b * libm::log(1.0 - x);
    let front = libm::exp(ln_front);
    if x < (a + 1.0) / (a + b + 2.0) {
        front * betacf(a, b, x) / a
    } else {
        1.0 - front * betacf(b, a, 1.0 - x) / b
    }
}

fn betacf(a: f64, b: f64, x: f64) -> f64 {
    const TINY: f64 = 1e-300;
    let (qab, qap, qam) = (a + b, a + 1.0, a - 1.0);
    let mut c = 1.0;
    let mut d = 1.0 - qab * x / qap;
    if d.abs() < TINY {
        d = TINY;
    }
    d = 1.0 / d;
    let mut h = d;
    for m in 1..300 {
        let m = m as f64;
        let m2 = 2.0 * m;
        let aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        h *= d * c;
        let aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1.0 + aa * d;
        d = if d.abs() < TINY { TINY } else { d };
        c = 1.0 + aa / c;
        c = if c.abs() < TINY { TINY } else { c };
        d = 1.0 / d;
        let del = d * c;
        h *= del;
        if (del - 1.0).abs() < 1e-15 {
            break;
        }
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_t_against_table_values() {
        // Two-sided critical values: t(9) = 2.262 → 0.05; t(1) = 12.706 → 0.05; t(∞≈1000) = 1.96 → 0.05.
        assert!((t_two_sided(2.262, 9.0) - 0.05).abs() < 2e-4);
        assert!((t_two_sided(12.706, 1.0) - 0.05).abs() < 2e-4);
        assert!((t_two_sided(1.962, 1000.0) - 0.05).abs() < 5e-4);
        // The paper's t(9) = 0.87 → p = 0.40.
        assert!((t_two_sided(0.87, 9.0) - 0.40).abs() < 0.01);
        // df = 2 has a closed form: p = 1 − t / √(t² + 2); t = 1 → 1 − 1/√3.
        assert!((t_two_sided(1.0, 2.0) - (1.0 - 1.0 / 3f64.sqrt())).abs() < 1e-12);
        assert_eq!(t_two_sided(0.0, 5.0), 1.0);
    }

    #[test]
    fn sample_se_uses_n_minus_one_and_is_undefined_below_two() {
        // 1, 2, 3, 6: mean 3; squared deviations 4 + 1 + 0 + 9 = 14; sample variance 14/3;
        // SE = √(14/3 / 4) = √(7/6). (numpy's ddof 0 would give √(14/4 / 4) = √(7/8).)
        let m = sample_mean_se(&[1.0, 2.0, 3.0, 6.0]).unwrap();
        assert_eq!((m.mean, m.n), (3.0, 4));
        assert!((m.se.unwrap() - (7.0f64 / 6.0).sqrt()).abs() < 1e-12);
        // Two values 4 and 6: variance (1 + 1)/1 = 2, SE √(2/2) = 1.
        assert!((sample_mean_se(&[4.0, 6.0]).unwrap().se.unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(sample_mean_se(&[5.0]), Some(SampleMean { mean: 5.0, se: None, n: 1 }));
        assert_eq!(sample_mean_se(&[]), None);
        assert_eq!(serde_json::to_value(sample_mean_se(&[5.0]).unwrap()).unwrap(), serde_json::json!({"mean": 5.0, "se": null, "n": 1}));
    }

    #[test]
    fn paired_t_by_hand() {
        // d = 1, 2, 3: mean 2, sd 1, t = 2 / (1/√3) = 2√3, df 2.
        let r = paired_t(&[2.0, 4.0, 6.0], &[1.0, 2.0, 3.0]).unwrap();
        assert!((r.t - 2.0 * 3f64.sqrt()).abs() < 1e-12);
        assert_eq!((r.df, r.n), (2, 3));
        assert!((r.p - (1.0 - r.t / (r.t * r.t + 2.0).sqrt())).abs() < 1e-12);
        assert!(paired_t(&[1.0], &[0.0]).is_none());
        assert!(paired_t(&[1.0, 2.0], &[0.0, 1.0]).is_none());
    }
}
