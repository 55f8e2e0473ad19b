//! Weight functions shared by the kernels: the truncated Gaussian of the wall stencils
//! (Eq. 115) and of the MLS smoothing (§5.12).

/// Truncated Gaussian of Eq. 115 without its normalisation constant (it cancels), cut at
/// `cut` (Eq. 115: cut = 3h).
pub fn truncated_gaussian(r: f64, h: f64, cut: f64) -> f64 {
    if r > cut {
        0.0
    } else {
        (-(r / h).powi(2)).exp() - (-(cut / h).powi(2)).exp()
    }
}
