//! docs/model.md §3: the paper's model (profile_model = paper): seeded per-tooth deviations,
//! their statistics, and the off switch.
use geardyn::maths;
use geardyn::model::profile_deviation::{GradeTolerances, ProfileDeviations, ToothProfile, UniformStream};
use geardyn::model::{Parameters, ProfileModel};

fn paper(p: &Parameters) -> ProfileDeviations {
    ProfileDeviations::new(&p.clone().with_profile_model(ProfileModel::Paper)).expect("valid parameters")
}

fn teeth(g: &geardyn::model::gear_flanks::GearFlanks) -> &[ToothProfile] {
    g.paper().expect("the paper model's teeth")
}

#[test]
fn same_seed_same_gear_pair_other_seed_different() {
    let p = Parameters::set_a().with_seed(7);
    let (a, b) = (paper(&p), paper(&p));
    assert_eq!(a.pinion, b.pinion);
    assert_eq!(a.gear, b.gear);
    let c = paper(&p.clone().with_seed(8));
    assert_ne!(teeth(&a.pinion)[0], teeth(&c.pinion)[0]);
    assert_ne!(teeth(&a.gear)[48], teeth(&c.gear)[48]);
}

#[test]
fn uniform_stream_is_the_documented_map_of_chacha8() {
    // (x >> 11) * 2^-53 of ChaCha8 seeded by seed_from_u64: in [0, 1), and its mean and variance.
    let mut s = UniformStream::new(0);
    let v: Vec<f64> = (0..200_000).map(|_| s.uniform()).collect();
    assert!(v.iter().all(|&x| (0.0..1.0).contains(&x)));
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| maths::powi(x - mean, 2)).sum::<f64>() / v.len() as f64;
    assert!((mean - 0.5).abs() < 3e-3 && (var - 1.0 / 12.0).abs() < 1e-3, "{mean} {var}");
}

#[test]
fn draw_order_is_pinion_then_gear_per_tooth_fha_ff_n_phi_roughness() {
    let p = Parameters::set_a().with_seed(42);
    let d = paper(&p);
    let mut s = UniformStream::new(42);
    let cv = p.profile_scatter;
    let around = |u: f64, nominal: f64| nominal * (1.0 + 3f64.sqrt() * cv * (2.0 * u - 1.0));
    let nom = GradeTolerances::din3962(10);
    for t in teeth(&d.pinion) {
        assert_eq!(t.f_ha, around(s.uniform(), nom.f_ha));
        assert_eq!(t.f_f, around(s.uniform(), nom.f_f));
        assert_eq!(t.cycles, around(s.uniform(), 2.5));
        assert_eq!(t.phase, -std::f64::consts::PI + 2.0 * std::f64::consts::PI * s.uniform());
        for r in &t.roughness {
            assert_eq!(*r, 3f64.sqrt() * (2.0 * s.uniform() - 1.0));
        }
    }
    assert_eq!(teeth(&d.gear)[0].f_ha, around(s.uniform(), nom.f_ha));
}

#[test]
fn per_tooth_parameters_match_nominal_and_scatter() {
    // Many teeth: 40 seeds x (17 + 49) teeth at grade 10.
    let nom = GradeTolerances::din3962(10);
    let (mut fha, mut ff, mut n, mut phi, mut rough) = (vec![], vec![], vec![], vec![], vec![]);
    for seed in 0..40 {
        let d = paper(&Parameters::set_a().with_seed(seed));
        for t in teeth(&d.gear) {
            fha.push(t.f_ha / nom.f_ha);
            ff.push(t.f_f / nom.f_f);
            n.push(t.cycles / 3.5);
            phi.push(t.phase);
            rough.extend(t.roughness.iter().cloned());
        }
    }
    let stats = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (m, (v.iter().map(|x| maths::powi(x - m, 2)).sum::<f64>() / v.len() as f64).sqrt())
    };
    for (name, v) in [("f_Ha", &fha), ("f_f", &ff), ("n", &n)] {
        let (m, sd) = stats(v);
        assert!((m - 1.0).abs() < 0.01, "{name} mean/nominal {m}");
        assert!((sd - 0.10).abs() < 0.01, "{name} coefficient of variation {sd}");
        // Uniform: bounded by nominal x (1 +/- sqrt(3) x 0.10).
        assert!(v.iter().all(|x| (x - 1.0).abs() <= 3f64.sqrt() * 0.10 + 1e-12));
    }
    let (m, sd) = stats(&phi);
    assert!(m.abs() < 0.1 && (sd - std::f64::consts::PI / 3f64.sqrt()).abs() < 0.05);
    let (m, sd) = stats(&rough);
    assert!(m.abs() < 0.01 && (sd - 1.0).abs() < 0.01, "roughness unit sd {sd}");
    // The deviation itself: e(0) = f_f/2 sin(phi) + Err r(0); e(1) includes f_Ha.
    let d = paper(&Parameters::set_a());
    let t = &teeth(&d.pinion)[3];
    let e0 = 0.5 * t.f_f * maths::sin(t.phase) + t.err * t.roughness[0];
    assert!((t.deviation(0.0) - e0).abs() < 1e-18);
}

#[test]
fn profile_errors_off_gives_exactly_zero() {
    let mut p = Parameters::set_a();
    p.profile_errors = false;
    let d = paper(&p);
    for j in 0..17 {
        for k in 0..49 {
            for u in [0.0, 0.31, 0.5, 1.0] {
                assert_eq!(d.pair_error(j, u, k, 1.0 - u), 0.0);
            }
        }
    }
    let on = paper(&Parameters::set_a());
    assert!(on.pair_error(0, 0.5, 0, 0.5).abs() > 1e-7);
}

#[test]
fn better_grade_smaller_deviations() {
    let amp = |g: u32| {
        let d = paper(&Parameters::set_a().with_grade(g));
        (0..100).map(|i| d.pair_error(i % 17, i as f64 / 99.0, i % 49, 1.0 - i as f64 / 99.0).abs()).fold(0.0, f64::max)
    };
    assert!(amp(7) < amp(10) / 2.0);
}
