//! Summary statistics of repeated runs: mean ± sample standard deviation and success rates.

use serde::Serialize;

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
}
