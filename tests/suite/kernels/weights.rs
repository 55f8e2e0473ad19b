//! The weight functions of the kernels.

use pddo::kernels::weights::truncated_gaussian;

#[test]
fn truncated_gaussian_is_cut_where_asked() {
    assert_eq!(truncated_gaussian(3.0001, 1.0, 3.0), 0.0);
    assert!(truncated_gaussian(2.9999, 1.0, 3.0) > 0.0);
    approx::assert_relative_eq!(truncated_gaussian(0.0, 2.0, 6.0), 1.0 - (-9.0f64).exp());
    assert!(truncated_gaussian(3.0, 1.0, 4.0) > 1e-4);
}
