//! A vertical half-car model: one side of a vehicle, its car body and two bogie frames with
//! bounce and pitch, and four wheels, each with the one-sided Hertzian rail contact of the
//! built-in model's `hertz` law and each meeting the weld-joint forcing with the delay of its
//! axle: 10 degrees of freedom, a state of 20 components.
//!
//! **Why this model.** The paper's model (Eq 8) is the share of one wheel: half a wheelset
//! M1 under a quarter bogie M2, with the car body held still above the air spring. The half
//! car is the smallest vehicle that keeps every part of it (the primary suspension, the cubic
//! air spring as the secondary suspension, the rail contact) and adds what a vehicle has and
//! the paper's model cannot: the bogies' pitch, the car body's bounce and pitch, and the
//! phase lags between the four axles. With the car body held, the axles in phase and the
//! wheels alike, it is the paper's model again, exactly (the test
//! `crates/wheelrail/tests/model/vehicle.rs` checks it against [`crate::WheelRail`]), and
//! 20 components is one of the compiled sizes of the Python user systems.
//!
//! **Coordinates** (dimensionless as in Eq 8: x = X/L, t = T √(K1/M1), downward positive;
//! `q` in this order, the state interleaves each with its velocity,
//! `y = [q0, q0', q1, q1', …]`):
//! - `x1 … x4`: the wheels (half wheelsets, mass 1), front to rear;
//! - `z1, u1, z2, u2`: each bogie frame's bounce z and pitch written as the vertical
//!   displacement of its front axle point relative to its centre, u = l_t θ (semi-wheelbase
//!   l_t), so that the front axle point moves by z + u and the rear one by z − u;
//! - `zc, uc`: the car body's bounce and its pitch as the displacement at the front bogie's
//!   centre, uc = l_c φ (semi-distance of the bogie centres l_c).
//!
//! With these the mass matrix is diagonal: 1 for a wheel, 2μm for a bogie frame's side (two
//! quarter bogies of the paper), 2μm ρ_t for its pitch (ρ_t = I_t/(M_t l_t²), the pitch
//! inertia over mass times l_t²: J θ'' = Σ l_t F gives (J/l_t²) u'' = Σ F), μc for the car
//! body's side and μc ρ_c for its pitch.
//!
//! **Equations.** With the primary deflection r_j = x_j − (z_i ± u_i) of wheel j on bogie i
//! (+ for its front axle) and the air-spring deflection s_i = z_i − (zc ± uc) of bogie i (+
//! for the front bogie):
//!
//! ```text
//! x_j'' + 2ζ r_j' + r_j + f_H(x_j − b, x_j')             = F (1 − p2) sin ψ_j + g
//! 2μm z_i'' − Σ_j (2ζ r_j' + r_j) + A_i                   = F p2 Σ_j sin ψ_j + 2μm g
//! 2μm ρ_t u_i'' − Σ_j ±(2ζ r_j' + r_j)                     = F p2 Σ_j ± sin ψ_j
//! μc zc'' − Σ_i A_i = μc g,     μc ρ_c uc'' − Σ_i ±A_i = 0
//! A_i = 2 (μk21 s_i + μk22 s_i³ + 2ζ μc2 s_i')
//! ```
//!
//! (sums over the two wheels of bogie i, and the two bogies), where f_H is the Hertz force
//! with Hunt–Crossley damping of [`crate::model::hertz::HuntCrossley`] (zero while
//! x_j <= b), A_i is the force of the air spring and damper of the paper's Eq 8 carrying two
//! wheels' shares, F p2 sin ψ_j is the bogie's share of wheel j's joint force acting at its
//! axle, and g is the weight of unit mass in units of K1 L / M1 (zero in the paper's Eq 8,
//! whose rest state has the wheel hanging above the rail with the gap b).
//!
//! **The forcing phase of wheel j.** The joint force is sin(Ω T + τ) with Ω = 2π v/Λ for the
//! wavelength Λ of the excitation along the rail at speed v. Wheel j, a_j behind the first
//! axle, reaches each point of the rail a_j/v later, so its forcing is
//! sin(Ω (T − a_j/v) + τ) = sin(ωt + τ − 2π a_j/Λ): the delay 2π a_j/Λ does not depend on
//! the speed. The axle positions are a = (0, 2l_t, 2l_c, 2l_c + 2l_t). Under the paper's
//! empirical speed map v = a_v ω km/h (a_v ≈ 227.9, [`crate::model::speed::empirical_fit`])
//! and Table 2's K1 and M1, Λ = 2π (a_v/3.6) √(M1/K1) = 7.91 m ([`excitation_wavelength`]).
//!
//! **Parameters.** The wheel, the primary suspension, the air spring and the contact are the
//! paper's ([`WheelRailParams::paper`], the Hertz coefficients as the built-in `hertz` law
//! has them), with three changes that a vehicle on its rail needs:
//! - **gravity** g̃ = g M1/(K1 L) = 10.77 ([`standard_gravity`]): the paper's Eq 8 has no
//!   weight (its car body is held, so the wheel hangs above the rail with the gap b); a car
//!   body on its air springs has nothing but its weight and the rails to hold it, and
//!   without gravity the whole vehicle drifts off the rail (a rigid-body mode, a multiplier
//!   1). Each wheel then carries W = g̃ (1 + μm + μc/4) = 74.6 (K1 L = 865 N, so 65 kN);
//! - **damping** ζ = C1/(2√(K1 M1)) = 0.220 from Table 2 by Eq 9 (with the printed μc2, so
//!   C2/C1 of Table 2 too), not the printed 0.013, which leaves the car body's bounce and
//!   pitch on the air springs with a decay rate of about 0.0035 per unit time (a transient of
//!   thousands of forcing periods);
//! - **forcing** F = 70, a joint force amplitude of 70 K1 L = 61 kN, about the static wheel
//!   load, so that the wheels lose contact and impact the rail again over part of the ω
//!   range (the paper's F = 1 is 0.9 kN, which a loaded wheel never notices): **an
//!   assumption of this example**.
//!
//! The vehicle beyond the paper is from Table 1 of F. Huo and H. Dai, "Formulation of a
//! linearized model for vehicle-track interactions", *Shock and Vibration* 2019, 2015465 (a
//! Chinese high-speed passenger car): car body mass 34 500 kg and pitch inertia
//! 1 560 400 kg m², bogie mass 3500 kg and pitch inertia 1722 kg m², semi-distance of the
//! bogie centres l_c = 8.75 m and semi-wheelbase l_t = 1.25 m. Two are taken as ratios so that
//! they sit on the paper's own masses: ρ_t = 1722/(3500 · 1.25²) is applied to the paper's
//! bogie (2μm), and μc = (34 500/2)/950 is the car body's side over Table 2's M1 = 950 kg.
//! These two transfers are this implementation's assumptions.
//!
//! **Jacobian.** Closed form: the linear part is a matrix built once from the equations
//! above, and the air springs' cubic terms and the Hertz forces add their gradients.
//!
//! ```
//! use wheelrail::vehicle::{HalfCar, VehicleParams, STATE};
//! use wheelrail::PiecewiseSmooth;
//! let car = HalfCar::new(VehicleParams { gravity: 0.0, ..VehicleParams::default() }).unwrap();
//! let mut dy = [0.0; STATE];
//! car.rhs(0, 0.0, &[0.0; STATE], &mut dy);   // at rest, t = 0, no weight: only the forcing
//! assert_eq!(dy[1], 0.0);                    // wheel 1's forcing sin(τ) = 0
//! assert!(dy[3] != 0.0);                     // wheel 2's, sin(−2π · 2.5/Λ), is not
//! // Under its weight the car stands on its wheels, each carrying its share.
//! let car = HalfCar::new(VehicleParams::default()).unwrap();
//! let rest = car.static_equilibrium().unwrap();
//! let w = car.params().static_wheel_load();
//! assert!((car.wheel_force(0, &rest) - w).abs() < 1e-9 * w);
//! ```

use crate::error::{ParamError, check_finite, check_non_negative, check_positive};
use crate::model::hertz::HuntCrossley;
use crate::model::{Param, WheelRailParams};
use crate::system::{CrossingAction, CrossingDirection, Forced, ForcingPhase, PiecewiseSmooth};
use crate::tangent::TangentDim;
use std::f64::consts::TAU;
use std::fmt;

/// Number of wheels (and contact surfaces).
pub const WHEELS: usize = 4;
/// Degrees of freedom.
pub const DOF: usize = 10;
/// State components, 2 × [`DOF`].
pub const STATE: usize = 2 * DOF;

/// Index in `q` of bogie i's bounce (i = 0 front, 1 rear).
pub const fn bogie_bounce(i: usize) -> usize {
    WHEELS + 2 * i
}
/// Index in `q` of bogie i's pitch u_i.
pub const fn bogie_pitch(i: usize) -> usize {
    WHEELS + 2 * i + 1
}
/// Index in `q` of the car body's bounce.
pub const BODY_BOUNCE: usize = 8;
/// Index in `q` of the car body's pitch.
pub const BODY_PITCH: usize = 9;

/// The bogie of wheel j (0 front, 1 rear) and the sign of its axle (+1 front, −1 rear).
pub const fn wheel_place(j: usize) -> (usize, f64) {
    (j / 2, if j.is_multiple_of(2) { 1.0 } else { -1.0 })
}

/// The wavelength Λ (m) of the excitation along the rail implied by the paper's empirical
/// speed map v = a_v ω km/h with Table 2's M1 = 950 kg and K1 = 2.4 MN/m:
/// Λ = 2π v/Ω = 2π (a_v/3.6) √(M1/K1).
///
/// ```
/// let l = wheelrail::vehicle::excitation_wavelength();
/// assert!((l - 7.91).abs() < 0.01, "{l}");
/// ```
pub fn excitation_wavelength() -> f64 {
    let p = crate::model::PhysicalInputs::default();
    TAU * (crate::model::speed::empirical_fit().0 / 3.6) * (p.m1 / p.k1).sqrt()
}

/// The weight of unit mass in the units of Eq 8, g̃ = g M1/(K1 L), with g = 9.80665 m/s²,
/// Table 2's M1 and K1 and the length scale L = √(δ1² + δ2²) of the `hertz` law.
///
/// ```
/// let g = wheelrail::vehicle::standard_gravity();
/// assert!((g - 10.77).abs() < 0.01, "{g}");
/// ```
pub fn standard_gravity() -> f64 {
    let p = crate::model::PhysicalInputs::default();
    let length = (p.delta1.powi(2) + p.delta2.powi(2)).sqrt() * 1e-3;
    9.80665 * p.m1 / (p.k1 * length)
}

/// The parameters of the half car (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleParams {
    /// The wheel, primary suspension, air spring, contact and forcing: ω, τ, b, ζ, μm, μc2,
    /// μk21, μk22, p2, F, μkH and α (μc3, μk3 and r, of the other contact laws, are unused).
    pub wheel: WheelRailParams,
    /// ρ_t = I_t/(M_t l_t²): the bogie frame's pitch inertia over its mass times the
    /// semi-wheelbase squared.
    pub bogie_pitch_ratio: f64,
    /// μc: the car body's side (half its mass) over M1.
    pub body_mass: f64,
    /// ρ_c = I_c/(M_c l_c²): the car body's pitch inertia over its mass times the
    /// semi-distance of the bogie centres squared.
    pub body_pitch_ratio: f64,
    /// 2 l_t, the bogie wheelbase (m).
    pub wheelbase: f64,
    /// 2 l_c, the distance between the bogie centres (m).
    pub bogie_distance: f64,
    /// Λ, the wavelength of the excitation along the rail (m).
    pub wavelength: f64,
    /// g: the weight of unit mass in units of K1 L/M1 (0 in the paper's Eq 8).
    pub gravity: f64,
    /// Whether the car body is held still (the paper's assumption): its rows of the vector
    /// field are zero, so it stays where it starts.
    pub body_held: bool,
}

impl Default for VehicleParams {
    /// The paper's wheel and suspension under the car of Huo & Dai (2019), with gravity,
    /// Table 2's damping and a joint force of the order of the wheel load (module docs).
    fn default() -> Self {
        let phys = crate::model::PhysicalInputs::default();
        VehicleParams {
            wheel: WheelRailParams {
                zeta: phys.c1 / (2.0 * (phys.k1 * phys.m1).sqrt()),
                forcing: 70.0,
                ..WheelRailParams::paper()
            },
            bogie_pitch_ratio: 1722.0 / (3500.0 * 1.25 * 1.25),
            body_mass: 34_500.0 / 2.0 / 950.0,
            body_pitch_ratio: 1_560_400.0 / (34_500.0 * 8.75 * 8.75),
            wheelbase: 2.5,
            bogie_distance: 17.5,
            wavelength: excitation_wavelength(),
            gravity: standard_gravity(),
            body_held: false,
        }
    }
}

impl VehicleParams {
    /// Checks every value against its rule.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.wheel.validate()?;
        check_positive("bogie_pitch_ratio", self.bogie_pitch_ratio)?;
        check_positive("body_mass", self.body_mass)?;
        check_positive("body_pitch_ratio", self.body_pitch_ratio)?;
        check_non_negative("wheelbase", self.wheelbase)?;
        check_non_negative("bogie_distance", self.bogie_distance)?;
        check_positive("wavelength", self.wavelength)?;
        check_non_negative("gravity", self.gravity)?;
        if self.wheel.mu_kh <= 0.0 {
            return Err(ParamError::new(
                "mu_kh",
                self.wheel.mu_kh,
                "must be > 0 (the half car's wheels have the Hertz contact)",
            ));
        }
        Ok(())
    }

    /// The positions a_j of the axles behind the first (m): (0, 2l_t, 2l_c, 2l_c + 2l_t).
    pub fn axle_positions(&self) -> [f64; WHEELS] {
        let (w, d) = (self.wheelbase, self.bogie_distance);
        [0.0, w, d, d + w]
    }

    /// The phase delays 2π a_j/Λ of the wheels' forcing (rad).
    pub fn delays(&self) -> [f64; WHEELS] {
        self.axle_positions().map(|a| TAU * a / self.wavelength)
    }

    /// The static load of each wheel under gravity with the car body free, from statics
    /// alone (the vehicle is symmetric, so each bogie carries half the car body and each
    /// wheel half its bogie): W = g (1 + μm + μc/4). With the car body held the loads also
    /// depend on the air springs (the held body pushes back), so statics alone do not give
    /// them.
    pub fn static_wheel_load(&self) -> f64 {
        self.gravity * (1.0 + self.wheel.mu_m + self.body_mass / 4.0)
    }
}

/// The parameters a continuation or a sweep of the half car can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VehicleParam {
    /// ω.
    Omega,
    /// τ.
    Tau,
    /// b.
    B,
    /// ζ.
    Zeta,
    /// μk22.
    MuK22,
    /// F.
    Forcing,
    /// g.
    Gravity,
}

impl fmt::Display for VehicleParam {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VehicleParam::Omega => "omega",
            VehicleParam::Tau => "tau",
            VehicleParam::B => "b",
            VehicleParam::Zeta => "zeta",
            VehicleParam::MuK22 => "mu_k22",
            VehicleParam::Forcing => "forcing",
            VehicleParam::Gravity => "gravity",
        })
    }
}

impl VehicleParam {
    /// The built-in model's parameter of the same name, if any.
    fn wheel_param(self) -> Option<Param> {
        match self {
            VehicleParam::Omega => Some(Param::Omega),
            VehicleParam::Tau => Some(Param::Tau),
            VehicleParam::B => Some(Param::B),
            VehicleParam::Zeta => Some(Param::Zeta),
            VehicleParam::MuK22 => Some(Param::MuK22),
            VehicleParam::Forcing => Some(Param::Forcing),
            VehicleParam::Gravity => None,
        }
    }
}

/// The half car (module docs). The mode is the bit mask of the wheels in contact (bit j:
/// x_j > b); surface j is x_j − b.
#[derive(Debug, Clone, PartialEq)]
pub struct HalfCar {
    params: VehicleParams,
    /// M⁻¹K and M⁻¹C of the linear part: acceleration_k = −Σ_l (stiff_kl q_l + damp_kl q_l').
    stiff: [[f64; DOF]; DOF],
    damp: [[f64; DOF]; DOF],
    /// M⁻¹ times the generalised force of wheel j's forcing, per unit sin ψ_j.
    forcing: [[f64; DOF]; WHEELS],
    /// The air springs' deflections s_i = w_i · q and M⁻¹ w_i 2μk22 (their cubic terms).
    air: [[f64; DOF]; 2],
    air_cubic: [[f64; DOF]; 2],
    /// The weight's accelerations (g on the bounce coordinates).
    gravity: [f64; DOF],
    delays: [f64; WHEELS],
    hertz: HuntCrossley,
}

impl HalfCar {
    /// A checked model.
    pub fn new(params: VehicleParams) -> Result<Self, ParamError> {
        params.validate()?;
        let p = &params.wheel;
        let two_zeta = 2.0 * p.zeta;
        let mut mass = [0.0; DOF];
        for m in mass.iter_mut().take(WHEELS) {
            *m = 1.0;
        }
        for i in 0..2 {
            mass[bogie_bounce(i)] = 2.0 * p.mu_m;
            mass[bogie_pitch(i)] = 2.0 * p.mu_m * params.bogie_pitch_ratio;
        }
        mass[BODY_BOUNCE] = params.body_mass;
        mass[BODY_PITCH] = params.body_mass * params.body_pitch_ratio;
        let (mut k, mut c) = ([[0.0; DOF]; DOF], [[0.0; DOF]; DOF]);
        // A spring-damper on the deflection r = w · q adds k w wᵀ and c w wᵀ.
        let mut connect = |w: &[f64; DOF], stiffness: f64, damping: f64| {
            for a in 0..DOF {
                for b in 0..DOF {
                    k[a][b] += stiffness * w[a] * w[b];
                    c[a][b] += damping * w[a] * w[b];
                }
            }
        };
        let mut forcing = [[0.0; DOF]; WHEELS];
        for (j, f) in forcing.iter_mut().enumerate() {
            let (i, sign) = wheel_place(j);
            let mut w = [0.0; DOF];
            w[j] = 1.0;
            w[bogie_bounce(i)] = -1.0;
            w[bogie_pitch(i)] = -sign;
            connect(&w, 1.0, two_zeta);
            f[j] = p.forcing * (1.0 - p.p2);
            f[bogie_bounce(i)] = p.forcing * p.p2;
            f[bogie_pitch(i)] = p.forcing * p.p2 * sign;
        }
        let mut air = [[0.0; DOF]; 2];
        for (i, w) in air.iter_mut().enumerate() {
            let sign = if i == 0 { 1.0 } else { -1.0 };
            w[bogie_bounce(i)] = 1.0;
            w[BODY_BOUNCE] = -1.0;
            w[BODY_PITCH] = -sign;
            connect(w, 2.0 * p.mu_k21, 2.0 * two_zeta * p.mu_c2);
        }
        let mut gravity = [0.0; DOF];
        for idx in [0, 1, 2, 3, bogie_bounce(0), bogie_bounce(1), BODY_BOUNCE] {
            gravity[idx] = params.gravity;
        }
        let mut air_cubic = [[0.0; DOF]; 2];
        for (cubic, w) in air_cubic.iter_mut().zip(&air) {
            for a in 0..DOF {
                cubic[a] = 2.0 * p.mu_k22 * w[a] / mass[a];
            }
        }
        for a in 0..DOF {
            for b in 0..DOF {
                k[a][b] /= mass[a];
                c[a][b] /= mass[a];
            }
            for f in forcing.iter_mut() {
                f[a] /= mass[a];
            }
        }
        if params.body_held {
            for row in [BODY_BOUNCE, BODY_PITCH] {
                k[row] = [0.0; DOF];
                c[row] = [0.0; DOF];
                gravity[row] = 0.0;
                for f in forcing.iter_mut() {
                    f[row] = 0.0;
                }
                for cubic in air_cubic.iter_mut() {
                    cubic[row] = 0.0;
                }
            }
        }
        Ok(HalfCar {
            params,
            stiff: k,
            damp: c,
            forcing,
            air,
            air_cubic,
            gravity,
            delays: params.delays(),
            hertz: HuntCrossley {
                k: p.mu_kh,
                alpha: p.hc_alpha,
            },
        })
    }

    /// The parameters.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The rail force on wheel j, f_H(x_j − b, x_j') (zero out of contact).
    pub fn wheel_force(&self, j: usize, y: &[f64; STATE]) -> f64 {
        self.hertz
            .force(y[2 * j] - self.params.wheel.b, y[2 * j + 1])
    }

    /// The rail forces of the four wheels.
    pub fn wheel_forces(&self, y: &[f64; STATE]) -> [f64; WHEELS] {
        std::array::from_fn(|j| self.wheel_force(j, y))
    }

    /// The static equilibrium under gravity without forcing, in closed form: every wheel
    /// at x = b + (W/μkH)^{2/3} (W: [`VehicleParams::static_wheel_load`]), each bogie above
    /// it by the primary deflection the bogie and the car body weigh on it, the car body
    /// above the bogies by the air spring's deflection under half its weight (the root of
    /// 2μk21 s + 2μk22 s³ = −μc g/2, by Newton's method), no pitch and no velocity.
    /// `None` without gravity (no load to stand on) or with the car body held.
    pub fn static_equilibrium(&self) -> Option<[f64; STATE]> {
        let vp = &self.params;
        let p = &vp.wheel;
        let load = vp.static_wheel_load();
        if load <= 0.0 || vp.body_held {
            return None;
        }
        let x = p.b + (load / p.mu_kh).powf(2.0 / 3.0);
        // Wheel: r + f_H = g, with f_H = W: r = g − W.
        let z = x - (vp.gravity - load);
        let mut q = [0.0; DOF];
        for qj in q.iter_mut().take(WHEELS) {
            *qj = x;
        }
        q[bogie_bounce(0)] = z;
        q[bogie_bounce(1)] = z;
        let target = -vp.body_mass * vp.gravity / 2.0;
        let mut s = 0.0f64;
        for _ in 0..100 {
            let r = 2.0 * p.mu_k21 * s + 2.0 * p.mu_k22 * s.powi(3) - target;
            let d = 2.0 * p.mu_k21 + 6.0 * p.mu_k22 * s * s;
            let step = r / d;
            s -= step;
            if step.abs() <= 1e-16 * s.abs().max(1e-300) {
                break;
            }
        }
        q[BODY_BOUNCE] = z - s;
        let mut y = [0.0; STATE];
        for (k, v) in q.iter().enumerate() {
            y[2 * k] = *v;
        }
        Some(y)
    }

    /// Checks that a start state is finite.
    pub fn check_initial_state(&self, y: &[f64; STATE]) -> Result<(), ParamError> {
        for (i, v) in y.iter().enumerate() {
            check_finite(&format!("initial y{i}"), *v)?;
        }
        Ok(())
    }

    /// The forcing phase ωt + τ reduced to [0, 2π).
    pub fn phase(&self, t: f64) -> f64 {
        let p = &self.params.wheel;
        (p.omega * t + p.tau).rem_euclid(TAU)
    }
}

impl PiecewiseSmooth<STATE> for HalfCar {
    type Mode = u8;

    fn initial_mode(&self, _t: f64, y: &[f64; STATE]) -> u8 {
        let b = self.params.wheel.b;
        (0..WHEELS)
            .filter(|&j| y[2 * j] > b || (y[2 * j] == b && y[2 * j + 1] > 0.0))
            .fold(0, |m, j| m | (1 << j))
    }

    fn rhs(&self, _mode: u8, t: f64, y: &[f64; STATE], dy: &mut [f64; STATE]) {
        let p = &self.params.wheel;
        let arg = p.omega * t + p.tau;
        let sines: [f64; WHEELS] = std::array::from_fn(|j| (arg - self.delays[j]).sin());
        let s: [f64; 2] =
            std::array::from_fn(|i| (0..DOF).map(|l| self.air[i][l] * y[2 * l]).sum::<f64>());
        for k in 0..DOF {
            let mut a = self.gravity[k];
            for l in 0..DOF {
                a -= self.stiff[k][l] * y[2 * l] + self.damp[k][l] * y[2 * l + 1];
            }
            for (f, sn) in self.forcing.iter().zip(&sines) {
                a += f[k] * sn;
            }
            for (cubic, si) in self.air_cubic.iter().zip(&s) {
                a -= cubic[k] * si * si * si;
            }
            if k < WHEELS {
                a -= self.wheel_force(k, y);
            }
            dy[2 * k] = y[2 * k + 1];
            dy[2 * k + 1] = a;
        }
    }

    fn surface_count(&self) -> usize {
        WHEELS
    }

    fn surface_value(&self, k: usize, _t: f64, y: &[f64; STATE]) -> f64 {
        y[2 * k] - self.params.wheel.b
    }

    fn surface_rate(&self, k: usize, _t: f64, _y: &[f64; STATE], dy: &[f64; STATE]) -> f64 {
        dy[2 * k]
    }

    fn on_crossing(
        &self,
        k: usize,
        direction: CrossingDirection,
        mode: u8,
        _t: f64,
        _y: &[f64; STATE],
    ) -> CrossingAction<u8, STATE> {
        CrossingAction::Switch(match direction {
            CrossingDirection::Rising => mode | (1 << k),
            CrossingDirection::Falling => mode & !(1 << k),
        })
    }

    /// The closed form: the linear part, the air springs' −M⁻¹ w 6μk22 s² wᵀ and the Hertz
    /// force's −(∂f/∂δ, ∂f/∂x') on each wheel's row.
    fn jacobian(&self, _mode: u8, _t: f64, y: &[f64; STATE], jac: &mut [[f64; STATE]; STATE]) {
        *jac = [[0.0; STATE]; STATE];
        let s: [f64; 2] =
            std::array::from_fn(|i| (0..DOF).map(|l| self.air[i][l] * y[2 * l]).sum::<f64>());
        for k in 0..DOF {
            jac[2 * k][2 * k + 1] = 1.0;
            let row = &mut jac[2 * k + 1];
            for l in 0..DOF {
                row[2 * l] = -self.stiff[k][l];
                row[2 * l + 1] = -self.damp[k][l];
                for (i, cubic) in self.air_cubic.iter().enumerate() {
                    row[2 * l] -= 3.0 * cubic[k] * s[i] * s[i] * self.air[i][l];
                }
            }
            if k < WHEELS {
                let (d_delta, d_rate) = self
                    .hertz
                    .gradient(y[2 * k] - self.params.wheel.b, y[2 * k + 1]);
                row[2 * k] -= d_delta;
                row[2 * k + 1] -= d_rate;
            }
        }
    }

    /// The Hertz force is zero at x_j = b: the field is continuous across every surface.
    fn continuous_switch(&self, _k: usize) -> bool {
        true
    }

    fn surface_gradient(
        &self,
        k: usize,
        _t: f64,
        _y: &[f64; STATE],
    ) -> crate::system::SurfaceGradient<STATE> {
        let mut dy = [0.0; STATE];
        dy[2 * k] = 1.0;
        crate::system::SurfaceGradient { dy, dt: 0.0 }
    }

    fn reset_jacobian(
        &self,
        _k: usize,
        _direction: CrossingDirection,
        _mode: u8,
        _t: f64,
        _y: &[f64; STATE],
    ) -> Option<crate::system::ResetJacobian<STATE>> {
        None
    }
}

impl Forced<STATE> for HalfCar {
    type Param = VehicleParam;

    fn forcing(&self) -> ForcingPhase {
        ForcingPhase {
            omega: self.params.wheel.omega,
            tau: self.params.wheel.tau,
        }
    }

    fn param(&self, p: VehicleParam) -> f64 {
        match p.wheel_param() {
            Some(w) => self.params.wheel.get(w),
            None => self.params.gravity,
        }
    }

    fn with_param(&self, p: VehicleParam, value: f64) -> Result<Self, ParamError> {
        let mut params = self.params;
        match p.wheel_param() {
            Some(w) => params.wheel.set(w, value)?,
            None => {
                check_non_negative("gravity", value)?;
                params.gravity = value;
            }
        }
        HalfCar::new(params)
    }

    /// Wheel 1's rising crossings: the impacts of the first wheel.
    fn impact_section(&self) -> Option<(usize, CrossingDirection)> {
        Some((0, CrossingDirection::Rising))
    }

    fn forcing_param_derivative(&self, p: VehicleParam) -> (f64, f64) {
        match p {
            VehicleParam::Omega => (1.0, 0.0),
            VehicleParam::Tau => (0.0, 1.0),
            _ => (0.0, 0.0),
        }
    }
}

/// The trace is constant within a mode only without the Hunt–Crossley damping (α = 0);
/// x_k' = v_k are kinematic rows.
impl TangentDim<STATE, { STATE * (STATE + 2) }> for HalfCar {
    const MODE_CONSTANT_TRACE: bool = true;
    const KINEMATIC_ROWS: &'static [(usize, usize)] = &[
        (0, 1),
        (2, 3),
        (4, 5),
        (6, 7),
        (8, 9),
        (10, 11),
        (12, 13),
        (14, 15),
        (16, 17),
        (18, 19),
    ];

    fn constant_trace(&self) -> bool {
        self.params.wheel.hc_alpha == 0.0
    }
}
