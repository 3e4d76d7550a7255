//! Butcher tableau identities and order conditions (HNW I, §II.2; scipy's tests check the
//! same identities on its tableaux).

use wheelrail::integrate::tableau::{
    DOP853, DOP853_DENSE, DOP853_E3, DOP853_E5, DOP853_EXTRA_A, DOP853_EXTRA_C, DP5, DP5_DENSE,
    DP5_ERROR, QUINTIC_HERMITE, RK4, Tableau,
};

fn check_row_sums<const S: usize>(tab: &Tableau<S>) {
    for i in 0..S {
        let sum: f64 = tab.a[i].iter().sum();
        assert!(
            (sum - tab.c[i]).abs() < 1e-14,
            "{}: row {i} sums to {sum}, c = {}",
            tab.name,
            tab.c[i]
        );
        for j in i..S {
            assert_eq!(
                tab.a[i][j], 0.0,
                "{}: a[{i}][{j}] must be zero (explicit)",
                tab.name
            );
        }
    }
    let bsum: f64 = tab.b.iter().sum();
    assert!((bsum - 1.0).abs() < 1e-14, "{}: Σb = {bsum}", tab.name);
}

/// The quadrature conditions Σ b_i c_i^(k−1) = 1/k, k = 1..=order.
fn check_quadrature<const S: usize>(tab: &Tableau<S>) {
    for k in 1..=tab.order {
        let s: f64 = (0..S).map(|i| tab.b[i] * tab.c[i].powi(k as i32 - 1)).sum();
        assert!(
            (s - 1.0 / k as f64).abs() < 1e-13,
            "{}: Σ b c^{} = {s}",
            tab.name,
            k - 1
        );
    }
}

/// Order condition Σ b_i a_ij c_j = 1/6 (third order) and Σ b_i a_ij a_jk c_k = 1/24.
fn check_tree_conditions<const S: usize>(tab: &Tableau<S>) {
    let mut s3 = 0.0;
    let mut s4 = 0.0;
    for i in 0..S {
        for j in 0..S {
            s3 += tab.b[i] * tab.a[i][j] * tab.c[j];
            for k in 0..S {
                s4 += tab.b[i] * tab.a[i][j] * tab.a[j][k] * tab.c[k];
            }
        }
    }
    assert!(
        (s3 - 1.0 / 6.0).abs() < 1e-13,
        "{}: Σ b a c = {s3}",
        tab.name
    );
    assert!(
        (s4 - 1.0 / 24.0).abs() < 1e-13,
        "{}: Σ b a a c = {s4}",
        tab.name
    );
}

#[test]
fn rk4_identities() {
    check_row_sums(&RK4);
    check_quadrature(&RK4);
    check_tree_conditions(&RK4);
}

#[test]
fn dp5_identities() {
    check_row_sums(&DP5);
    check_quadrature(&DP5);
    check_tree_conditions(&DP5);
    // First same as last: row 6 of a is b.
    for j in 0..7 {
        assert_eq!(DP5.a[6][j], DP5.b[j]);
    }
    // The embedded weights b̂ = b − e also sum to one, and are fourth order.
    let e_sum: f64 = DP5_ERROR.iter().sum();
    assert!(e_sum.abs() < 1e-15);
    for k in 1..=4 {
        let s: f64 = (0..7)
            .map(|i| (DP5.b[i] - DP5_ERROR[i]) * DP5.c[i].powi(k - 1))
            .sum();
        assert!((s - 1.0 / k as f64).abs() < 1e-13, "b̂ quadrature k = {k}");
    }
    // Dense-output weights: Shampine's d_i sum to zero (the continuous extension
    // interpolates y0 and y1 exactly).
    let d_sum: f64 = DP5_DENSE.iter().sum();
    assert!(d_sum.abs() < 1e-12, "Σ d = {d_sum}");
}

#[test]
fn dop853_identities() {
    check_row_sums(&DOP853);
    check_quadrature(&DOP853);
    check_tree_conditions(&DOP853);
    // The error weights of both embedded estimators annihilate constants.
    assert!(DOP853_E5.iter().sum::<f64>().abs() < 1e-13);
    assert!(DOP853_E3.iter().sum::<f64>().abs() < 1e-13);
    // Extra dense-output stages: their rows sum to their nodes. Stage 12 is f(t + h, y1),
    // i.e. node 1.
    for (row, c) in DOP853_EXTRA_A.iter().zip(DOP853_EXTRA_C) {
        let s: f64 = row.iter().sum();
        assert!(
            (s - c).abs() < 1e-13,
            "extra stage row sums to {s}, c = {c}"
        );
    }
    for d in DOP853_DENSE.iter() {
        assert!(
            d.iter().sum::<f64>().abs() < 1e-11,
            "dense row sums to {}",
            d.iter().sum::<f64>()
        );
    }
}

#[test]
fn quintic_hermite_basis_interpolates() {
    // Each basis polynomial takes value/derivative 1 at its own condition and 0 elsewhere.
    let eval = |c: &[f64; 6], x: f64| c.iter().rev().fold(0.0, |a, &v| a * x + v);
    let deriv = |c: &[f64; 6], x: f64| (1..6).rev().fold(0.0, |a, j| a * x + j as f64 * c[j]);
    for (k, c) in QUINTIC_HERMITE.iter().enumerate() {
        let conds = [
            eval(c, 0.0),
            deriv(c, 0.0),
            eval(c, 0.5),
            deriv(c, 0.5),
            eval(c, 1.0),
            deriv(c, 1.0),
        ];
        for (i, v) in conds.iter().enumerate() {
            let expect = if i == k { 1.0 } else { 0.0 };
            assert!((v - expect).abs() < 1e-12, "basis {k} condition {i}: {v}");
        }
    }
}
