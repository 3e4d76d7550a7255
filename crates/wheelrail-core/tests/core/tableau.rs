//! Butcher tableau identities and order conditions (HNW I, §II.2; scipy's tests check the
//! same identities on its tableaux).

// Index loops mirror the component-wise formulas.
#![allow(clippy::needless_range_loop)]

use wheelrail_core::integrate::tableau::{
    DOP853, DOP853_DENSE, DOP853_E3, DOP853_E5, DOP853_EXTRA_A, DOP853_EXTRA_C, DP5, DP5_DENSE,
    DP5_ERROR, QUINTIC_HERMITE, RK4, TSIT5, TSIT5_DENSE, TSIT5_ERROR, Tableau, VERN6, VERN6_DENSE,
    VERN6_DENSE_PAIR_SUMS, VERN6_ERROR, VERN6_EXTRA_A, VERN6_EXTRA_C, VERN6_EXTRA_PAIR_SUMS,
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

/// A rooted tree (Butcher's trees, HNW I §II.2), as the list of the subtrees of its root.
#[derive(Clone, Debug)]
struct Tree(Vec<Tree>);

impl Tree {
    fn order(&self) -> usize {
        1 + self.0.iter().map(Tree::order).sum::<usize>()
    }

    /// γ(t) = |t| Π γ(children).
    fn gamma(&self) -> f64 {
        self.order() as f64 * self.0.iter().map(Tree::gamma).product::<f64>()
    }
}

/// Every rooted tree with up to `p` vertices, each once (children as non-increasing
/// sequences of tree indices).
fn trees_up_to(p: usize) -> Vec<Tree> {
    // all[n] = the trees of order n + 1, in a fixed order.
    let mut by_order: Vec<Vec<Tree>> = vec![vec![Tree(Vec::new())]];
    for n in 2..=p {
        // A tree of order n is a multiset of subtrees of total order n − 1. Enumerate the
        // subtrees as (order, index) pairs in non-increasing order.
        let flat: Vec<(usize, usize)> = by_order
            .iter()
            .enumerate()
            .flat_map(|(o, ts)| (0..ts.len()).map(move |i| (o + 1, i)))
            .collect();
        let mut out = Vec::new();
        fn extend(
            flat: &[(usize, usize)],
            by_order: &[Vec<Tree>],
            start: usize,
            left: usize,
            chosen: &mut Vec<Tree>,
            out: &mut Vec<Tree>,
        ) {
            if left == 0 {
                out.push(Tree(chosen.clone()));
                return;
            }
            for (idx, &(o, i)) in flat.iter().enumerate().skip(start) {
                if o <= left {
                    chosen.push(by_order[o - 1][i].clone());
                    extend(flat, by_order, idx, left - o, chosen, out);
                    chosen.pop();
                }
            }
        }
        extend(&flat, &by_order, 0, n - 1, &mut Vec::new(), &mut out);
        by_order.push(out);
    }
    by_order.into_iter().flatten().collect()
}

/// The stage weights Φ_i(t) of tree `t` for coupling matrix `a` (square, size S).
fn phi(a: &[Vec<f64>], t: &Tree) -> Vec<f64> {
    let s = a.len();
    let mut v = vec![1.0; s];
    for child in &t.0 {
        let pc = phi(a, child);
        for i in 0..s {
            v[i] *= (0..s).map(|j| a[i][j] * pc[j]).sum::<f64>();
        }
    }
    v
}

/// Checks Σ_i w_i Φ_i(t) = θ^|t| / γ(t) for every tree up to `order` (θ = 1 for a
/// step's weights; a continuous extension at θ).
///
/// The tolerance is what coefficients correctly rounded to double precision can meet:
/// a relative error of ε/2 in every coefficient moves the sum by at most
/// `ε · Σ_i |w_i| Φ^abs_i(t)`, with Φ^abs computed from |a| (Verner's weights reach 176
/// and his interpolant's 1.2e5, so this bound reaches 1e-10 there). A wrong digit in the
/// first dozen of any coefficient fails by orders of magnitude more.
fn check_order_conditions(name: &str, a: &[Vec<f64>], w: &[f64], order: usize, theta: f64) {
    let w_abs: Vec<f64> = w.iter().map(|x| x.abs()).collect();
    check_order_conditions_bounded(name, a, w, &w_abs, order, theta);
}

/// As [`check_order_conditions`], for weights that are themselves sums (an interpolant's
/// b_i(θ) = Σ_j d_ij θ^j): `w_abs` bounds their terms (Σ_j |d_ij| θ^j).
fn check_order_conditions_bounded(
    name: &str,
    a: &[Vec<f64>],
    w: &[f64],
    w_abs: &[f64],
    order: usize,
    theta: f64,
) {
    let trees = trees_up_to(order);
    let a_abs: Vec<Vec<f64>> = a
        .iter()
        .map(|r| r.iter().map(|x| x.abs()).collect())
        .collect();
    for t in &trees {
        let ph = phi(a, t);
        let ph_abs = phi(&a_abs, t);
        let sum: f64 = w.iter().zip(&ph).map(|(wi, pi)| wi * pi).sum();
        let scale: f64 = w_abs
            .iter()
            .zip(&ph_abs)
            .map(|(wi, pi)| wi * pi)
            .sum::<f64>();
        let expect = theta.powi(t.order() as i32) / t.gamma();
        assert!(
            (sum - expect).abs() <= 8.0 * f64::EPSILON * scale.max(1.0),
            "{name}: tree of order {} ({t:?}) gives {sum}, expected {expect} (θ = {theta}, \
             bound {:e})",
            t.order(),
            8.0 * f64::EPSILON * scale.max(1.0)
        );
    }
}

/// The condition of order `order + 1` fails somewhere (the order is not higher than
/// stated, so the checker is not vacuous).
fn check_order_is_exact(name: &str, a: &[Vec<f64>], w: &[f64], order: usize) {
    let worst = trees_up_to(order + 1)
        .iter()
        .filter(|t| t.order() == order + 1)
        .map(|t| {
            let ph = phi(a, t);
            let sum: f64 = w.iter().zip(&ph).map(|(wi, pi)| wi * pi).sum();
            (sum - 1.0 / t.gamma()).abs()
        })
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-6,
        "{name}: order {} conditions hold too ({worst:e})",
        order + 1
    );
}

fn square<const S: usize>(a: &[[f64; S]; S]) -> Vec<Vec<f64>> {
    a.iter().map(|r| r.to_vec()).collect()
}

/// Row sums within rounding of their terms (Verner's rows reach |a_ij| ~ 4000).
fn check_row_sums_scaled<const S: usize>(tab: &Tableau<S>) {
    for i in 0..S {
        let sum: f64 = tab.a[i].iter().sum();
        let scale: f64 = tab.a[i].iter().map(|x| x.abs()).sum::<f64>().max(1.0);
        assert!(
            (sum - tab.c[i]).abs() <= 16.0 * f64::EPSILON * scale,
            "{}: row {i} sums to {sum}, c = {}",
            tab.name,
            tab.c[i]
        );
        assert!(
            tab.a[i][i..].iter().all(|&x| x == 0.0),
            "{}: explicit",
            tab.name
        );
    }
}

#[test]
fn tree_count_matches_the_known_sequence() {
    // Rooted trees per order 1..=8: 1, 1, 2, 4, 9, 20, 48, 115 (OEIS A000081).
    let trees = trees_up_to(8);
    let counts: Vec<usize> = (1..=8)
        .map(|n| trees.iter().filter(|t| t.order() == n).count())
        .collect();
    assert_eq!(counts, vec![1, 1, 2, 4, 9, 20, 48, 115]);
}

#[test]
fn existing_pairs_meet_every_order_condition() {
    check_order_conditions("RK4", &square(&RK4.a), &RK4.b, 4, 1.0);
    check_order_is_exact("RK4", &square(&RK4.a), &RK4.b, 4);
    check_order_conditions("DP5", &square(&DP5.a), &DP5.b, 5, 1.0);
    check_order_is_exact("DP5", &square(&DP5.a), &DP5.b, 5);
    let dp5_hat: Vec<f64> = (0..7).map(|i| DP5.b[i] - DP5_ERROR[i]).collect();
    check_order_conditions("DP5 embedded", &square(&DP5.a), &dp5_hat, 4, 1.0);
    check_order_conditions("DOP853", &square(&DOP853.a), &DOP853.b, 8, 1.0);
}

#[test]
fn tsit5_identities_and_order_conditions() {
    check_row_sums_scaled(&TSIT5);
    // First same as last: row 6 of a is b.
    assert_eq!(TSIT5.a[6], TSIT5.b);
    let a = square(&TSIT5.a);
    check_order_conditions("Tsit5", &a, &TSIT5.b, 5, 1.0);
    check_order_is_exact("Tsit5", &a, &TSIT5.b, 5);
    // The embedded weights b̂ = b + e are of order 4 (and not 5).
    let b_hat: Vec<f64> = (0..7).map(|i| TSIT5.b[i] + TSIT5_ERROR[i]).collect();
    check_order_conditions("Tsit5 embedded", &a, &b_hat, 4, 1.0);
    check_order_is_exact("Tsit5 embedded", &a, &b_hat, 4);
    // The continuous extension: b_i(1) = b_i, and order 4 at every θ.
    for i in 0..7 {
        let at_one: f64 = TSIT5_DENSE[i].iter().sum();
        assert!((at_one - TSIT5.b[i]).abs() < 1e-14, "b_{i}(1) = {at_one}");
    }
    for theta in [0.1f64, 0.37, 0.5, 0.8] {
        let w: Vec<f64> = TSIT5_DENSE
            .iter()
            .map(|d| (0..4).map(|j| d[j] * theta.powi(j as i32 + 1)).sum())
            .collect();
        let w_abs: Vec<f64> = TSIT5_DENSE
            .iter()
            .map(|d| (0..4).map(|j| d[j].abs() * theta.powi(j as i32 + 1)).sum())
            .collect();
        // Σ_i b_i(θ) Φ_i(t) = θ^|t|/γ(t) is the condition for the step θh, with θ absorbed.
        check_order_conditions_bounded("Tsit5 dense", &a, &w, &w_abs, 4, theta);
    }
}

#[test]
fn vern6_identities_and_order_conditions() {
    check_row_sums_scaled(&VERN6);
    assert_eq!(VERN6.a[8], VERN6.b);
    let a = square(&VERN6.a);
    check_order_conditions("Vern6", &a, &VERN6.b, 6, 1.0);
    check_order_is_exact("Vern6", &a, &VERN6.b, 6);
    let b_hat: Vec<f64> = (0..9).map(|i| VERN6.b[i] + VERN6_ERROR[i]).collect();
    check_order_conditions("Vern6 embedded", &a, &b_hat, 5, 1.0);
    check_order_is_exact("Vern6 embedded", &a, &b_hat, 5);
    // The extended tableau: nine stages of the step plus three for the interpolant.
    let mut ext = vec![vec![0.0; 12]; 12];
    for i in 0..9 {
        ext[i][..9].copy_from_slice(&VERN6.a[i]);
    }
    for (s, (row, c)) in VERN6_EXTRA_A.iter().zip(VERN6_EXTRA_C).enumerate() {
        ext[9 + s][..11].copy_from_slice(row);
        let sum: f64 = row.iter().sum();
        let scale: f64 = row.iter().map(|x| x.abs()).sum();
        assert!(
            (sum - c).abs() <= 16.0 * f64::EPSILON * scale,
            "extra stage {s} row sums to {sum}, c = {c}"
        );
        assert!(row[9 + s..].iter().all(|&x| x == 0.0), "explicit");
    }
    for i in 0..12 {
        let at_one: f64 = VERN6_DENSE[i].iter().sum();
        let b = if i < 9 { VERN6.b[i] } else { 0.0 };
        let scale: f64 = VERN6_DENSE[i].iter().map(|x| x.abs()).sum::<f64>().max(1.0);
        assert!(
            (at_one - b).abs() <= 16.0 * f64::EPSILON * scale,
            "b_{i}(1) = {at_one}, b = {b}"
        );
    }
    // The pair sums are the sums of the pairs, to the rounding of the (large) pair.
    for j in 0..6 {
        let (d6, d7) = (VERN6_DENSE[6][j], VERN6_DENSE[7][j]);
        let tol = 4.0 * f64::EPSILON * d6.abs().max(1.0);
        assert!(
            (VERN6_DENSE_PAIR_SUMS[j] - (d6 + d7)).abs() <= tol,
            "dense pair {j}"
        );
    }
    for (s, row) in VERN6_EXTRA_A.iter().enumerate() {
        let tol = 4.0 * f64::EPSILON * row[6].abs();
        assert!(
            (VERN6_EXTRA_PAIR_SUMS[s] - (row[6] + row[7])).abs() <= tol,
            "extra pair {s}"
        );
    }
    for theta in [0.1f64, 0.37, 0.5, 0.8] {
        let w: Vec<f64> = VERN6_DENSE
            .iter()
            .map(|d| (0..6).map(|j| d[j] * theta.powi(j as i32 + 1)).sum())
            .collect();
        let w_abs: Vec<f64> = VERN6_DENSE
            .iter()
            .map(|d| (0..6).map(|j| d[j].abs() * theta.powi(j as i32 + 1)).sum())
            .collect();
        check_order_conditions_bounded("Vern6 dense", &ext, &w, &w_abs, 6, theta);
    }
}
