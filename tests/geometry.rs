//! docs/model.md §1: contact ratio of sets A and B, and the errors for impossible gear pairs.
use geardyn::maths;
use geardyn::model::{Geometry, Parameters};

#[test]
fn contact_ratio_of_sets_a_and_b() {
    let a = Geometry::new(&Parameters::set_a()).unwrap();
    let b = Geometry::new(&Parameters::set_b()).unwrap();
    assert!((a.contact_ratio - 1.633).abs() < 1e-3, "set A {}", a.contact_ratio);
    assert!((b.contact_ratio - 1.609).abs() < 1e-3, "set B {}", b.contact_ratio);
}

#[test]
fn contact_ratio_matches_the_textbook_formula() {
    // docs/model.md appendix A, written independently of Geometry: (sqrt(ra1^2-rb1^2)+sqrt(ra2^2-rb2^2)-a sin a)/(pi m cos a)
    let p = Parameters::set_a();
    let (m, al) = (p.module, p.pressure_angle);
    let r = |z: f64| (m * z / 2.0 + m, m * z / 2.0 * maths::cos(al));
    let ((ra1, rb1), (ra2, rb2)) = (r(17.0), r(49.0));
    let eps = ((ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - m * 33.0 * maths::sin(al))
        / (std::f64::consts::PI * m * maths::cos(al));
    let g = Geometry::new(&p).unwrap();
    assert!((g.contact_ratio - eps).abs() < 1e-12);
    // Roll distances of one contact point add to a sin(alpha) (docs/model.md §1).
    assert!((g.gear_roll(g.s_start) - g.gear.roll_distance(g.gear.tip)).abs() < 1e-15);
}

#[test]
fn twelve_tooth_pinion_is_rejected_for_interference() {
    let mut p = Parameters::set_a();
    p.pinion.teeth = 12;
    let e = Geometry::new(&p).unwrap_err();
    assert_eq!(e.name, "pinion.teeth");
    assert_eq!(e.value, "12");
    let msg = e.to_string();
    assert!(msg.contains("interference"), "{msg}");
    assert!(msg.contains("pinion.teeth = 12"), "{msg}");
    // The smallest allowed count is named, and it is indeed accepted.
    let min: u32 = e.allowed.trim_start_matches(">= ").split(' ').next().unwrap().parse().unwrap();
    p.pinion.teeth = min;
    assert!(Geometry::new(&p).is_ok());
    p.pinion.teeth = min - 1;
    assert!(Geometry::new(&p).is_err());
}

#[test]
fn contact_ratio_below_one_is_rejected() {
    let mut p = Parameters::set_a();
    p.addendum_coefficient = 0.5;
    p.dedendum_coefficient = 0.9;
    let e = Geometry::new(&p).unwrap_err();
    assert!(e.to_string().contains("contact ratio"), "{e}");
}

#[test]
fn out_of_range_parameters_name_value_and_range() {
    use geardyn::model::parameters::check_ranges;
    type Break = Box<dyn Fn(&mut Parameters)>;
    let cases: Vec<(&str, Break)> = vec![
        ("module", Box::new(|p| p.module = -1.0)),
        ("pinion.grade", Box::new(|p| p.pinion.grade = 13)),
        ("gear.teeth", Box::new(|p| p.gear.teeth = 3)),
        ("solver.step", Box::new(|p| p.solver_step = 0.0)),
        ("damping_ratio", Box::new(|p| p.damping_ratio = f64::NAN)),
        ("fault.tooth", Box::new(|p| p.fault_tooth = 49)),
    ];
    for (name, set) in cases {
        let mut p = Parameters::set_a();
        set(&mut p);
        let e = check_ranges(&p).unwrap_err();
        assert_eq!(e.name, name);
        let msg = e.to_string();
        assert!(msg.starts_with(name) && msg.contains("allowed"), "{msg}");
    }
    assert!(check_ranges(&Parameters::set_a()).is_ok());
    assert!(check_ranges(&Parameters::set_b()).is_ok());
}
