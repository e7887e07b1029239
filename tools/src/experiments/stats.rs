//! Summary statistics of repeated runs: mean ± sample standard deviation, success rates, and two
//! methods' times compared seed by seed.

use serde::Serialize;
use statrs::distribution::{Binomial, ContinuousCDF, DiscreteCDF, StudentsT};

/// Mean, sample standard deviation, extremes and count of a set of measurements.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Number of values summarised.
    pub count: usize,
    /// Arithmetic mean (NaN when `count == 0`).
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator; 0 for one value, NaN for none).
    pub sd: f64,
    /// Smallest value (NaN when empty).
    pub min: f64,
    /// Largest value (NaN when empty).
    pub max: f64,
}

impl Summary {
    /// Summarises the finite values of `values` (non-finite ones are skipped).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let count = v.len();
        if count == 0 {
            return Self { count, mean: f64::NAN, sd: f64::NAN, min: f64::NAN, max: f64::NAN };
        }
        let mean = v.iter().sum::<f64>() / count as f64;
        let sd = if count > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (count - 1) as f64).sqrt()
        } else {
            0.0
        };
        let min = v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self { count, mean, sd, min, max }
    }

    /// `mean ± sd` with `digits` decimals, or `—` when empty.
    pub fn display(&self, digits: usize) -> String {
        if self.count == 0 {
            "—".into()
        } else {
            format!("{:.*} ± {:.*}", digits, self.mean, digits, self.sd)
        }
    }
}

/// How many of a number of trials succeeded.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct SuccessRate {
    /// Successful trials.
    pub successes: usize,
    /// All trials.
    pub trials: usize,
}

impl SuccessRate {
    /// Counts the `true`s.
    pub fn of(outcomes: impl IntoIterator<Item = bool>) -> Self {
        let (mut successes, mut trials) = (0, 0);
        for ok in outcomes {
            trials += 1;
            successes += usize::from(ok);
        }
        Self { successes, trials }
    }

    /// The fraction in 0..=1 (0 for no trials).
    pub fn fraction(&self) -> f64 {
        if self.trials == 0 {
            0.0
        } else {
            self.successes as f64 / self.trials as f64
        }
    }

    /// `k/n (p%)`.
    pub fn display(&self) -> String {
        format!("{}/{} ({:.0}%)", self.successes, self.trials, 100.0 * self.fraction())
    }
}

/// Two methods' times to the target, compared run by run on the same seeds (`a` against `b`).
///
/// A run that reaches the target is faster than one that does not; where neither does, the seed
/// is a tie. Unlike two means, the comparison pairs the runs that share a start pose and sensor
/// noise, so a small but consistent lead shows.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PairedTimes {
    /// Seeds compared.
    pub seeds: usize,
    /// Seeds on which `a` was faster.
    pub a_faster: usize,
    /// Seeds on which `b` was faster.
    pub b_faster: usize,
    /// `a`'s time minus `b`'s, seconds, over the seeds on which both reached the target.
    pub difference_s: Summary,
    /// 95 % confidence interval of the mean of [`Self::difference_s`] (Student's t), seconds;
    /// NaN for fewer than 2 such seeds. Wholly below 0: `a` is the faster beyond chance.
    pub difference_ci95_s: [f64; 2],
    /// Two-sided exact sign test of "`a` and `b` are equally often the faster" (ties dropped):
    /// the probability of a split at least this uneven if they were (1 when no seed differs).
    pub sign_test_p: f64,
}

impl PairedTimes {
    /// Compares `(a's time, b's time)` per seed, `None` for a run that did not reach the target.
    pub fn of(pairs: impl IntoIterator<Item = (Option<f64>, Option<f64>)>) -> Self {
        let (mut seeds, mut a_faster, mut b_faster) = (0, 0, 0);
        let mut differences = Vec::new();
        for (a, b) in pairs {
            seeds += 1;
            let (a_time, b_time) = (a.unwrap_or(f64::INFINITY), b.unwrap_or(f64::INFINITY));
            if a_time < b_time {
                a_faster += 1;
            } else if b_time < a_time {
                b_faster += 1;
            }
            if let (Some(a), Some(b)) = (a, b) {
                differences.push(a - b);
            }
        }
        let difference_s = Summary::of(differences);
        Self {
            seeds,
            a_faster,
            b_faster,
            difference_ci95_s: mean_ci95(&difference_s),
            difference_s,
            sign_test_p: sign_test_p(a_faster, b_faster),
        }
    }
}

/// The 95 % confidence interval of `summary`'s mean by Student's t with `count − 1` degrees of
/// freedom; NaN for fewer than 2 values.
pub fn mean_ci95(summary: &Summary) -> [f64; 2] {
    let Ok(t) = StudentsT::new(0.0, 1.0, summary.count.saturating_sub(1) as f64) else {
        return [f64::NAN; 2];
    };
    let half_width = t.inverse_cdf(0.975) * summary.sd / (summary.count as f64).sqrt();
    [summary.mean - half_width, summary.mean + half_width]
}

/// Two-sided exact sign test: `2 · P(X ≥ max(k, m))` for `X ~ Binomial(k + m, ½)`, at most 1.
pub fn sign_test_p(k: usize, m: usize) -> f64 {
    let n = (k + m) as u64;
    let larger = k.max(m) as u64;
    match Binomial::new(0.5, n) {
        // P(X ≥ larger) = P(X > larger − 1); with no trials nothing differs.
        Ok(binomial) if larger > 0 => (2.0 * binomial.sf(larger - 1)).min(1.0),
        _ => 1.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_uses_the_sample_deviation() {
        let s = Summary::of([2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(s.count, 8);
        assert!((s.mean - 5.0).abs() < 1e-12);
        assert!((s.sd - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!((s.min, s.max), (2.0, 9.0));
        assert_eq!(Summary::of([f64::NAN, 1.0]).count, 1);
        assert!(Summary::of([]).mean.is_nan());
        assert_eq!(Summary::of([]).display(1), "—");
    }

    #[test]
    fn success_rate_counts() {
        let r = SuccessRate::of([true, false, true, true]);
        assert_eq!((r.successes, r.trials), (3, 4));
        assert_eq!(r.display(), "3/4 (75%)");
        assert_eq!(SuccessRate::of([]).fraction(), 0.0);
    }

    #[test]
    fn the_sign_test_matches_the_binomial_tail() {
        // 15 of 20: 2 · Σ_{i ≥ 15} C(20, i) / 2^20 = 2 · 21700 / 1048576.
        assert!((sign_test_p(15, 5) - 2.0 * 21_700.0 / 1_048_576.0).abs() < 1e-10);
        assert_eq!(sign_test_p(5, 15), sign_test_p(15, 5), "two-sided");
        assert_eq!(sign_test_p(10, 10), 1.0);
        assert_eq!(sign_test_p(0, 0), 1.0);
        assert!((sign_test_p(1, 0) - 1.0).abs() < 1e-12);
        assert!((sign_test_p(20, 0) / (2.0 / 1_048_576.0) - 1.0).abs() < 1e-9);
        // Many trials: still a probability, and a small one.
        let p = sign_test_p(1100, 900);
        assert!(p > 0.0 && p < 1e-5, "{p}");
    }

    #[test]
    fn paired_times_count_a_miss_as_slower_and_difference_only_where_both_reached() {
        let paired = PairedTimes::of([
            (Some(10.0), Some(12.0)),
            (Some(11.0), None),
            (None, Some(9.0)),
            (None, None),
            (Some(8.0), Some(8.0)),
            (Some(20.0), Some(16.0)),
        ]);
        assert_eq!((paired.seeds, paired.a_faster, paired.b_faster), (6, 2, 2));
        assert_eq!(paired.difference_s.count, 3);
        assert!((paired.difference_s.mean - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(paired.sign_test_p, 1.0);
        // Differences −2, 0, 4: mean 2/3, sd √(28/3), t(0.975, 2) = 4.302653.
        let half_width = 4.302_652_729_749_464 * (28.0f64 / 3.0).sqrt() / 3.0f64.sqrt();
        let [low, high] = paired.difference_ci95_s;
        assert!((low - (2.0 / 3.0 - half_width)).abs() < 1e-9 && (high - (2.0 / 3.0 + half_width)).abs() < 1e-9);
        assert!(PairedTimes::of([(Some(1.0), Some(2.0))]).difference_ci95_s.iter().all(|x| x.is_nan()), "one seed");
    }
}
