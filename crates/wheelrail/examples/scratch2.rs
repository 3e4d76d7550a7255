use wheelrail::integrate::{Observer, Segment};
use wheelrail::*;
struct Count {
    free: u64,
    contact: u64,
    tf: f64,
    tc: f64,
}
impl Observer<4, ContactMode> for Count {
    fn on_segment(&mut self, s: &Segment<'_, 4, ContactMode>) {
        match s.mode {
            ContactMode::Free => {
                self.free += 1;
                self.tf += s.t_end - s.t_start;
            }
            ContactMode::Contact => {
                self.contact += 1;
                self.tc += s.t_end - s.t_start;
            }
        }
    }
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method = args
        .get(1)
        .map(|s| Method::parse(s).unwrap())
        .unwrap_or(Method::Dp5);
    let rtol: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-9);
    let sys = WheelRail::new(WheelRailParams::paper(), ContactLaw::OneSided).unwrap();
    let mut opts = SolverOptions::default();
    opts.method = method;
    opts.tol.rtol = rtol;
    let mut s = Solver::new(&sys, 0.0, [0.0; 4], opts).unwrap();
    let t = WheelRailParams::paper().forcing_period();
    s.integrate_to(500.0 * t, &mut ()).unwrap();
    let st0 = s.stats();
    let mut c = Count {
        free: 0,
        contact: 0,
        tf: 0.0,
        tc: 0.0,
    };
    s.integrate_to(600.0 * t, &mut c).unwrap();
    let st = s.stats();
    println!(
        "per period: free segs {:.1} contact segs {:.1}; mean h free {:.3e} contact {:.3e}; rejected {:.2}, evals {:.1}",
        c.free as f64 / 100.0,
        c.contact as f64 / 100.0,
        c.tf / c.free as f64,
        c.tc / c.contact as f64,
        (st.rejected_steps - st0.rejected_steps) as f64 / 100.0,
        (st.rhs_evals - st0.rhs_evals) as f64 / 100.0
    );
}
