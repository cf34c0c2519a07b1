//! Statistics of repeated timings: fastest, median and slowest ([`Stat`]), quartiles
//! and per-round ratios ([`Quartiles`]), shared by the CPU timing loop, the GPU frame
//! timings and the throughput section.

/// Median of a sample (sorted copy).
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    if s.is_empty() {
        f64::NAN
    } else {
        s[s.len() / 2]
    }
}

/// Fastest, median and slowest of repeated timings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stat {
    /// Fastest: the estimate least disturbed by other work on the machine.
    pub min: f64,
    /// Median.
    pub median: f64,
    /// Slowest.
    pub max: f64,
}

impl Stat {
    /// The statistics of a sample (NaN for an empty one).
    pub fn of(v: &[f64]) -> Stat {
        Stat {
            min: v.iter().copied().fold(f64::INFINITY, f64::min),
            median: median(v),
            max: v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }
    }
}

/// First quartile, median and third quartile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quartiles {
    /// 25th percentile.
    pub q25: f64,
    /// Median.
    pub median: f64,
    /// 75th percentile.
    pub q75: f64,
}

impl Quartiles {
    /// Quartiles of a sample (nearest rank; NaN for an empty one).
    pub fn of(v: &[f64]) -> Quartiles {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let at = |q: f64| {
            if s.is_empty() {
                f64::NAN
            } else {
                s[((s.len() - 1) as f64 * q).round() as usize]
            }
        };
        Quartiles {
            q25: at(0.25),
            median: at(0.5),
            q75: at(0.75),
        }
    }

    /// Quartiles of the per-round ratios a[i] / b[i]: two modes timed in the same
    /// round saw the same state of the machine, so their ratio cancels what drifts
    /// slower than a round.
    pub fn paired(a: &[f64], b: &[f64]) -> Quartiles {
        let r: Vec<f64> = a.iter().zip(b).map(|(x, y)| x / y).collect();
        Quartiles::of(&r)
    }

    /// Half the interquartile range relative to the median.
    pub fn spread(&self) -> f64 {
        0.5 * (self.q75 - self.q25) / self.median
    }
}

/// A distribution-free confidence interval for the median of the population a sample
/// came from: the order statistics x(j) ≤ median ≤ x(n − j + 1), which hold with
/// probability 1 − 2·P(B ≤ j − 1) for B ~ Binomial(n, ½) (the sign test; Conover,
/// *Practical Nonparametric Statistics*, 3rd ed., §3.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MedianInterval {
    /// x(j).
    pub lo: f64,
    /// x(n − j + 1).
    pub hi: f64,
    /// The probability that the interval holds the median.
    pub coverage: f64,
}

impl MedianInterval {
    /// The narrowest such interval whose coverage is at least `confidence` (0.95), or
    /// the sample's range (with its lower coverage) where the sample is too small for
    /// that; `None` for an empty sample.
    pub fn of(v: &[f64], confidence: f64) -> Option<MedianInterval> {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        let n = s.len();
        if n == 0 {
            return None;
        }
        // P(B ≤ k) for k = 0, 1, …, accumulated from C(n, k) / 2^n.
        let mut term = 0.5f64.powi(n as i32);
        let mut cdf = term;
        let mut j = 1;
        while j < n.div_ceil(2) && 1.0 - 2.0 * cdf >= confidence {
            // cdf = P(B ≤ j − 1) holds the coverage of rank j; try rank j + 1.
            term *= (n - (j - 1)) as f64 / j as f64;
            if 1.0 - 2.0 * (cdf + term) < confidence {
                break;
            }
            cdf += term;
            j += 1;
        }
        Some(MedianInterval {
            lo: s[j - 1],
            hi: s[n - j],
            coverage: 1.0 - 2.0 * cdf,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_interval_matches_the_sign_test_table() {
        // n = 15: x(4)…x(12), coverage 1 − 2·576/32768 (Conover's table A3: 96.5%).
        let v: Vec<f64> = (1..=15).rev().map(f64::from).collect();
        let m = MedianInterval::of(&v, 0.95).unwrap();
        assert_eq!((m.lo, m.hi), (4.0, 12.0));
        assert!((m.coverage - (1.0 - 2.0 * 576.0 / 32768.0)).abs() < 1e-12);
        // n = 25: x(8)…x(18), P(B ≤ 7) = 726206 / 2^25.
        let v: Vec<f64> = (1..=25).map(f64::from).collect();
        let m = MedianInterval::of(&v, 0.95).unwrap();
        assert_eq!((m.lo, m.hi), (8.0, 18.0));
        assert!((m.coverage - (1.0 - 2.0 * 726206.0 / 33554432.0)).abs() < 1e-12);
        // n = 3: too few for 95%; the range, which holds the median with 1 − 2/8.
        let m = MedianInterval::of(&[3.0, 1.0, 2.0], 0.95).unwrap();
        assert_eq!((m.lo, m.hi, m.coverage), (1.0, 3.0, 0.75));
        assert!(MedianInterval::of(&[], 0.95).is_none());
    }

    #[test]
    fn stat_and_quartiles_of_a_known_sample() {
        let v = [5.0, 1.0, 4.0, 2.0, 3.0];
        assert_eq!(
            Stat::of(&v),
            Stat {
                min: 1.0,
                median: 3.0,
                max: 5.0
            }
        );
        let q = Quartiles::of(&v);
        assert_eq!((q.q25, q.median, q.q75), (2.0, 3.0, 4.0));
        assert_eq!(q.spread(), 1.0 / 3.0);
        assert_eq!(Quartiles::paired(&[2.0, 6.0], &[1.0, 2.0]).median, 3.0);
        assert!(median(&[]).is_nan());
    }
}
