//! docs/model.md §3.1: gears as manufactured classify as exactly their grade; the inspection
//! classifies gears of known deviations as a hand computation does; gear files round-trip bit
//! for bit and bad ones are refused with their line.
use geardyn::diagnostics::ensemble::map_parallel;
use geardyn::maths;
use geardyn::model::as_manufactured::DeviationLevel;
use geardyn::model::gear_flanks::{FlankFrame, GearFlanks, EVALUATION_RANGE};
use geardyn::model::measured_gear::{write_gear_file, MeasuredGear, HEADER};
use geardyn::model::profile_deviation::{table_points, ProfileDeviations};
use geardyn::model::tolerances::FlankTolerances;
use geardyn::model::{Geometry, Inputs, Parameters, ProfileModel, Simulation};

/// The classes of both gears of a pair, as their inspection gives them; the class the model
/// publishes (from the draw's inspection scaled by the level) must be the same.
fn classes(p: &Parameters) -> (Option<u32>, Option<u32>) {
    let d = ProfileDeviations::new(p).unwrap();
    let inspected = (d.inspection(true).class(&d.pinion_frame), d.inspection(false).class(&d.gear_frame));
    assert_eq!((d.inspected_class(true), d.inspected_class(false)), inspected, "seed {}, grade {}", p.seed, p.pinion.grade);
    inspected
}

#[test]
fn a_drawn_gears_inspection_is_its_draws_scaled_by_the_level() {
    // Homogeneity of degree one, on which the published class rests: every value of a second
    // inspection, the gear's, each tooth's and the single-flank trace, equals the draw's at level
    // 1 times the level, to rounding (relative to the gear's value of that element, since a
    // tooth's or the trace's can be near zero). Both sets, uniform and top levels, with and
    // without pitch.
    let cases = (0..20u64).map(|seed| {
        let set = if seed < 10 { Parameters::set_a() } else { Parameters::set_b() };
        let mut p = set.with_grade(5 + (seed % 7) as u32).with_seed(seed);
        // Top at seeds 1, 5, 9, ..., pitch off at 2, 6, 10, ..., both at 3, 7, 11, ...
        p.deviation_level = if seed % 4 % 2 == 1 { DeviationLevel::Top } else { DeviationLevel::Uniform };
        p.pitch_deviations = seed % 4 < 2;
        p
    });
    for p in cases {
        let seed = p.seed;
        let d = ProfileDeviations::new(&p).unwrap();
        for g in [&d.pinion, &d.gear] {
            let GearFlanks::AsManufactured(g) = g else { panic!("the sets' gears are drawn as manufactured") };
            let (a, b) = (g.inspection(), g.unit_inspection().scaled(g.level));
            // Far enough from 1 that a value left unscaled fails the 1e-12 below.
            assert!(g.level > 0.0 && (g.level - 1.0).abs() > 1e-6, "seed {seed}: level {}", g.level);
            let close = |name: &str, x: f64, y: f64, scale: f64| {
                assert!((x - y).abs() <= 1e-12 * scale, "seed {seed}, {name}: inspected {x:e}, scaled {y:e} (scale {scale:e})")
            };
            let gear = |name: &str, x: f64, y: f64| close(name, x, y, x.abs().max(y.abs()));
            gear("F_alpha", a.profile_total, b.profile_total);
            gear("f_f_alpha", a.profile_form, b.profile_form);
            gear("f_H_alpha", a.profile_slope, b.profile_slope);
            close("f_H_alpha,m", a.profile_slope_mean, b.profile_slope_mean, a.profile_slope);
            gear("f_p", a.single_pitch, b.single_pitch);
            gear("F_p", a.cumulative_pitch, b.cumulative_pitch);
            gear("F_r", a.runout.unwrap(), b.runout.unwrap());
            gear("F_is", a.composite_total, b.composite_total);
            gear("f_is", a.composite_tooth, b.composite_tooth);
            assert_eq!((a.teeth.len(), a.composite_trace.len()), (b.teeth.len(), b.composite_trace.len()), "seed {seed}");
            for (k, (x, y)) in a.teeth.iter().zip(&b.teeth).enumerate() {
                close(&format!("tooth {k} F_alpha"), x.profile_total, y.profile_total, a.profile_total);
                close(&format!("tooth {k} f_f_alpha"), x.profile_form, y.profile_form, a.profile_form);
                close(&format!("tooth {k} f_H_alpha"), x.profile_slope, y.profile_slope, a.profile_slope);
                close(&format!("tooth {k} F_p,k"), x.cumulative_pitch, y.cumulative_pitch, a.cumulative_pitch);
                close(&format!("tooth {k} f_p,k"), x.single_pitch, y.single_pitch, a.single_pitch);
            }
            for (i, (x, y)) in a.composite_trace.iter().zip(&b.composite_trace).enumerate() {
                close(&format!("single-flank trace {i}"), *x, *y, a.composite_total);
            }
        }
    }
}

/// The tables and the inspection sample every tooth at shared u with the parts common to the
/// teeth computed once: the values are the pointwise deviation's and profile trace's, bit for
/// bit (a measured-gear file written from the one is read back as the other).
#[test]
fn a_drawn_gear_sampled_at_shared_points_gives_its_pointwise_deviations() {
    let mut straight = Parameters::set_b().with_seed(6);
    straight.roughness_spline = false;
    for p in [Parameters::set_a().with_seed(3), Parameters::set_b().with_grade(9).with_seed(4), straight] {
        let mut d = ProfileDeviations::new(&p).unwrap();
        // A tooth whose roughness has other points than the others' (the fields are public)
        // takes its own spline intervals: the sampled path's fallback.
        if let GearFlanks::AsManufactured(g) = &mut d.gear {
            let t = &mut g.teeth[2];
            t.roughness.truncate(17);
            t.curvature =
                if p.roughness_spline { geardyn::model::profile_deviation::natural_spline_curvature(&t.roughness) } else { vec![] };
        }
        for (pinion, g) in [(true, &d.pinion), (false, &d.gear)] {
            let GearFlanks::AsManufactured(g) = g else { panic!("the sets' gears are drawn as manufactured") };
            let u: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).chain([-0.1, g.frame.reference_u, 1.3]).collect();
            for (k, row) in g.sample(&u).iter().enumerate() {
                for (&u, &v) in u.iter().zip(row) {
                    assert_eq!(v.to_bits(), g.deviation(k, u).to_bits(), "tooth {k} at u = {u}");
                    // The profile trace is the deviation less the position.
                    let position = maths::cos(g.frame.pressure_angle) * g.cumulative_pitch(k);
                    assert_eq!((g.profile(k, u) + position).to_bits(), v.to_bits(), "tooth {k} at u = {u}");
                }
            }
            // The mesh's table holds the same values at its nodes.
            let values = d.table(pinion, 0).values();
            let nodes = geardyn::model::table::nodes(0.0, 1.0, values.len());
            for (i, (&v, u)) in values.iter().zip(nodes).enumerate() {
                assert_eq!(v.to_bits(), g.deviation(0, u).to_bits(), "node {i}");
            }
        }
    }
}

/// Each term of a drawn tooth's profile against its formula written out (docs/model.md §3.1),
/// independently of the model's arrangement of it: a gear with only its eccentricity gives
/// e (sin(theta_k(u) + psi) - sin(theta_k(u0) + psi)) times the level, one with only a slope
/// the line through zero at the reference circle, one with only its roughness the natural
/// spline through the points less its value there.
#[test]
fn a_drawn_tooths_profile_is_its_terms_formulas() {
    let d = ProfileDeviations::new(&Parameters::set_a().with_seed(8)).unwrap();
    let GearFlanks::AsManufactured(drawn) = &d.gear else { panic!("drawn as manufactured") };
    let u0 = drawn.frame.reference_u;
    let only = |f: &dyn Fn(&mut geardyn::model::as_manufactured::ManufacturedGear)| {
        let mut g = drawn.clone();
        g.eccentricity = 0.0;
        for t in &mut g.teeth {
            (t.slope, t.form) = (0.0, 0.0);
        }
        g.roughness = 0.0;
        f(&mut g);
        g
    };
    let ecc = only(&|g| g.eccentricity = drawn.eccentricity);
    let slope = only(&|g| g.teeth[5].slope = drawn.teeth[5].slope);
    let rough = only(&|g| g.roughness = drawn.roughness);
    let e = drawn.eccentricity * drawn.level;
    assert!(e > 1e-7, "the drawn gear is eccentric ({e:e} m)");
    for i in 0..=100 {
        let u = i as f64 / 100.0;
        for k in [0, 5, 31, 48] {
            let by_sine = |u| maths::sin(drawn.frame.rotation(k, u) + drawn.eccentricity_phase);
            let want = e * (by_sine(u) - by_sine(u0));
            assert!(
                (ecc.profile(k, u) - want).abs() <= 1e-13 * e,
                "eccentricity, tooth {k} at u = {u}: {:e} against {want:e}",
                ecc.profile(k, u)
            );
            let t = &drawn.teeth[k];
            let spline = |u| geardyn::model::profile_deviation::spline_at(&t.roughness, &t.curvature, u);
            let want = drawn.level * drawn.roughness * (spline(u) - spline(u0));
            assert!((rough.profile(k, u) - want).abs() <= 1e-13 * drawn.roughness, "roughness, tooth {k} at u = {u}");
        }
        let want = drawn.level * drawn.teeth[5].slope * (u - u0) / EVALUATION_RANGE;
        assert!((slope.profile(5, u) - want).abs() <= 1e-15 * drawn.teeth[5].slope.abs(), "slope at u = {u}");
    }
}

#[test]
fn every_gear_drawn_as_manufactured_classifies_as_exactly_its_grade() {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    for (name, set) in [("A", Parameters::set_a()), ("B", Parameters::set_b())] {
        for grade in [4, 6, 8, 10, 12] {
            let pairs: Vec<Parameters> = (0..200).map(|seed| set.clone().with_grade(grade).with_seed(seed)).collect();
            let got = map_parallel(&pairs, threads, classes);
            for (seed, (pinion, gear)) in got.iter().enumerate() {
                assert_eq!(*pinion, Some(grade), "set {name}, grade {grade}, seed {seed}: the pinion classifies as {pinion:?}");
                assert_eq!(*gear, Some(grade), "set {name}, grade {grade}, seed {seed}: the gear classifies as {gear:?}");
            }
        }
    }
    // Every grade, fewer seeds: grade 1 takes its window from the class-0 formulas.
    for grade in 1..=12 {
        let pairs: Vec<Parameters> = (0..20).map(|seed| Parameters::set_b().with_grade(grade).with_seed(1000 + seed)).collect();
        for (seed, c) in map_parallel(&pairs, threads, classes).iter().enumerate() {
            assert_eq!(*c, (Some(grade), Some(grade)), "set B, grade {grade}, seed {}", 1000 + seed);
        }
    }
    // At the top of the window too, and without pitch deviations.
    let mut top = Parameters::set_a().with_seed(3);
    top.deviation_level = DeviationLevel::Top;
    assert_eq!(classes(&top), (Some(10), Some(10)));
    let mut no_pitch = Parameters::set_b().with_seed(3);
    no_pitch.pitch_deviations = false;
    assert_eq!(classes(&no_pitch), (Some(7), Some(7)));
}

#[test]
fn the_papers_gears_classify_worse_than_their_grade() {
    // docs/model.md §3: every tooth at the DIN values, drawn 10 % (up to 17 %) around them. The
    // DIN 3962 slope at grade 10 (28 um) already sits at ISO 1328-1's f_HalphaT of class 10 for
    // m = 2.5 mm (29 um), so the worst of 17 or 49 teeth passes it: set A (DIN 10) classifies as
    // class 11 or 12, set B (DIN 7) as 8 or 9. The README says so.
    let mut seen = std::collections::BTreeMap::new();
    for (name, set, nominal, allowed) in [("A", Parameters::set_a(), 10, [11, 12]), ("B", Parameters::set_b(), 7, [8, 9])] {
        for seed in 0..200 {
            let (pinion, gear) = classes(&set.clone().with_seed(seed).with_profile_model(ProfileModel::Paper));
            for c in [pinion, gear] {
                let c = c.unwrap_or(13);
                assert!(allowed.contains(&c), "set {name} (DIN {nominal}), seed {seed}: the paper's gear classifies as {c}");
                *seen.entry((name, c)).or_insert(0) += 1;
            }
        }
    }
    println!("the paper's gears by class over 200 seeds: {seen:?}");
}

/// A measured gear from per-tooth (trace, pitch) and optional runout, through the file format.
fn measured(
    frame: FlankFrame,
    trace: impl Fn(usize, f64) -> f64,
    pitch: impl Fn(usize) -> f64,
    runout: Option<&dyn Fn(usize) -> f64>,
) -> MeasuredGear {
    let mut s = format!("# a gear of known deviations\n{HEADER}\n");
    for k in 0..frame.teeth as usize {
        for i in 0..=200 {
            let u = i as f64 / 200.0;
            s += &format!("profile,{k},{:?},{:?}\n", frame.roll_length(u), trace(k, u));
        }
        s += &format!("pitch,{k},,{:?}\n", pitch(k));
        if let Some(r) = runout {
            s += &format!("runout,{k},,{:?}\n", r(k));
        }
    }
    MeasuredGear::parse(&s, frame).expect("a valid gear file")
}

fn set_a_gear() -> FlankFrame {
    FlankFrame::gear(&Geometry::new(&Parameters::set_a()).unwrap(), 2.5e-3)
}

fn class_of(g: &MeasuredGear) -> Option<u32> {
    let flanks = GearFlanks::Measured(g.clone());
    let ins = geardyn::model::inspection::inspect(&g.frame, g.teeth.len(), |k, u| flanks.deviation(k, u), g.runout.as_deref());
    ins.class(&g.frame)
}

#[test]
fn the_inspection_classifies_known_gears_as_computed_by_hand() {
    // Set A's gear: m_n = 2.5 mm, d = 122.5 mm. Tolerances by ISO 1328-1:2013's formulas,
    // worked by hand (class step sqrt(2)^(Q-5), rounded to whole um above 10, 0.5 um from 5 to 10):
    // f_HalphaT(8) = (0.4 x 2.5 + 0.1225 + 4) x 2.828 = 14.49 -> 14 um; (9): 20.49 -> 20 um.
    // f_falphaT(7) = (0.55 x 2.5 + 5) x 2 = 12.75 -> 13 um; (8): 18.03 -> 18 um.
    // f_pT(6) = (0.1225 + 1 + 5) x 1.414 = 8.66 -> 8.5 um; (7): 12.25 -> 12 um.
    // F_pT(8) = (0.245 + 0.55 sqrt(122.5) + 1.75 + 12) x 2.828 = 56.8 -> 57 um; F_rT(8) = 0.9 x that
    // unrounded = 51.1 -> 51 um; F_rT(7) = 36.1 -> 36 um.
    let f = set_a_gear();
    let cos = maths::cos(f.pressure_angle);
    let zero = |_: usize| 0.0;
    // A pure slope of s over the evaluation range: F_alpha = f_Halpha = s, f_falpha = 0.
    for (s, class) in [(14e-6 * 0.999, 8), (14e-6 * 1.001, 9)] {
        let g = measured(f, |_, u| s * (u - f.reference_u) / EVALUATION_RANGE, zero, None);
        assert_eq!(class_of(&g), Some(class), "slope {s}");
    }
    // A pure parabolic form A ((2u/0.95 - 1)^2 - 1/3): no least-squares slope, range A.
    for (a, class) in [(13e-6 * 0.999, 7), (13e-6 * 1.001, 8)] {
        let x = |u: f64| 2.0 * u / EVALUATION_RANGE - 1.0;
        let g = measured(f, |_, u| a * (maths::powi(x(u), 2) - 1.0 / 3.0), zero, None);
        assert_eq!(class_of(&g), Some(class), "form {a}");
    }
    // One tooth out of pitch by p: f_p = p (and -p at the next), F_p = p.
    for (p, class) in [(8.5e-6 * 0.999, 6), (8.5e-6 * 1.001, 7)] {
        let g = measured(f, |_, _| 0.0, |k| if k == 5 { p } else { 0.0 }, None);
        assert_eq!(class_of(&g), Some(class), "pitch {p}");
        // Against a master, that tooth leads by p while it is in the path: F_is = f_is = p.
        let flanks = GearFlanks::Measured(g.clone());
        let ins = geardyn::model::inspection::inspect(&f, 49, |k, u| flanks.deviation(k, u), None);
        assert!((ins.composite_total / p - 1.0).abs() < 1e-9 && (ins.composite_tooth / p - 1.0).abs() < 1e-9, "{ins:?}");
    }
    // An eccentric gear: e off the axis gives cumulative pitch (e / cos alpha) sin(theta_k) and
    // ball readings e cos(theta_k); z = 49 samples of a period reach their range to within
    // 1 - cos(pi/49) = 0.2 %, so F_r = 2e binds (F_p = 2e / cos alpha = 54 um < 57 um for e = 25.4 um).
    let z = f.teeth as usize;
    let theta = |k: usize| 2.0 * std::f64::consts::PI * k as f64 / z as f64;
    for (e, class) in [(25.4e-6, 8), (25.65e-6, 9), (17.9e-6, 7)] {
        let g = measured(f, |_, _| 0.0, |k| e / cos * maths::sin(theta(k)), Some(&|k| e * maths::cos(theta(k))));
        let flanks = GearFlanks::Measured(g.clone());
        let ins = geardyn::model::inspection::inspect(&f, z, |k, u| flanks.deviation(k, u), g.runout.as_deref());
        assert!((ins.runout.unwrap() / (2.0 * e) - 1.0).abs() < 2.1e-3, "runout {:?} of e = {e}", ins.runout);
        assert!((ins.cumulative_pitch / (2.0 * e / cos) - 1.0).abs() < 2.1e-3);
        assert_eq!(ins.class(&f), Some(class), "eccentricity {e}");
    }
    // Without runout readings the same gear classifies by its pitch alone.
    let g = measured(f, |_, _| 0.0, |k| 25.65e-6 / cos * maths::sin(theta(k)), None);
    assert_eq!(class_of(&g), Some(8));
    // The tolerances the hand computation used.
    let t = FlankTolerances::iso1328(8, 2.5e-3, 122.5e-3);
    assert_eq!([t.profile_slope, t.cumulative_pitch, t.runout].map(|x| (x * 1e6).round()), [14.0, 57.0, 51.0]);
}

#[test]
fn the_draw_order_is_the_documented_one() {
    // docs/model.md §3.1: per gear, slope sign, slope, form amplitude, w2, w3, e, psi, a_p, the
    // level's draw; then per tooth slope scatter, form scatter, position, roughness. Pinion first.
    use geardyn::model::profile_deviation::UniformStream;
    let p = Parameters::set_a().with_seed(11);
    let d = ProfileDeviations::new(&p).unwrap();
    let mut s = UniformStream::new(11);
    let cv = 3f64.sqrt() * p.profile_scatter;
    for (flanks, grade, d_ref) in [(&d.pinion, 10, 42.5e-3), (&d.gear, 10, 122.5e-3)] {
        let GearFlanks::AsManufactured(g) = flanks else { panic!("drawn as manufactured") };
        let t = FlankTolerances::iso1328(grade, 2.5e-3, d_ref);
        let sign = if s.uniform() < 0.5 { 1.0 } else { -1.0 };
        let slope = sign * s.uniform() * t.profile_slope;
        let form = s.uniform() * t.profile_form;
        assert_eq!(g.form_weights, [2.0 * s.uniform() - 1.0, 2.0 * s.uniform() - 1.0]);
        assert_eq!(g.eccentricity, s.uniform() * t.runout / 2.0);
        assert_eq!(g.eccentricity_phase, 2.0 * std::f64::consts::PI * s.uniform());
        let scatter = s.uniform() * t.single_pitch / 2.0;
        let _level = s.uniform();
        for tooth in &g.teeth {
            assert_eq!(tooth.slope, slope + cv * t.profile_slope * (2.0 * s.uniform() - 1.0));
            assert_eq!(tooth.form, form + cv * t.profile_form * (2.0 * s.uniform() - 1.0));
            assert_eq!(tooth.position, scatter * (2.0 * s.uniform() - 1.0));
            for r in &tooth.roughness {
                assert_eq!(*r, 3f64.sqrt() * (2.0 * s.uniform() - 1.0));
            }
        }
        assert!(g.level > 0.0);
    }
}

#[test]
fn an_eccentric_gear_as_drawn_shows_it_in_runout_pitch_and_profile_slope() {
    // A drawn gear with everything but its eccentricity taken out: F_r = 2e and F_p = 2e / cos alpha
    // to the sampling of 49 gaps, and the profile slope of each tooth follows the eccentricity's
    // turn over the flank, e (L_alpha / r_b) cos(theta), at most e x 0.95 L / r_b.
    let p = Parameters::set_a().with_seed(2);
    let d = ProfileDeviations::new(&p).unwrap();
    let GearFlanks::AsManufactured(mut g) = d.gear.clone() else { panic!() };
    let e = 20e-6;
    g.level = 1.0;
    g.eccentricity = e;
    g.roughness = 0.0;
    for t in &mut g.teeth {
        (t.slope, t.form, t.position) = (0.0, 0.0, 0.0);
    }
    let ins = g.inspection();
    let cos = maths::cos(g.frame.pressure_angle);
    assert!((ins.runout.unwrap() / (2.0 * e) - 1.0).abs() < 2.1e-3, "{:?}", ins.runout);
    assert!((ins.cumulative_pitch / (2.0 * e / cos) - 1.0).abs() < 2.1e-3, "{}", ins.cumulative_pitch);
    let turn = EVALUATION_RANGE * g.frame.length / g.frame.base_radius;
    assert!(ins.profile_slope <= e * turn * 1.001 && ins.profile_slope > 0.9 * e * turn, "{} against {}", ins.profile_slope, e * turn);
    // The single flank against a master sees the same once-per-revolution swing.
    assert!((ins.composite_total / (2.0 * e / cos) - 1.0).abs() < 0.05, "{}", ins.composite_total);
}

#[test]
fn the_kinematic_error_is_zero_for_ideal_gears_and_grows_with_the_grade() {
    let ke = |p: Parameters| Simulation::new(p).unwrap().kinematic_error();
    assert_eq!(ke(Parameters::set_a().with_profile_errors(false)), 0.0);
    let by_grade: Vec<f64> =
        [4, 7, 10].iter().map(|&g| (0..6).map(|s| ke(Parameters::set_b().with_grade(g).with_seed(s))).sum::<f64>() / 6.0).collect();
    // Each step of three classes multiplies the tolerances by sqrt(2)^3 = 2.8.
    assert!(by_grade[0] < by_grade[1] && by_grade[1] < by_grade[2], "{by_grade:?}");
    assert!(by_grade[2] / by_grade[1] > 2.0 && by_grade[2] / by_grade[1] < 4.0, "{by_grade:?}");
    // Ideal gears inspect as class 1 (nothing measured), whatever the grade asked for.
    let s = Simulation::new(Parameters::set_a().with_profile_errors(false)).unwrap();
    assert_eq!((s.inspected_grade(true), s.inspected_grade(false)), (Some(1), Some(1)));
}

#[test]
fn tolerances_match_the_standards_formulas_worked_by_hand() {
    // m = 2.5 mm, class 10 (step 5.657): d = 42.5 mm gives f_Halpha 28.52 -> 29, f_falpha 36.06 -> 36,
    // F_alpha 45.98 -> 46, f_p 34.18 -> 34, F_p 98.55 -> 99, F_r 88.7 -> 89 um.
    let t = FlankTolerances::iso1328(10, 2.5e-3, 42.5e-3);
    let um = |x: f64| (x * 1e6 * 1e6).round() / 1e6;
    assert_eq!(
        [t.profile_slope, t.profile_form, t.profile_total, t.single_pitch, t.cumulative_pitch, t.runout].map(um),
        [29.0, 36.0, 46.0, 34.0, 99.0, 89.0]
    );
    // Below 5 um the rounding is to 0.1 um: f_fαT(1) = 6.375 x 0.25 = 1.59 -> 1.6 um.
    assert_eq!(um(FlankTolerances::iso1328(1, 2.5e-3, 42.5e-3).profile_form), 1.6);
    // Each class is sqrt(2) coarser (to the rounding).
    for q in 1..12 {
        let (a, b) = (FlankTolerances::iso1328(q, 3e-3, 114e-3), FlankTolerances::iso1328(q + 1, 3e-3, 114e-3));
        assert!((b.cumulative_pitch / a.cumulative_pitch - 2f64.sqrt()).abs() < 0.08, "class {q}");
    }
}

#[test]
fn a_drawn_gear_written_to_a_file_and_read_back_runs_bit_for_bit() {
    let dir = std::env::temp_dir().join(format!("geardyn-gear-files-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, drawn) in [
        ("A", Parameters::set_a().with_seed(5).with_fault(3e-3)),
        ("B-paper", Parameters::set_b().with_seed(2).with_profile_model(ProfileModel::Paper)),
    ] {
        let d = ProfileDeviations::new(&drawn).unwrap();
        let n = table_points(drawn.roughness_points as usize);
        let mut read = drawn.clone();
        for (which, flanks, frame) in [("pinion", &d.pinion, &d.pinion_frame), ("gear", &d.gear, &d.gear_frame)] {
            let file = dir.join(format!("{name}_{which}.csv"));
            std::fs::write(&file, write_gear_file(flanks, frame, n, "round trip")).unwrap();
            let path = file.to_string_lossy().into_owned();
            if which == "pinion" {
                read.pinion.measured_file = path
            } else {
                read.gear.measured_file = path
            }
        }
        let (mut a, mut b) = (Simulation::new(drawn).unwrap(), Simulation::new(read).unwrap());
        assert_eq!(a.inspected_grade(false), b.inspected_grade(false));
        for _ in 0..2500 {
            a.advance(4e-5, Inputs::default()).unwrap();
            b.advance(4e-5, Inputs::default()).unwrap();
            assert_eq!(a.state(), b.state(), "set {name}: the run from the files left the drawn run at t = {}", a.time());
        }
        assert_eq!(a.outputs(), b.outputs());
    }
    // One gear measured: the other stays the drawn one of its seed.
    let p = Parameters::set_a().with_seed(5);
    let d = ProfileDeviations::new(&p).unwrap();
    let file = dir.join("only_pinion.csv");
    std::fs::write(&file, write_gear_file(&d.pinion, &d.pinion_frame, table_points(p.roughness_points as usize), "")).unwrap();
    let mut one = p.clone();
    one.pinion.measured_file = file.to_string_lossy().into_owned();
    assert_eq!(ProfileDeviations::new(&one).unwrap().gear, d.gear);
    // And at a roughness count whose table spacing 1/dx rounds differently when computed from the
    // values' count: the file still gives the drawn run (tables built node by node alike).
    let mut q = Parameters::set_b().with_seed(1);
    q.roughness_points = 500;
    let dq = ProfileDeviations::new(&q).unwrap();
    let mut read = q.clone();
    let file = dir.join("gear_500.csv");
    std::fs::write(&file, write_gear_file(&dq.gear, &dq.gear_frame, table_points(500), "")).unwrap();
    read.gear.measured_file = file.to_string_lossy().into_owned();
    let (mut a, mut b) = (Simulation::new(q).unwrap(), Simulation::new(read).unwrap());
    for _ in 0..500 {
        a.advance(4e-5, Inputs::default()).unwrap();
        b.advance(4e-5, Inputs::default()).unwrap();
    }
    assert_eq!(a.state(), b.state());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_gear_files_are_refused_naming_the_line_and_the_problem() {
    let f = set_a_gear();
    let good = |k_max: usize| {
        let mut s = format!("{HEADER}\n");
        for k in 0..k_max {
            s += &format!("profile,{k},{:?},0.0\nprofile,{k},{:?},0.0\npitch,{k},,0.0\n", f.roll_length(0.0), f.roll_length(1.0));
        }
        s
    };
    assert!(MeasuredGear::parse(&good(49), f).is_ok());
    let cases: Vec<(String, usize, &str)> = vec![
        (good(17), 3 * 17 + 1, "teeth 17, 18"),
        (good(49) + "pitch,49,,0.0\n", 3 * 49 + 2, "the gear has 49 teeth"),
        (good(49).replacen("pitch,7,,0.0", "pitch,7,,inf", 1), 3 * 7 + 4, "not finite"),
        (
            good(49).replacen(&format!("profile,2,{:?},0.0", f.roll_length(1.0)), &format!("profile,2,{:?},0.0", f.roll_length(0.5)), 1),
            3 * 2 + 2,
            "shorter than the evaluation range",
        ),
        ("record,tooth,x,y\n".to_string(), 1, "expected the header"),
        (good(49).replacen(&format!("profile,0,{:?},", f.roll_length(0.0)), "profile,0,abc,", 1), 2, "is not a number"),
    ];
    for (text, line, problem) in cases {
        let (l, p) = MeasuredGear::parse(&text, f).expect_err(problem);
        assert_eq!(l, line, "{problem}: {p}");
        assert!(p.contains(problem), "{p} should say {problem}");
    }
    // Through the model: the error names the parameter, the file and the line; nothing is built.
    let file = std::env::temp_dir().join(format!("geardyn-bad-{}.csv", std::process::id()));
    std::fs::write(&file, good(48)).unwrap();
    let mut p = Parameters::set_a();
    p.gear.measured_file = file.to_string_lossy().into_owned();
    let e = Simulation::new(p).err().expect("refused").to_string();
    assert!(e.starts_with("gear.measured_file = ") && e.contains(&format!("{} line {}", file.display(), 3 * 48 + 1)), "{e}");
    std::fs::remove_file(&file).ok();
}
