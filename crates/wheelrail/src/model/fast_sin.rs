//! A fast sine for the forcing term sin(ωt + τ).
//!
//! libm's `sin` handles every argument and saves and restores the floating-point
//! environment; in the wheel-rail vector field it costs more than the rest of the
//! evaluation. The forcing phase stays below ~1.6e6 rad for any realistic run, so a
//! Cody-Waite reduction by π/2 with a two-part constant (fdlibm's `__ieee754_rem_pio2`,
//! medium case) followed by fdlibm's minimax kernels on [−π/4, π/4] is enough. Larger,
//! infinite or NaN arguments fall back to libm. The result agrees with libm to within a
//! few units in the last place of 1 (tested), which is what the forcing's absolute accuracy
//! needs.

// Constants are transcribed with all the digits fdlibm publishes.
#![allow(clippy::excessive_precision)]

/// Largest |x| handled by the fast path: n = round(2x/π) stays below 2^20, so that
/// n · PIO2_1 is exact (PIO2_1 has 33 significant bits).
const FAST_LIMIT: f64 = 1.6e6;
/// First 33 bits of π/2.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
/// π/2 − PIO2_1.
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// 2/π.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5·2^52: adding and subtracting it rounds to the nearest integer.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

// fdlibm k_sin.c and k_cos.c minimax coefficients.
const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;
const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

#[inline(always)]
fn kernel_sin(r: f64) -> f64 {
    let z = r * r;
    let p = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    r + r * z * (S1 + z * p)
}

#[inline(always)]
fn kernel_cos(r: f64) -> f64 {
    let z = r * r;
    let p = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    1.0 - (0.5 * z - z * p)
}

/// sin(x), fast for |x| <= 1.6e6.
#[inline(always)]
pub fn fast_sin(x: f64) -> f64 {
    // NaN and infinities fail the test too and go to libm.
    if x.is_nan() || x.abs() > FAST_LIMIT {
        return x.sin();
    }
    // Round to nearest by adding and subtracting 1.5·2^52 (exact for |x·2/π| < 2^51);
    // `f64::round` is a library call on baseline x86-64.
    let n = (x * INV_PIO2 + ROUNDER) - ROUNDER;
    let r = (x - n * PIO2_1) - n * PIO2_1T;
    match (n as i64) & 3 {
        0 => kernel_sin(r),
        1 => kernel_cos(r),
        2 => -kernel_sin(r),
        _ => -kernel_cos(r),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64, uniform in [0, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn agrees_with_libm() {
        let mut s = 7u64;
        let mut worst = 0.0f64;
        for range in [1.0, 10.0, 1e3, 1e5, 1.6e6] {
            for _ in 0..200_000 {
                let x = range * (2.0 * uniform(&mut s) - 1.0);
                worst = worst.max((fast_sin(x) - x.sin()).abs());
            }
        }
        // A few ulps of 1: the absolute accuracy the forcing needs.
        assert!(
            worst <= 4.0 * f64::EPSILON,
            "worst absolute difference {worst:e}"
        );
    }

    #[test]
    fn special_arguments() {
        assert_eq!(fast_sin(0.0), 0.0);
        assert!(fast_sin(f64::NAN).is_nan());
        assert!(fast_sin(f64::INFINITY).is_nan());
        assert_eq!(fast_sin(1e10), 1e10f64.sin());
        for k in -1000..1000 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            assert!(
                (fast_sin(x) - x.sin()).abs() <= 4.0 * f64::EPSILON,
                "x = {x}"
            );
        }
    }
}
