//! `wheelrail params`: the dimensionless set, its Eq 9 derivation from physical inputs, the
//! rail stiffness and damping recomputed beside the printed values, and speed ↔ ω.

use crate::config::ModelArgs;
use anyhow::{Result, anyhow, bail};
use serde_json::json;
use wheelrail::model::physical::{PRINTED_C3, PRINTED_K3};
use wheelrail::model::speed::{PAPER_SPEED_PAIRS, empirical_fit};
use wheelrail::model::{HertzDerivation, PhysicalInputs, RailSource, SpeedMapping};
use wheelrail::{Param, WheelRailParams};

/// Options of `wheelrail params`.
#[derive(Debug, Clone, clap::Args)]
pub struct ParamsArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Override a physical input of the Eq 9 derivation, e.g. `--phys m1=900`; repeatable.
    /// Names: m1, m2, c1, c2, k1, k21, k22, rail_force, rail_displacement, rail_loop_area,
    /// delta1, delta2, k3_given, c3_given, and of the Hertz contact wheel_radius, rail_radius,
    /// young_modulus, poisson, hunt_crossley_alpha, c_h_given.
    #[arg(long = "phys", value_name = "NAME=VALUE")]
    pub phys: Vec<String>,
    /// Where K3 and C3 come from in the derivation: printed (default), recomputed, given
    /// (given also takes C_H from c_h_given instead of Hertz theory).
    #[arg(long, value_name = "SOURCE")]
    pub rail: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

fn set_physical(p: &mut PhysicalInputs, text: &str) -> Result<()> {
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| anyhow!("`--phys {text}`: expected NAME=VALUE"))?;
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| anyhow!("`--phys {text}`: `{}` is not a number", value.trim()))?;
    p.set_number(name.trim(), v)?;
    Ok(())
}

/// Runs the command.
pub fn run(args: &ParamsArgs) -> Result<()> {
    // The dimensionless set, as `simulate` would resolve it.
    let resolved = crate::config::resolve(&args.model, &crate::config::RunArgs::default())?;
    let params = resolved.spec.params;
    let mut phys = PhysicalInputs::default();
    for s in &args.phys {
        set_physical(&mut phys, s)?;
    }
    if let Some(r) = &args.rail {
        phys.rail = match r.as_str() {
            "printed" => RailSource::Printed,
            "recomputed" => RailSource::Recomputed,
            "given" => RailSource::Given,
            other => bail!("unknown rail source `{other}`; known: printed, recomputed, given"),
        };
    }
    let d = phys.derive()?;
    let printed = WheelRailParams::paper();
    let (slope, worst) = empirical_fit();
    let speed_rows: Vec<serde_json::Value> = SpeedMapping::ALL
        .iter()
        .map(|m| {
            json!({
                "mapping": m.name(),
                "label": m.label(),
                "speed_kmh_at_omega": m.speed_from_omega(params.omega, phys.m1, phys.k1).ok(),
                "omega_at_250_kmh": m.omega_from_speed(250.0, phys.m1, phys.k1).ok(),
            })
        })
        .collect();
    let r_eq = params.equivalent_restitution();
    if args.json {
        let v = json!({
            "preset": resolved.preset,
            "params": params,
            "physical_inputs": phys,
            "derivation": d,
            "printed": {"k3": PRINTED_K3, "c3": PRINTED_C3, "params": printed},
            "speed": {"empirical_slope_kmh": slope, "empirical_worst_residual_kmh": worst,
                      "pairs": PAPER_SPEED_PAIRS, "mappings": speed_rows},
            "equivalent_restitution": r_eq,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("Dimensionless parameters (preset {}):", resolved.preset);
    for p in Param::ALL {
        println!(
            "  {:<12} = {:<12} {}",
            p.name(),
            params.get(p),
            p.description()
        );
    }
    println!("  forcing period 2π/ω = {:.6}", params.forcing_period());
    println!();
    println!("Eq 9 from physical inputs (Table 2 and §3 unless overridden with --phys):");
    println!(
        "  M1 = {} kg, M2 = {} kg, C1 = {} N·s/m, C2 = {} N·s/m, K1 = {} N/m, K21 = {} N/m, K22 = {} (Table 2 units)",
        phys.m1, phys.m2, phys.c1, phys.c2, phys.k1, phys.k21, phys.k22
    );
    println!("  δ1 = {} mm, δ2 = {} mm", phys.delta1, phys.delta2);
    let q = &d.params;
    let rows: [(&str, &str, f64, f64); 9] = [
        ("mu_m", "M2/M1", q.mu_m, printed.mu_m),
        ("zeta", "C1/(2 sqrt(K1 M1))", q.zeta, printed.zeta),
        ("mu_c2", "C2/C1", q.mu_c2, printed.mu_c2),
        ("mu_c3", "C3/C1", q.mu_c3, printed.mu_c3),
        ("mu_k21", "K21/K1", q.mu_k21, printed.mu_k21),
        ("mu_k22", "K22/K1", q.mu_k22, printed.mu_k22),
        ("mu_k3", "K3/K1", q.mu_k3, printed.mu_k3),
        ("p2", "δ2/(δ1+δ2)", q.p2, printed.p2),
        ("b", "δ2/sqrt(δ1²+δ2²)", q.b, printed.b),
    ];
    println!(
        "  {:<8} {:<20} {:>14} {:>14}",
        "name", "Eq 9", "derived", "printed §5"
    );
    for (name, formula, derived, pr) in rows {
        let mark = if ((derived - pr) / pr).abs() > 0.01 {
            "  ← differs"
        } else {
            ""
        };
        println!("  {name:<8} {formula:<20} {derived:>14.6} {pr:>14.6}{mark}");
    }
    println!(
        "  (K3, C3 used: {}; μk22 scaled consistently with x = X/L, L = √(δ1² + δ2²), the \
         length under which b is the gap and of μkH, would be K22·L²/K1 = {:.3e}; with Eq 9's \
         x = X/D, K22·D²/K1 = {:.3e})",
        phys.rail.name(),
        d.mu_k22_consistent,
        d.mu_k22_gap_scaled
    );
    println!();
    println!("Rail contact (§3):");
    println!(
        "  K3 = F/X = {:.4e} / {:.4e} = {:.4e} N/m   (printed {:.3e})",
        phys.rail_force, phys.rail_displacement, d.k3_recomputed, PRINTED_K3
    );
    println!(
        "  ∫₀¹ ẋ(t)² dt = {:.5e} m²/s  (x(t) of Eq 2, 20-point Gauss-Legendre)",
        d.velocity_square_integral
    );
    println!(
        "  C3 = S / ∫ẋ² dt = {:.5} / {:.5e} = {:.4e} N·s/m   (printed {})",
        phys.rail_loop_area, d.velocity_square_integral, d.c3_recomputed, PRINTED_C3
    );
    println!();
    print_hertz(&d.hertz, &params);
    println!();
    println!("Speed ↔ ω:");
    println!(
        "  empirical slope {slope:.3} km/h per unit ω, largest residual {worst:.2} km/h over {} printed pairs",
        PAPER_SPEED_PAIRS.len()
    );
    for m in SpeedMapping::ALL {
        println!(
            "  {:<15} ω = {} ↔ v = {:.2} km/h; v = 250 km/h ↔ ω = {:.5}",
            m.name(),
            params.omega,
            m.speed_from_omega(params.omega, phys.m1, phys.k1)?,
            m.omega_from_speed(250.0, phys.m1, phys.k1)?
        );
        println!("    {}", m.label());
    }
    println!();
    println!(
        "Rigid-law equivalent of the Kelvin-Voigt contact: r = exp(−πξ/√(1−ξ²)), ξ = ζμc3/√μk3 = {:.3e} → r = {:.7}",
        params.zeta * params.mu_c3 / params.mu_k3.sqrt(),
        r_eq
    );
    Ok(())
}

/// The Hertz contact of the `hertz` law: C_H from Hertz theory (or given), made
/// dimensionless, and its linearised stiffness beside the paper's K3.
fn print_hertz(h: &HertzDerivation, params: &WheelRailParams) {
    let t = &h.theory;
    println!("Hertz contact (the hertz law; Johnson, Contact Mechanics, §4.2):");
    println!(
        "  E* = E/(2(1−ν²)) = {:.4e} Pa, R_e = √(R_w R_r) = {:.4} m, ellipse b/a = {:.4} (e = {:.4})",
        t.contact_modulus, t.equivalent_radius, t.axis_ratio, t.eccentricity
    );
    println!(
        "  C_H (Hertz, elliptical) = {:.4e} N/m^1.5; equivalent sphere (4/3)E*√R_e = {:.4e} ({:+.3} %)",
        t.c_h,
        t.c_h_sphere,
        100.0 * (t.c_h_sphere / t.c_h - 1.0)
    );
    println!("  C_H used = {:.4e} N/m^1.5", h.c_h);
    println!(
        "  μkH = C_H·√L/K1 = {:.6} with L = √(δ1²+δ2²) = {:.4e} m (with L = D = δ2, Eq 9's x = X/D: {:.6}); in force: mu_kh = {}",
        h.mu_kh, h.length_scale, h.mu_kh_gap_scale, params.mu_kh
    );
    println!(
        "  α = α_HC·V = {:.6} with V = L√(K1/M1) = {:.4e} m/s; in force: hc_alpha = {}",
        h.hc_alpha, h.velocity_scale, params.hc_alpha
    );
    println!(
        "  at the load F = {:.4e} N of §3: approach (F/C_H)^(2/3) = {:.4e} m, linearised stiffness (3/2)C_H^(2/3)F^(1/3) = {:.4e} N/m (K3 printed {:.3e}, ratio {:.4})",
        h.load,
        h.approach,
        h.linearised_stiffness,
        PRINTED_K3,
        h.linearised_stiffness / PRINTED_K3
    );
}
