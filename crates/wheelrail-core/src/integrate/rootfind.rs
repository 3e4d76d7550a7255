//! Bracketed root finding for event location.

/// Locates the boundary between `h >= 0` and `h < 0` on `[a, b]`, given `h(b) < 0`; the
/// left end is taken to lie on the `h >= 0` side whatever `ha` says (it is the start of a
/// step or the point just after a located crossing, on its side by construction).
///
/// The Illinois variant of regula falsi (Dowell & Jarratt 1971) with a bisection safeguard
/// runs until the bracket is as narrow as the floating-point time allows. The returned time
/// is the right end of the final bracket, so that the state there has crossed.
pub(crate) fn locate_crossing(
    mut h: impl FnMut(f64) -> f64,
    mut a: f64,
    ha: f64,
    mut b: f64,
    hb: f64,
) -> f64 {
    debug_assert!(hb < 0.0 && a <= b);
    let mut fa = ha.max(0.0);
    let mut fb = hb;
    // +1 when the last update moved `a`, -1 when it moved `b`.
    let mut last_side = 0i8;
    // Consecutive regula-falsi iterations that failed to halve the bracket.
    let mut stalls = 0u32;
    for _ in 0..400 {
        let width = b - a;
        let floor = 2.0 * f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE);
        if width <= floor {
            break;
        }
        let bisect = fa <= 0.0 || stalls >= 2;
        let mut c = if bisect {
            0.5 * (a + b)
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
            if !(c > a && c < b) {
                break;
            }
        }
        let fc = h(c);
        if fc < 0.0 {
            b = c;
            fb = fc;
            if last_side == -1 {
                fa *= 0.5;
            }
            last_side = -1;
        } else {
            a = c;
            fa = fc;
            if last_side == 1 {
                fb *= 0.5;
            }
            last_side = 1;
        }
        stalls = if !bisect && (b - a) > 0.5 * width {
            stalls + 1
        } else {
            0
        };
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_simple_root_to_machine_precision() {
        // h(t) = cos t crosses zero at π/2, going negative.
        let t = locate_crossing(f64::cos, 1.0, 1.0f64.cos(), 2.0, 2.0f64.cos());
        assert!((t - std::f64::consts::FRAC_PI_2).abs() <= 4.0 * f64::EPSILON);
        assert!(t.cos() <= 0.0 || (t - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn handles_flat_left_end_and_cubic_root() {
        // h(t) = -(t - 1)^3 has a triple root at 1: regula falsi alone is slow there.
        let h = |t: f64| -(t - 1.0).powi(3);
        let t = locate_crossing(h, 0.0, h(0.0), 3.0, h(3.0));
        assert!((t - 1.0).abs() < 1e-5, "t = {t}");
        assert!(h(t) < 0.0);
    }

    #[test]
    fn treats_tiny_negative_left_value_as_on_its_side() {
        let h = |t: f64| 1e-3 - t;
        let t = locate_crossing(h, 0.0, -1e-18, 1.0, h(1.0));
        assert!((t - 1e-3).abs() < 1e-17);
    }
}
