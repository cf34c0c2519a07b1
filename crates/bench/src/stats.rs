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

#[cfg(test)]
mod tests {
    use super::*;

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
