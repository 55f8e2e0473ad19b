//! Difference norms of two sampled fields a and b with optional weights w (cell areas):
//! L1 = sum w |a - b| / sum w, L2 = sqrt(sum w (a - b)^2 / sum w), Linf = max |a - b|.

/// The three norms of a difference.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Norms {
    pub l1: f64,
    pub l2: f64,
    pub linf: f64,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NormsError {
    #[error("the fields have different lengths ({a} and {b})")]
    Length { a: usize, b: usize },
    #[error("{0} weights for {1} values")]
    Weights(usize, usize),
    #[error("the weights must be non-negative and sum to a positive number")]
    BadWeights,
    #[error("no values to compare")]
    Empty,
}

/// Norms of a - b, weighted by `weights` (all 1 when `None`).
pub fn norms(a: &[f64], b: &[f64], weights: Option<&[f64]>) -> Result<Norms, NormsError> {
    if a.len() != b.len() {
        return Err(NormsError::Length {
            a: a.len(),
            b: b.len(),
        });
    }
    if a.is_empty() {
        return Err(NormsError::Empty);
    }
    if let Some(w) = weights {
        if w.len() != a.len() {
            return Err(NormsError::Weights(w.len(), a.len()));
        }
        if w.iter().any(|&v| v.is_nan() || v < 0.0) {
            return Err(NormsError::BadWeights);
        }
    }
    let weight = |i: usize| weights.map_or(1.0, |w| w[i]);
    let total: f64 = (0..a.len()).map(weight).sum();
    if total.is_nan() || total <= 0.0 {
        return Err(NormsError::BadWeights);
    }
    let (mut l1, mut l2, mut linf) = (0.0, 0.0, 0.0f64);
    // a NaN difference makes every norm NaN
    for i in 0..a.len() {
        let d = (a[i] - b[i]).abs();
        l1 += weight(i) * d;
        l2 += weight(i) * d * d;
        if d > linf || d.is_nan() {
            linf = d;
        }
    }
    Ok(Norms {
        l1: l1 / total,
        l2: (l2 / total).sqrt(),
        linf,
    })
}
