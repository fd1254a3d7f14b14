//! docs/model.md §4: the fault from exact involute geometry.
use geardyn::maths;
use geardyn::model::{Geometry, Parameters, ToothFault};

fn fault(d_mm: f64) -> ToothFault {
    let p = Parameters::set_a().with_fault(d_mm * 1e-3);
    let g = Geometry::new(&p).unwrap();
    ToothFault::new(&p, &g).unwrap().expect("a fault for d > 0")
}

#[test]
fn healthy_gear_has_no_fault() {
    let p = Parameters::set_a();
    assert!(ToothFault::new(&p, &Geometry::new(&p).unwrap()).unwrap().is_none());
}

#[test]
fn small_cut_matches_the_sagitta_formula() {
    // (d/2)^2/2 (1/rho_p + 1/rho_g), rho = roll distances at the pitch point (docs/model.md §4.2).
    let p = Parameters::set_a();
    let g = Geometry::new(&p).unwrap();
    let (rho_p, rho_g) = (g.pinion.roll_distance(g.pinion.pitch), g.gear.roll_distance(g.gear.pitch));
    let sagitta = |d: f64| maths::powi(d / 2.0, 2) / 2.0 * (1.0 / rho_p + 1.0 / rho_g);
    let peak = fault(1.5).peak_error();
    assert!((peak / sagitta(1.5e-3) - 1.0).abs() < 0.10, "peak {peak:e} vs sagitta {:e}", sagitta(1.5e-3));
    assert!((sagitta(1.5e-3) - 52e-6).abs() < 1e-6);
    // Smaller still, the formula becomes exact.
    let tiny = fault(0.4).peak_error();
    assert!((tiny / sagitta(0.4e-3) - 1.0).abs() < 0.02, "{tiny:e} vs {:e}", sagitta(0.4e-3));
}

#[test]
fn peak_duration_and_angle_excursion_grow_with_diameter() {
    let f: Vec<ToothFault> = [1.5, 2.5, 3.0, 3.5, 4.0].iter().map(|&d| fault(d)).collect();
    for w in f.windows(2) {
        assert!(w[1].peak_error() > w[0].peak_error());
        assert!(w[1].duration_roll() > w[0].duration_roll());
        assert!(w[1].angle_excursion() > w[0].angle_excursion());
    }
    // The error is never positive: a cut removes material.
    for x in &f {
        assert!(x.displacement_error.values().iter().all(|&e| e <= 0.0));
    }
}

#[test]
fn four_mm_cut_past_the_active_flank_works() {
    let p = Parameters::set_a().with_fault(4e-3);
    let g = Geometry::new(&p).unwrap();
    // The cut's lower end lies below the gear's start of active profile (arc length from the pitch point).
    let rb = g.gear.base;
    let t_pitch = maths::tan(p.pressure_angle);
    let t_low = (t_pitch * t_pitch - 2.0 * 2e-3 / rb).sqrt();
    assert!(rb * t_low < g.gear_roll(g.s_end), "the 4 mm cut must reach past the active flank");
    let f = ToothFault::new(&p, &g).unwrap().unwrap();
    let e = f.displacement_error.values();
    assert!(e.iter().all(|x| x.is_finite()));
    assert!(f.peak_error() > fault(3.5).peak_error());
    // The contact angle and the arm stay physical: the force line stays tangent to the pinion base circle.
    for (&psi, &arm) in f.contact_angle.values().iter().zip(f.gear_arm.values()) {
        assert!(psi > -0.2 && psi < 1.2, "psi {psi}");
        assert!((arm - (g.centre_distance * maths::cos(psi) - g.pinion.base)).abs() < 1e-15);
    }
}

#[test]
fn nominal_direction_outside_the_cut() {
    let f = fault(2.5);
    let alpha = 20f64.to_radians();
    for (&e, &psi) in f.displacement_error.values().iter().zip(f.contact_angle.values()) {
        if e == 0.0 {
            assert_eq!(psi, alpha);
        }
    }
}

#[test]
fn cut_through_the_tooth_is_rejected() {
    let mut p = Parameters::set_a().with_fault(9e-3);
    p.fault_depth_ratio = 0.5;
    let e = ToothFault::new(&p, &Geometry::new(&p).unwrap()).err().unwrap();
    assert_eq!(e.name, "fault.diameter");
    assert!(e.to_string().contains("allowed"));
}
