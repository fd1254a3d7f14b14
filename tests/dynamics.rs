//! docs/model.md §5–6: balances of the dynamics, modal damping, robustness under extreme valid inputs.
use geardyn::maths;
use geardyn::model::system::NDOF;
use geardyn::model::{ContactModel, Inputs, Parameters, Simulation};
use nalgebra::DMatrix;
use std::f64::consts::PI;

/// Advance with the communication step equal to the solver step, so every internal step is seen.
fn run(p: Parameters, inputs: Inputs, t_end: f64, mut each: impl FnMut(&geardyn::model::Outputs)) -> Simulation {
    let h = p.solver_step;
    let mut sim = Simulation::with_inputs(p, inputs).unwrap();
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        sim.advance(h, inputs).unwrap();
        each(&sim.outputs());
    }
    sim
}

#[test]
fn static_start_carries_the_brake_torque() {
    let sim = Simulation::new(Parameters::set_a()).unwrap();
    let o = sim.outputs();
    let rbg = sim.geometry().gear.base;
    assert!((o.mesh_force * rbg - 10.0).abs() < 1e-9, "{}", o.mesh_force * rbg);
    // At rest relative to the rigid rotation: no acceleration, no speed deviation.
    assert!(o.vibration_acceleration.iter().all(|a| a.abs() < 1e-6), "{:?}", o.vibration_acceleration);
    assert!((o.gear_speed - 2.0 * PI * 40.0 * 17.0 / 49.0).abs() < 1e-12);
    // The input shaft carries the pinion torque T_b r_bp / r_bg.
    let ratio = sim.geometry().pinion.base / rbg;
    assert!((o.motor_torque - 10.0 * ratio).abs() < 1e-9, "{}", o.motor_torque);
}

#[test]
fn mean_mesh_force_times_gear_base_radius_equals_brake_torque() {
    for tb in [10.0, 40.0] {
        let inputs = Inputs { brake_torque: tb, ..Inputs::default() };
        let (mut sum, mut n, mut t) = (0.0, 0usize, 0.0);
        let p = Parameters::set_a();
        let h = p.solver_step;
        // Settle 0.3 s, then average over one hunting period (z_p gear revolutions).
        let hunting = 2.0 * PI * 49.0 / (inputs.motor_speed);
        let sim = run(p, inputs, 0.3 + hunting, |o| {
            t += h;
            if t > 0.3 {
                sum += o.mesh_force;
                n += 1;
            }
        });
        let torque = sum / n as f64 * sim.geometry().gear.base;
        assert!((torque / tb - 1.0).abs() < 0.005, "brake {tb}: mean mesh force x r_bg = {torque}");
    }
}

#[test]
fn mean_gear_speed_is_motor_speed_times_ratio() {
    let p = Parameters::set_a();
    let inputs = Inputs::default();
    let (mut angles, mut times) = (vec![], vec![]);
    let h = p.solver_step;
    let mut t = 0.0;
    run(p, inputs, 2.0, |o| {
        t += h;
        angles.push(o.gear_angle);
        times.push(t);
    });
    // A whole hunting cycle (z_p = 17 gear revolutions, after which the same teeth meet again)
    // from the first whole revolution after 0.5 s, so that the gears' runout and pitch errors
    // are where they were: times by interpolation of the gear angle.
    let at = |target: f64| {
        let i = angles.iter().position(|&a| a >= target).unwrap();
        times[i - 1] + (times[i] - times[i - 1]) * (target - angles[i - 1]) / (angles[i] - angles[i - 1])
    };
    let k0 = (angles[(0.5 / h) as usize] / (2.0 * PI)).ceil();
    let k1 = k0 + 17.0;
    assert!(k1 <= (angles[angles.len() - 1] / (2.0 * PI)).floor(), "the run covers a hunting cycle");
    let mean = 2.0 * PI * (k1 - k0) / (at(2.0 * PI * k1) - at(2.0 * PI * k0));
    let expected = inputs.motor_speed * 17.0 / 49.0;
    assert!((mean / expected - 1.0).abs() < 1e-6, "mean gear speed {mean} vs {expected}: {:e}", mean / expected - 1.0);
}

#[test]
fn every_mode_has_the_damping_ratio() {
    for zeta in [0.05, 0.02] {
        let mut p = Parameters::set_a();
        p.damping_ratio = zeta;
        let sim = Simulation::new(p).unwrap();
        let s = sim.system();
        let (m, c, k) = (s.mass_matrix(), s.damping_matrix(), s.k_mean);
        // State matrix [[0, I], [-M^-1 K, -M^-1 C]]; its eigenvalues, found independently of the
        // modal decomposition, give zeta_i = -Re(lambda) / |lambda|.
        let minv = m.try_inverse().unwrap();
        let (a_k, a_c) = (-(minv * k), -(minv * c));
        let a = DMatrix::from_fn(2 * NDOF, 2 * NDOF, |r, col| match (r < NDOF, col < NDOF) {
            (true, true) => 0.0,
            (true, false) => f64::from(r == col - NDOF),
            (false, true) => a_k[(r - NDOF, col)],
            (false, false) => a_c[(r - NDOF, col - NDOF)],
        });
        let ev = a.complex_eigenvalues();
        assert_eq!(ev.len(), 2 * NDOF);
        for l in ev.iter() {
            let ratio = -l.re / maths::hypot(l.re, l.im);
            assert!((ratio - zeta).abs() < 1e-6, "eigenvalue {l}: damping ratio {ratio}");
        }
    }
}

#[test]
fn no_nan_or_infinity_under_extreme_valid_inputs() {
    let w = 2.0 * PI * 40.0;
    let cases: Vec<(&str, Vec<Inputs>)> = vec![
        ("zero load", vec![Inputs { motor_speed: w, brake_torque: 0.0 }]),
        ("10x load", vec![Inputs { motor_speed: w, brake_torque: 100.0 }]),
        ("reversed torque", vec![Inputs { motor_speed: w, brake_torque: -10.0 }]),
        (
            "speed steps",
            vec![
                Inputs { motor_speed: w, brake_torque: 10.0 },
                Inputs { motor_speed: 2.0 * w, brake_torque: 10.0 },
                Inputs { motor_speed: 0.0, brake_torque: 10.0 },
                Inputs { motor_speed: -w, brake_torque: 10.0 },
            ],
        ),
    ];
    for model in [ContactModel::Unilateral, ContactModel::Linear] {
        for d in [0.0, 4e-3] {
            for (name, seq) in &cases {
                let mut p = Parameters::set_a().with_fault(d);
                p.contact_model = model;
                let mut sim = Simulation::with_inputs(p, seq[0]).unwrap();
                for inp in seq {
                    for _ in 0..1500 {
                        sim.advance(4e-5, *inp).unwrap_or_else(|e| panic!("{name} {model:?} d={d}: {e}"));
                        let o = sim.outputs();
                        let v = [
                            o.mesh_force,
                            o.mesh_contact_angle,
                            o.vibration_acceleration[0],
                            o.vibration_acceleration[1],
                            o.gear_speed,
                            o.motor_torque,
                            o.mesh_transmission_error,
                            o.gear_bearing_force[1],
                        ];
                        assert!(v.iter().all(|x| x.is_finite()), "{name} {model:?} d={d}: {o:?}");
                    }
                }
            }
        }
    }
}

#[test]
fn reversed_torque_drives_the_back_flank() {
    // The brake drives the gear: the mesh force turns negative (back flank, after the clearance).
    let inputs = Inputs { brake_torque: -10.0, ..Inputs::default() };
    let mut sum = 0.0;
    let mut n = 0;
    let mut t = 0.0;
    let p = Parameters::set_a();
    let h = p.solver_step;
    let sim = run(p, inputs, 0.6, |o| {
        t += h;
        if t > 0.3 {
            sum += o.mesh_force;
            n += 1;
        }
    });
    let torque = sum / n as f64 * sim.geometry().gear.base;
    assert!((torque + 10.0).abs() < 0.3, "{torque}");
}

#[test]
fn speed_step_keeps_bodies_absolute_velocity() {
    // A step of the prescribed motor speed is an impulse on the motor only: the bodies' absolute
    // speeds are continuous across it.
    let mut sim = Simulation::new(Parameters::set_a()).unwrap();
    sim.advance(0.01, Inputs::default()).unwrap();
    let before = sim.outputs();
    let faster = Inputs { motor_speed: 2.0 * PI * 45.0, ..Inputs::default() };
    sim.advance(1e-9, faster).unwrap();
    let after = sim.outputs();
    assert!((after.gear_speed - before.gear_speed).abs() < 1e-3, "{} {}", before.gear_speed, after.gear_speed);
    assert!((after.pinion_speed - before.pinion_speed).abs() < 1e-3);
    // And after settling the gear follows the new speed.
    sim.advance(0.5, faster).unwrap();
    let (mut s, n) = (0.0, 2000);
    for _ in 0..n {
        sim.advance(1e-4, faster).unwrap();
        s += sim.outputs().gear_speed;
    }
    assert!((s / n as f64 / (faster.motor_speed * 17.0 / 49.0) - 1.0).abs() < 1e-3);
}

#[test]
fn repeated_runs_are_bit_identical_and_snapshots_resume_exactly() {
    let go = |sim: &mut Simulation, n: usize| -> Vec<u64> {
        let mut bits = vec![];
        for _ in 0..n {
            sim.advance(4e-5, Inputs::default()).unwrap();
            let o = sim.outputs();
            bits.extend([o.vibration_acceleration[1], o.mesh_force, o.gear_angle, o.mesh_contact_angle].map(f64::to_bits));
        }
        bits
    };
    let p = Parameters::set_a().with_fault(3e-3).with_seed(5);
    let mut a = Simulation::new(p.clone()).unwrap();
    let mut b = Simulation::new(p).unwrap();
    let (ra, rb) = (go(&mut a, 3000), go(&mut b, 3000));
    assert_eq!(ra, rb);
    let snap = *a.state();
    let cont = go(&mut a, 2000);
    b.set_state(snap);
    assert_eq!(go(&mut b, 2000), cont);
}

#[test]
fn the_fault_changes_the_response_once_per_gear_revolution() {
    let run_max = |d: f64| {
        let mut sim = Simulation::new(Parameters::set_a().with_fault(d)).unwrap();
        let mut fault_times = vec![];
        let mut was = false;
        for i in 0..40000 {
            sim.advance(4e-5, Inputs::default()).unwrap();
            let active = sim.outputs().fault_displacement_error < 0.0;
            if active && !was {
                fault_times.push(i as f64 * 4e-5);
            }
            was = active;
        }
        fault_times
    };
    let t = run_max(2.5e-3);
    let rev = 2.0 * PI / (2.0 * PI * 40.0 * 17.0 / 49.0);
    assert!(t.len() >= 20);
    for w in t.windows(2) {
        assert!((w[1] - w[0] - rev).abs() < 1e-4, "fault passages {:?} apart, revolution {rev}", w[1] - w[0]);
    }
    assert!(run_max(0.0).is_empty());
}

/// Threads that ask a cache for the same gears at once share one build of their tables: the
/// others wait for it instead of building them again (and holding a second copy).
#[test]
fn threads_asking_for_the_same_gears_at_once_share_one_build() {
    use geardyn::model::simulation::BuildCache;
    use std::sync::{Arc, Barrier};
    let cache = Arc::new(BuildCache::new());
    let threads = 4;
    let barrier = Arc::new(Barrier::new(threads));
    let geometries: Vec<usize> = (0..threads as u64)
        .map(|seed| {
            let (cache, barrier) = (cache.clone(), barrier.clone());
            std::thread::spawn(move || {
                barrier.wait();
                let p = Parameters::set_a().with_fault(3e-3).with_seed(seed);
                let sim = Simulation::with_cache(p, Inputs::default(), &cache).unwrap();
                sim.geometry() as *const _ as usize
            })
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|t| t.join().unwrap())
        .collect();
    assert!(geometries.iter().all(|&g| g == geometries[0]), "{threads} threads built their own tables: {geometries:x?}");
    // A fault too deep for the tooth is refused, twice alike.
    let bad = Parameters::set_a().with_fault(9e-3);
    for _ in 0..2 {
        let e = Simulation::with_cache(bad.clone(), Inputs::default(), &cache).err().expect("refused");
        assert_eq!(e.name, "fault.diameter", "{e}");
    }
}

/// A build from a cache is the build without it, bit for bit, and the cache tells gears apart:
/// a second seed of the same gears takes their tables, another fault or another law gets its own.
#[test]
fn a_build_from_the_cache_steps_as_a_fresh_build() {
    use geardyn::model::simulation::BuildCache;
    let cache = BuildCache::new();
    let a = Parameters::set_a().with_fault(3e-3);
    let mut linear = a.clone().with_fault(1e-3);
    linear.contact_model = ContactModel::Linear;
    let first = Simulation::with_cache(a.clone(), Inputs::default(), &cache).unwrap();
    // Another seed of the first gears takes their tables from the cache (the same geometry, not
    // a copy); the others are other gears, with tables of their own.
    for (p, hit) in [
        (a.clone().with_seed(4), true),
        (a.clone().with_fault(1e-3).with_seed(4), false),
        (linear, false),
        (Parameters::set_b().with_seed(4), false),
    ] {
        let mut fresh = Simulation::new(p.clone()).unwrap();
        let mut cached = Simulation::with_cache(p.clone(), Inputs::default(), &cache).unwrap();
        assert_eq!(std::ptr::eq(first.geometry(), cached.geometry()), hit, "seed {}, d = {}: cache hit {}", p.seed, p.fault_diameter, !hit);
        assert!(!std::ptr::eq(fresh.geometry(), cached.geometry()));
        for _ in 0..500 {
            fresh.advance(4e-5, Inputs::default()).unwrap();
            cached.advance(4e-5, Inputs::default()).unwrap();
        }
        let (f, c) = (fresh.outputs(), cached.outputs());
        assert!(
            f.mesh_force.to_bits() == c.mesh_force.to_bits()
                && f.vibration_acceleration[1].to_bits() == c.vibration_acceleration[1].to_bits(),
            "seed {}, d = {}: {f:?} from a fresh build, {c:?} from the cache",
            p.seed,
            p.fault_diameter
        );
        assert_eq!(f, c);
    }
}

#[test]
fn bodies_far_beyond_the_gear_pair_s_scale_are_refused_at_the_build_never_started_from_nan() {
    // The fuzzer's find (tests/fuzz/regressions): a pinion of 1e4 kg m2, in range, left the
    // static start without a finite equilibrium and the outputs NaN. Either the build refuses,
    // naming the inertias, or the start is finite, over the whole range.
    for j in [1e-12, 1e-6, 1.0, 1e3, 1e4] {
        for pinion in [true, false] {
            let mut p = Parameters::set_a();
            if pinion {
                p.pinion.polar_inertia = j;
            } else {
                p.gear.polar_inertia = j;
            }
            match Simulation::new(p) {
                Ok(s) => {
                    assert!(s.check_state(s.state()).is_ok(), "J = {j:e}: a build with a non-finite start");
                    let o = s.outputs();
                    assert!(o.mesh_force.is_finite() && o.gear_acceleration.iter().all(|x| x.is_finite()), "J = {j:e}");
                }
                Err(e) => assert!(e.to_string().contains("pinion.polar_inertia and gear.polar_inertia"), "{e}"),
            }
        }
    }
    let mut p = Parameters::set_a();
    p.pinion.polar_inertia = 1e4;
    assert!(Simulation::new(p).is_err());
}

#[test]
fn a_state_whose_mesh_index_is_beyond_any_run_is_refused_and_one_within_steps_on() {
    // A restored state's mesh index is checked like its other numbers: near i64::MAX the next
    // teeth's index + 1 would overflow.
    let sim = Simulation::new(Parameters::set_a().with_fault(3e-3)).unwrap();
    for index in [i64::MAX, i64::MIN, (1 << 53) + 1, -(1 << 53) - 1] {
        let mut s = *sim.state();
        s.mesh_index = index;
        let e = sim.check_state(&s).expect_err("an index beyond the bound");
        assert!(e.contains("mesh index") && e.contains(&index.to_string()), "{e}");
    }
    // At the bound, forward and backward: the state is taken and steps to finite values.
    for (index, speed) in [(1i64 << 53, 1.0), (-(1i64 << 53), -1.0)] {
        let mut s = *sim.state();
        s.mesh_index = index;
        assert!(sim.check_state(&s).is_ok(), "index {index}");
        let mut other = Simulation::new(Parameters::set_a().with_fault(3e-3)).unwrap();
        other.set_state(s);
        let inputs = Inputs { motor_speed: speed * Inputs::default().motor_speed, ..Inputs::default() };
        other.advance(1e-3, inputs).unwrap();
        assert!(other.outputs().mesh_force.is_finite(), "index {index}");
    }
}
