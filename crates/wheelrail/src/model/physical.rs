//! Physical inputs (paper Table 2, §3) and their conversion to the dimensionless set by
//! Eq 9, with the rail stiffness and damping recomputed from the paper's own fits.
//!
//! The printed dimensionless set of §5 does not follow from Table 2 by Eq 9 in every entry
//! (`model.md`): Eq 9 gives μm = 0.716 (the paper prints 1.39 = 1/0.716) and ζ = 0.220 (the
//! paper prints 0.013); K3 = F/X gives 8.82e10 N/m (printed 8.19e10); and Eq 3 with the fit
//! of Eq 2 gives C3 ≈ 1.14e10 N·s/m (printed 828.67). [`PhysicalInputs::derive`] shows both.

use super::hertz::{self, HertzConstant, HertzGeometry};
use super::params::{UnknownName, WheelRailParams};
use crate::error::{ParamError, check_positive};
use serde::{Deserialize, Serialize};

/// Physical inputs of the model. Defaults are Table 2 and the rail values of §3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PhysicalInputs {
    /// M1, half wheelset mass (kg).
    pub m1: f64,
    /// M2, quarter bogie mass (kg). (Table 2 says "1/4 bogie", Fig 8 "half the bogie".)
    pub m2: f64,
    /// C1, primary suspension damping (N·s/m).
    pub c1: f64,
    /// C2, secondary suspension damping (N·s/m).
    pub c2: f64,
    /// K1, primary suspension stiffness (N/m).
    pub k1: f64,
    /// K21, linear air-spring stiffness (N/m).
    pub k21: f64,
    /// K22, cubic air-spring coefficient, in the paper's units (Table 2: 2620 "MN/m");
    /// μk22 = K22/K1 as Eq 9 defines it.
    pub k22: f64,
    /// F, the vertical impact force applied in the rail FE model (N).
    pub rail_force: f64,
    /// X, the maximum rail displacement under F (m).
    pub rail_displacement: f64,
    /// S, the hysteresis-loop area of Eq 3 (N·m).
    pub rail_loop_area: f64,
    /// δ1, long-wave depth of the weld joint (mm).
    pub delta1: f64,
    /// δ2, short-wave depth of the weld joint (mm); also the impact clearance D.
    pub delta2: f64,
    /// Where K3 and C3 come from.
    pub rail: RailSource,
    /// K3 used when `rail = "given"` (N/m).
    pub k3_given: f64,
    /// C3 used when `rail = "given"` (N·s/m).
    pub c3_given: f64,
    /// Wheel rolling radius R_w of the Hertz contact (m).
    pub wheel_radius: f64,
    /// Rail head transverse radius R_r of the Hertz contact (m).
    pub rail_radius: f64,
    /// Young's modulus E of wheel and rail (Pa).
    pub young_modulus: f64,
    /// Poisson's ratio ν of wheel and rail.
    pub poisson: f64,
    /// Hunt–Crossley damping coefficient α_HC (s/m).
    pub hunt_crossley_alpha: f64,
    /// The Hertz constant C_H used when `rail = "given"` (N/m^{3/2}); otherwise Hertz theory
    /// gives it from the radii and the elastic constants.
    pub c_h_given: f64,
}

/// Where the rail contact stiffness K3 and damping C3 come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum RailSource {
    /// The values printed in §3: K3 = 8.19e10 N/m, C3 = 828.67 N·s/m.
    #[default]
    Printed,
    /// Recomputed: K3 = F/X, and C3 = S / ∫₀¹ ẋ² dt with x(t) from Eq 2.
    Recomputed,
    /// The user's own `k3_given`, `c3_given` and `c_h_given`.
    Given,
}

impl RailSource {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            RailSource::Printed => "printed",
            RailSource::Recomputed => "recomputed",
            RailSource::Given => "given",
        }
    }
}

/// K3 as printed in §3 (N/m).
pub const PRINTED_K3: f64 = 8.19e10;
/// C3 as printed in §3 (N·s/m).
pub const PRINTED_C3: f64 = 828.67;

impl Default for PhysicalInputs {
    /// Table 2, the rail values of §3, the Hertz geometry of [`HertzGeometry::default`],
    /// α_HC = [`hertz::DEFAULT_ALPHA_HC`] and a given C_H of 1e11 N/m^{3/2} (used only with
    /// `rail = "given"`).
    fn default() -> Self {
        let g = HertzGeometry::default();
        PhysicalInputs {
            m1: 950.0,
            m2: 680.0,
            c1: 21e3,
            c2: 15e3,
            k1: 2.4e6,
            k21: 2.19e6,
            k22: 2620e6,
            rail_force: 115e3,
            rail_displacement: 1.304e-6,
            rail_loop_area: 0.07989,
            delta1: 0.3,
            delta2: 0.2,
            rail: RailSource::Printed,
            k3_given: PRINTED_K3,
            c3_given: PRINTED_C3,
            wheel_radius: g.wheel_radius,
            rail_radius: g.rail_radius,
            young_modulus: g.young_modulus,
            poisson: g.poisson,
            hunt_crossley_alpha: hertz::DEFAULT_ALPHA_HC,
            c_h_given: 1.0e11,
        }
    }
}

/// The rail displacement fit of Eq 2, x(t) = 2.3e-5 sin t + 1.04e-6 ((t − 10)² − 100) (m).
pub fn rail_displacement_fit(t: f64) -> f64 {
    2.3e-5 * t.sin() + 1.04e-6 * ((t - 10.0).powi(2) - 100.0)
}

/// Its derivative ẋ(t) (m/s).
pub fn rail_velocity_fit(t: f64) -> f64 {
    2.3e-5 * t.cos() + 2.08e-6 * (t - 10.0)
}

/// ∫₀¹ ẋ(t)² dt for the fit of Eq 2, by 20-point composite Gauss-Legendre quadrature
/// (5 nodes on each of 4 panels; exact to rounding for this smooth integrand).
pub fn rail_velocity_square_integral() -> f64 {
    // 5-point Gauss-Legendre nodes and weights on [-1, 1].
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.568_888_888_888_888_9,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let panels = 4;
    let width = 1.0 / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * width;
        for (x, w) in X.iter().zip(W) {
            let t = mid + 0.5 * width * x;
            sum += w * 0.5 * width * rail_velocity_fit(t).powi(2);
        }
    }
    sum
}

/// The dimensionless set derived from physical inputs, with the intermediate values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Derivation {
    /// The inputs used.
    pub inputs: PhysicalInputs,
    /// K3 = F/X (N/m).
    pub k3_recomputed: f64,
    /// C3 = S / ∫₀¹ ẋ² dt (N·s/m).
    pub c3_recomputed: f64,
    /// ∫₀¹ ẋ² dt (m²/s).
    pub velocity_square_integral: f64,
    /// K3 used for the dimensionless set (N/m).
    pub k3: f64,
    /// C3 used (N·s/m).
    pub c3: f64,
    /// Natural frequency sqrt(K1/M1) (rad/s).
    pub omega_1: f64,
    /// The Eq 9 dimensionless set (ω and τ are left at the `paper` defaults).
    pub params: WheelRailParams,
    /// μk22 scaled consistently with the length scale under which b is the gap,
    /// K22·L²/K1 with L = √(δ1² + δ2²) (the L of b = δ2/L and of μkH; Eq 9 omits L²).
    pub mu_k22_consistent: f64,
    /// μk22 scaled by the gap itself, K22·D²/K1 with D = δ2 (Eq 9's printed x = X/D, under
    /// which the gap would be 1, not b).
    pub mu_k22_gap_scaled: f64,
    /// The Hertz contact and its dimensionless coefficients.
    pub hertz: HertzDerivation,
}

/// The Hertz contact of the physical inputs made dimensionless ([`super::hertz`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HertzDerivation {
    /// Hertz theory's constant for the radii and the elastic constants.
    pub theory: HertzConstant,
    /// C_H used (N/m^{3/2}): the theory's, or `c_h_given` with `rail = "given"`.
    pub c_h: f64,
    /// The length scale L = √(δ1² + δ2²) of the dimensionless displacements (m).
    pub length_scale: f64,
    /// The velocity scale V = L √(K1/M1) (m/s).
    pub velocity_scale: f64,
    /// μkH = C_H √L / K1.
    pub mu_kh: f64,
    /// α = α_HC V.
    pub hc_alpha: f64,
    /// μkH with the length scale D = δ2 of Eq 9's printed x = X/D instead, C_H √D / K1.
    pub mu_kh_gap_scale: f64,
    /// The load at which the stiffnesses are compared: the rail force F of §3 (N), the load
    /// at which the paper fits K3.
    pub load: f64,
    /// The Hertz approach (F/C_H)^{2/3} under that load (m).
    pub approach: f64,
    /// The linearised stiffness (3/2) C_H^{2/3} F^{1/3} at that load (N/m).
    pub linearised_stiffness: f64,
}

impl PhysicalInputs {
    /// The numeric inputs by the names the CLI (`--phys NAME=VALUE`) and Python spell them,
    /// in Table 2's order (the rail source, a name rather than a number, is apart).
    ///
    /// ```
    /// use wheelrail::model::PhysicalInputs;
    /// let p = PhysicalInputs::default();
    /// assert_eq!(p.numbers()[0], ("m1", p.m1));
    /// ```
    pub fn numbers(&self) -> [(&'static str, f64); 20] {
        [
            ("m1", self.m1),
            ("m2", self.m2),
            ("c1", self.c1),
            ("c2", self.c2),
            ("k1", self.k1),
            ("k21", self.k21),
            ("k22", self.k22),
            ("rail_force", self.rail_force),
            ("rail_displacement", self.rail_displacement),
            ("rail_loop_area", self.rail_loop_area),
            ("delta1", self.delta1),
            ("delta2", self.delta2),
            ("k3_given", self.k3_given),
            ("c3_given", self.c3_given),
            ("wheel_radius", self.wheel_radius),
            ("rail_radius", self.rail_radius),
            ("young_modulus", self.young_modulus),
            ("poisson", self.poisson),
            ("hunt_crossley_alpha", self.hunt_crossley_alpha),
            ("c_h_given", self.c_h_given),
        ]
    }

    /// Sets the numeric input `name` (one of [`PhysicalInputs::numbers`]); values are checked
    /// by [`PhysicalInputs::validate`].
    ///
    /// ```
    /// use wheelrail::model::PhysicalInputs;
    /// let mut p = PhysicalInputs::default();
    /// p.set_number("m1", 900.0).unwrap();
    /// assert_eq!(p.m1, 900.0);
    /// assert!(p.set_number("mass", 1.0).unwrap_err().to_string().contains("known: m1, m2"));
    /// ```
    pub fn set_number(&mut self, name: &str, value: f64) -> Result<(), UnknownName> {
        let slot = match name {
            "m1" => &mut self.m1,
            "m2" => &mut self.m2,
            "c1" => &mut self.c1,
            "c2" => &mut self.c2,
            "k1" => &mut self.k1,
            "k21" => &mut self.k21,
            "k22" => &mut self.k22,
            "rail_force" => &mut self.rail_force,
            "rail_displacement" => &mut self.rail_displacement,
            "rail_loop_area" => &mut self.rail_loop_area,
            "delta1" => &mut self.delta1,
            "delta2" => &mut self.delta2,
            "k3_given" => &mut self.k3_given,
            "c3_given" => &mut self.c3_given,
            "wheel_radius" => &mut self.wheel_radius,
            "rail_radius" => &mut self.rail_radius,
            "young_modulus" => &mut self.young_modulus,
            "poisson" => &mut self.poisson,
            "hunt_crossley_alpha" => &mut self.hunt_crossley_alpha,
            "c_h_given" => &mut self.c_h_given,
            _ => {
                return Err(UnknownName {
                    kind: "physical input",
                    name: name.to_string(),
                    known: self.numbers().iter().map(|(n, _)| n.to_string()).collect(),
                });
            }
        };
        *slot = value;
        Ok(())
    }

    /// Hertz per unit of dimensionless angular frequency: Eq 8's time is t = T·√(K1/M1)
    /// (Eq 9 made dimensionally consistent; the paper prints √(M1/K1)), so an angular
    /// frequency ω in dimensionless time is ω·√(K1/M1) rad/s, that is ω·√(K1/M1)/2π Hz. It
    /// labels the spectra in Hz beside ω; the speed axis keeps the paper's empirical
    /// mapping ([`super::SpeedMapping`]), which Eq 9 does not give.
    ///
    /// ```
    /// use wheelrail::model::PhysicalInputs;
    /// // Table 2: M1 = 950 kg, K1 = 2.4 MN/m, √(K1/M1) = 50.26 rad/s: 8.00 Hz per unit.
    /// let hz = PhysicalInputs::default().hertz_per_omega();
    /// assert!((hz - 7.9995).abs() < 1e-3, "{hz}");
    /// ```
    pub fn hertz_per_omega(&self) -> f64 {
        (self.k1 / self.m1).sqrt() / std::f64::consts::TAU
    }

    /// Checks every input: masses, stiffnesses, the rail inputs and depths must be > 0,
    /// dampings >= 0; the Hertz radii and E > 0, ν in [0, 0.5), α_HC and C_H >= 0.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.geometry().validate()?;
        for (name, v) in [
            ("m1", self.m1),
            ("m2", self.m2),
            ("k1", self.k1),
            ("rail_force", self.rail_force),
            ("rail_displacement", self.rail_displacement),
            ("rail_loop_area", self.rail_loop_area),
            ("delta1", self.delta1),
            ("delta2", self.delta2),
            ("c1", self.c1),
        ] {
            check_positive(name, v)?;
        }
        for (name, v) in [
            ("c2", self.c2),
            ("k21", self.k21),
            ("k22", self.k22),
            ("k3_given", self.k3_given),
            ("c3_given", self.c3_given),
            ("hunt_crossley_alpha", self.hunt_crossley_alpha),
            ("c_h_given", self.c_h_given),
        ] {
            crate::error::check_non_negative(name, v)?;
        }
        Ok(())
    }

    /// The wheel and rail geometry of the Hertz contact.
    pub fn geometry(&self) -> HertzGeometry {
        HertzGeometry {
            wheel_radius: self.wheel_radius,
            rail_radius: self.rail_radius,
            young_modulus: self.young_modulus,
            poisson: self.poisson,
        }
    }

    /// The Hertz contact made dimensionless by the scaling of Eq 8 ([`super::hertz`]).
    ///
    /// ```
    /// use wheelrail::model::PhysicalInputs;
    /// let h = PhysicalInputs::default().hertz().unwrap();
    /// // L = √(0.3² + 0.2²) mm; μkH = C_H √L / K1.
    /// assert!((h.length_scale - 0.13f64.sqrt() * 1e-3).abs() < 1e-15);
    /// assert!((h.mu_kh - h.c_h * h.length_scale.sqrt() / 2.4e6).abs() < 1e-9 * h.mu_kh);
    /// ```
    pub fn hertz(&self) -> Result<HertzDerivation, ParamError> {
        self.validate()?;
        let theory = self.geometry().constant()?;
        let c_h = match self.rail {
            RailSource::Given => self.c_h_given,
            RailSource::Printed | RailSource::Recomputed => theory.c_h,
        };
        let length = (self.delta1.powi(2) + self.delta2.powi(2)).sqrt() * 1e-3;
        let (mu_kh, hc_alpha) =
            hertz::dimensionless(c_h, self.hunt_crossley_alpha, length, self.k1, self.m1);
        let load = self.rail_force;
        Ok(HertzDerivation {
            theory,
            c_h,
            length_scale: length,
            velocity_scale: length * (self.k1 / self.m1).sqrt(),
            mu_kh,
            hc_alpha,
            mu_kh_gap_scale: c_h * (self.delta2 * 1e-3).sqrt() / self.k1,
            load,
            approach: hertz::approach(c_h, load),
            linearised_stiffness: hertz::linearised_stiffness(c_h, load),
        })
    }

    /// Applies Eq 9.
    ///
    /// ```
    /// use wheelrail::model::PhysicalInputs;
    /// let d = PhysicalInputs::default().derive().unwrap();
    /// assert!((d.params.mu_m - 680.0 / 950.0).abs() < 1e-12);
    /// assert!((d.params.b - 0.2 / 0.13f64.sqrt()).abs() < 1e-12);
    /// // μk22 = K22/K1 as Eq 9 prints it; scaled by L² (L = √(δ1² + δ2²) = 0.3606 mm, the
    /// // length under which b is the gap) and by D² (D = δ2).
    /// assert!((d.mu_k22_consistent - 2620.0 * 0.13e-6 / 2.4).abs() < 1e-12);
    /// assert!((d.mu_k22_gap_scaled - 2620.0 * 0.04e-6 / 2.4).abs() < 1e-12);
    /// ```
    pub fn derive(&self) -> Result<Derivation, ParamError> {
        self.validate()?;
        let k3_recomputed = self.rail_force / self.rail_displacement;
        let integral = rail_velocity_square_integral();
        let c3_recomputed = self.rail_loop_area / integral;
        let (k3, c3) = match self.rail {
            RailSource::Printed => (PRINTED_K3, PRINTED_C3),
            RailSource::Recomputed => (k3_recomputed, c3_recomputed),
            RailSource::Given => (self.k3_given, self.c3_given),
        };
        let base = WheelRailParams::paper();
        let hertz = self.hertz()?;
        let d = self.delta2 * 1e-3;
        let params = WheelRailParams {
            omega: base.omega,
            tau: base.tau,
            b: self.delta2 / (self.delta1.powi(2) + self.delta2.powi(2)).sqrt(),
            zeta: self.c1 / (2.0 * (self.k1 * self.m1).sqrt()),
            mu_m: self.m2 / self.m1,
            mu_c2: self.c2 / self.c1,
            mu_c3: c3 / self.c1,
            mu_k21: self.k21 / self.k1,
            mu_k22: self.k22 / self.k1,
            mu_k3: k3 / self.k1,
            p2: self.delta2 / (self.delta1 + self.delta2),
            restitution: base.restitution,
            forcing: base.forcing,
            mu_kh: hertz.mu_kh,
            hc_alpha: hertz.hc_alpha,
        };
        Ok(Derivation {
            inputs: *self,
            k3_recomputed,
            c3_recomputed,
            velocity_square_integral: integral,
            k3,
            c3,
            omega_1: (self.k1 / self.m1).sqrt(),
            params,
            mu_k22_consistent: self.k22 * hertz.length_scale * hertz.length_scale / self.k1,
            mu_k22_gap_scaled: self.k22 * d * d / self.k1,
            hertz,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form of ∫₀¹ ẋ² dt for ẋ = A cos t + B (t − 10), A = 2.3e-5, B = 2.08e-6:
    /// A²(1/2 + sin 2/4) + 2AB[(t−10) sin t + cos t]₀¹ + B²[(t−10)³/3]₀¹.
    #[test]
    fn velocity_square_integral_matches_closed_form() {
        let (a, b) = (2.3e-5f64, 2.08e-6f64);
        let cross = |t: f64| (t - 10.0) * t.sin() + t.cos();
        let exact = a * a * (0.5 + (2.0f64).sin() / 4.0)
            + 2.0 * a * b * (cross(1.0) - cross(0.0))
            + b * b * ((-9.0f64).powi(3) - (-10.0f64).powi(3)) / 3.0;
        let q = rail_velocity_square_integral();
        assert!((q - exact).abs() <= 1e-14 * exact, "{q} vs {exact}");
        // model.md: ≈ 6.98e-12 m²/s, so C3 ≈ 1.14e10 N·s/m.
        assert!((q - 6.98e-12).abs() < 0.01e-12);
    }

    #[test]
    fn table2_gives_model_md_values() {
        let d = PhysicalInputs::default().derive().unwrap();
        // model.md table: Eq 9 from Table 2.
        assert!((d.params.zeta - 0.2196).abs() < 5e-4);
        assert!((d.params.mu_c2 - 0.714).abs() < 5e-4);
        assert!((d.params.mu_c3 - 0.0395).abs() < 5e-4);
        assert!((d.params.mu_k21 - 0.9125).abs() < 1e-12);
        assert!((d.params.mu_k22 - 1091.67).abs() < 0.01);
        assert!((d.params.mu_k3 - 34125.0).abs() < 1e-6);
        assert!((d.params.p2 - 0.4).abs() < 1e-12);
        assert!((d.k3_recomputed - 8.819e10).abs() < 0.001e10);
        assert!((d.c3_recomputed - 1.144e10).abs() < 0.002e10);
    }

    #[test]
    fn rejects_nonpositive_mass() {
        let p = PhysicalInputs {
            m1: 0.0,
            ..Default::default()
        };
        let e = p.derive().unwrap_err();
        assert_eq!(e.name, "m1");
    }
}
