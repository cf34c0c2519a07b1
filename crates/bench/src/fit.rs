//! Growth rates: least-squares slopes on log–log axes.

/// The least-squares slope of ln y against ln x (the exponent k of y ∝ xᵏ), over the
/// points with x, y > 0. None with fewer than two such points.
pub fn log_log_slope(points: &[(f64, f64)]) -> Option<f64> {
    let p: Vec<(f64, f64)> = points
        .iter()
        .filter(|(x, y)| *x > 0.0 && *y > 0.0)
        .map(|(x, y)| (x.ln(), y.ln()))
        .collect();
    if p.len() < 2 {
        return None;
    }
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Slopes between consecutive points (ln y against ln x), for finding where growth
/// changes.
pub fn local_slopes(points: &[(f64, f64)]) -> Vec<f64> {
    points
        .windows(2)
        .map(|w| ((w[1].1 / w[0].1).ln()) / ((w[1].0 / w[0].0).ln()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slopes_of_power_laws() {
        let p: Vec<(f64, f64)> = [1.0, 2.0, 4.0, 10.0]
            .iter()
            .map(|&x: &f64| (x, 3.0 * x.powi(2)))
            .collect();
        assert!((log_log_slope(&p).unwrap() - 2.0).abs() < 1e-12);
        assert!(local_slopes(&p).iter().all(|s| (s - 2.0).abs() < 1e-12));
        assert_eq!(log_log_slope(&[(1.0, 1.0)]), None);
    }
}
