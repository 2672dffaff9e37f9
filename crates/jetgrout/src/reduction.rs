//! The reduced jet grouting model (`[reduction]` in a case file): a momentum-equivalent jet
//! and compressed time, so that a case written with the real Table 1 values runs in minutes.
//!
//! - **Jet factor** `F_j`: every nozzle is `F_j` times wider, its jet `F_j` times slower and
//!   its flow `F_j` times larger. The momentum flux ρQv is kept, and so is the product u0·d
//!   that sets a turbulent jet's far field (u_c = K u0 d/x, Rajaratnam 1976): beyond the
//!   reduced jet's potential core (x > K d F_j) its centreline velocity is the real jet's, and
//!   so is the analytical reach ([`crate::spray::Spray::reach_m`]). The slower jet allows a
//!   time step `F_j` times longer at the same Courant number.
//! - **Time factor** `F_t`: durations, the end time, frame intervals and nozzle switch times
//!   are `F_t` times shorter; vertical speeds and rotations `F_t` times faster. Paths (depths,
//!   revolutions per metre of lift) are kept. What is not kept is the dwell: each revolution
//!   delivers `F_t` times less impulse, and gravity and the ground's viscous flow run at their
//!   real rates. docs/verification-jet.md measures what this changes.
//!
//! With `F_j = F_t` the grout volume per metre of column is the real one; otherwise it is
//! `F_j/F_t` times the real one.

use crate::model::{Case, Reduction};

/// The reduced jet's dynamic pressure at the nozzle, ρv²/2, should exceed the ground's yield
/// value this many times: then its potential core is at most half the analytical reach
/// (reach = K d v √(ρ/2τy), core = K d), and the far field, where the reduction is exact,
/// does the cutting.
pub const MIN_DYNAMIC_PRESSURE_OVER_YIELD: f64 = 4.0;

impl Reduction {
    /// Applies the reduction to a case read with real values, and records it in
    /// `case.reduction`.
    pub fn apply(&self, case: &mut Case) {
        case.reduction = Some(*self);
        let (fj, ft) = (self.jet_factor, self.time_factor);
        case.end_time_s /= ft;
        case.vtk_every_s = case.vtk_every_s.map(|t| t / ft);
        case.csv_every_s = case.csv_every_s.map(|t| t / ft);
        for n in &mut case.nozzles {
            n.diameter_m *= fj;
            n.speed_m_per_s /= fj;
            n.flow_m3_per_s *= fj;
            n.start_s /= ft;
            n.end_s /= ft;
        }
        for b in &mut case.bodies {
            b.velocity_m_per_s.iter_mut().for_each(|v| *v *= ft);
            b.angular_velocity_rad_per_s *= ft;
        }
        for st in &mut case.stages {
            st.duration_s /= ft;
            st.vertical_speed_m_per_s *= ft;
            st.angular_velocity_rad_per_s *= ft;
            if let Some(sp) = &mut st.spray {
                sp.speed_m_per_s /= fj;
                sp.flow_m3_per_s *= fj;
            }
        }
    }

    /// The real jet of a reduced one: (diameter, speed).
    pub fn faithful_jet(&self, diameter_m: f64, speed_m_per_s: f64) -> (f64, f64) {
        (
            diameter_m / self.jet_factor,
            speed_m_per_s * self.jet_factor,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(reduction: &str) -> Case {
        let text = format!(
            r#"
dimension = 2
spacing = "20 mm"
end_time = "78 s"
[domain]
min = [-1, -1]
max = [1, 2]
[output]
vtk_every = "1 s"
[[region]]
kind = "fluid"
material = "ground-60kPa"
min = [-0.5, 0]
max = [0.5, 1.2]
[column]
ground = "ground-60kPa"
grout = ["cement-slurry"]
body = "rod"
rod_radius = "25 mm"
plane = "vertical"
[[body]]
name = "rod"
centre = [0, 0.5]
[[nozzle]]
material = "cement-slurry"
body = "rod"
position = [0.05, 0.5]
direction = [1, 0]
diameter = "3.5 mm"
pressure = "18 MPa"
[[stage]]
body = "rod"
duration = "58 s"
vertical_speed = "0.52 m/min"
material = "cement-slurry"
pressure = "18 MPa"
flow = 0.5425
{reduction}
"#
        );
        Case::from_toml(&text, "test").unwrap()
    }

    #[test]
    fn keeps_momentum_flux_paths_and_the_far_field() {
        let faithful = case("");
        let reduced = case("[reduction]\njet = 4\ntime = 10");
        assert_eq!(
            reduced.reduction,
            Some(Reduction {
                jet_factor: 4.0,
                time_factor: 10.0
            })
        );
        let (f, r) = (&faithful.stages[0], &reduced.stages[0]);
        let (fs, rs) = (f.spray.as_ref().unwrap(), r.spray.as_ref().unwrap());
        let momentum = |s: &crate::model::SpraySpec| s.flow_m3_per_s * s.speed_m_per_s;
        assert!((momentum(rs) / momentum(fs) - 1.0).abs() < 1e-12);
        assert!((rs.speed_m_per_s * 4.0 / fs.speed_m_per_s - 1.0).abs() < 1e-12);
        // The path is kept: the same lift and the same revolutions.
        let lift = |s: &crate::model::StageSpec| s.duration_s * s.vertical_speed_m_per_s;
        assert!((lift(r) / lift(f) - 1.0).abs() < 1e-12);
        assert!((reduced.end_time_s - 7.8).abs() < 1e-12);
        assert!((reduced.vtk_every_s.unwrap() - 0.1).abs() < 1e-12);
        // The analytical estimate is the real jet's.
        let e = |c: &Case| crate::soilcrete::estimate(c).unwrap().column_diameter_m;
        assert!((e(&reduced) / e(&faithful) - 1.0).abs() < 1e-12);
        let (fnz, rnz) = (&faithful.nozzles[0], &reduced.nozzles[0]);
        assert!(
            (rnz.diameter_m * rnz.speed_m_per_s / (fnz.diameter_m * fnz.speed_m_per_s) - 1.0).abs()
                < 1e-12
        );
    }

    #[test]
    fn warns_when_the_reduced_jet_is_too_slow_and_refuses_one_that_cannot_cut() {
        // 155 m/s slurry: ρv²/2 = 18 MPa; over 4 τy = 120 kPa up to F_j ≈ 12.2.
        // The library materials' surface tension, which the case does not set, draws none.
        let fast = case("[reduction]\njet = 10");
        assert!(fast.warnings.is_empty(), "{:?}", fast.warnings);
        let slow = case("[reduction]\njet = 15");
        assert!(
            slow.warnings.iter().any(|w| w.contains("reduction.jet")),
            "{:?}",
            slow.warnings
        );
        let err = Case::from_toml(
            &include_str!("../../../cases/jet-cutting-2d.toml")
                .replace("[column]", "[reduction]\njet = 30\n\n[column]"),
            "test",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("reduction.jet") && err.contains("cannot cut"),
            "{err}"
        );
        let bad = Case::from_toml(
            &include_str!("../../../cases/jet-cutting-2d.toml")
                .replace("[column]", "[reduction]\ntime = 0.5\n\n[column]"),
            "test",
        )
        .unwrap_err()
        .to_string();
        assert!(bad.contains("reduction.time"), "{bad}");
    }
}
