//! Corner contact outside the path of contact (docs/model.md §5.1): the rigid geometry against an
//! independent brute-force construction, and what the contact does in the dynamics.
use geardyn::maths;
use geardyn::model::corner_contact::CornerGeometry;
use geardyn::model::{Geometry, Parameters};
use std::f64::consts::PI;

/// An involute drawn by unwinding a string from a base circle (centre c, base radius rb): the
/// string leaves the circle at angle theta and has length rho = rb (theta0 - theta), so
/// point = B(theta) + rho (-sin theta, cos theta). Independent of the model's polar-angle formulas.
fn string_point(c: (f64, f64), rb: f64, theta0: f64, rho: f64) -> (f64, f64) {
    let th = theta0 - rho / rb;
    (c.0 + rb * maths::cos(th) - rho * maths::sin(th), c.1 + rb * maths::sin(th) + rho * maths::cos(th))
}

/// The outward normal of that involute at string length rho: along the string.
fn string_normal(rb: f64, theta0: f64, rho: f64) -> (f64, f64) {
    let th = theta0 - rho / rb;
    (-maths::sin(th), maths::cos(th))
}

/// Least distance from q to the flank sampled at `n` string lengths in [lo, hi], refined around
/// the best sample; with the side of the flank q lies on (+1 in front of the material).
fn least_distance(q: (f64, f64), c: (f64, f64), rb: f64, theta0: f64, lo: f64, hi: f64, n: usize) -> (f64, f64) {
    let d = |rho: f64| {
        let p = string_point(c, rb, theta0, rho);
        maths::hypot(q.0 - p.0, q.1 - p.1)
    };
    let step = (hi - lo) / n as f64;
    let best = (0..=n).map(|i| lo + step * i as f64).min_by(|a, b| d(*a).total_cmp(&d(*b))).unwrap();
    let (mut a, mut b) = ((best - step).max(lo), (best + step).min(hi));
    for _ in 0..100 {
        let (m1, m2) = (a + (b - a) / 3.0, b - (b - a) / 3.0);
        if d(m1) < d(m2) {
            b = m2
        } else {
            a = m1
        }
    }
    let rho = 0.5 * (a + b);
    let p = string_point(c, rb, theta0, rho);
    let nrm = string_normal(rb, theta0, rho);
    let side = ((q.0 - p.0) * nrm.0 + (q.1 - p.1) * nrm.1).signum();
    (d(rho), side)
}

#[test]
fn corner_gap_is_zero_at_the_path_ends_and_grows_strictly_outside() {
    for p in [Parameters::set_a(), Parameters::set_b()] {
        let geo = Geometry::new(&p).unwrap();
        let cg = CornerGeometry::new(&geo, p.module, p.dedendum_coefficient, p.fillet_radius_coefficient);
        let a0 = cg.approach(geo.s_start).unwrap();
        let e0 = cg.recess(geo.s_end).unwrap();
        assert!(a0.gap.abs() < 1e-10 && e0.gap.abs() < 1e-10, "gaps at A and E: {} {}", a0.gap, e0.gap);
        // At the path ends the corner force acts along the line of action.
        assert!((a0.contact_angle - p.pressure_angle).abs() < 1e-9 && (e0.contact_angle - p.pressure_angle).abs() < 1e-9);
        for (side, dir) in [(0, -1.0), (1, 1.0)] {
            let mut prev = 0.0;
            for i in 1..=300 {
                let d = i as f64 * 10e-6;
                let pt = if side == 0 { cg.approach(geo.s_start + dir * d) } else { cg.recess(geo.s_end + dir * d) };
                let Some(pt) = pt else { break };
                assert!(pt.gap > prev, "side {side}: gap {} at {d} m not above {prev}", pt.gap);
                prev = pt.gap;
            }
            assert!(prev > 10e-6, "side {side}: the gap must open by at least 10 um within 3 mm ({prev})");
        }
    }
}

#[test]
fn corner_gap_agrees_with_a_brute_force_least_distance() {
    for p in [Parameters::set_a(), Parameters::set_b()] {
        let geo = Geometry::new(&p).unwrap();
        let cg = CornerGeometry::new(&geo, p.module, p.dedendum_coefficient, p.fillet_radius_coefficient);
        let al = p.pressure_angle;
        let a = geo.centre_distance;
        let loa = a * maths::sin(al);
        let (rbp, rbg) = (geo.pinion.base, geo.gear.base);
        let tip_roll = |r_tip: f64, rb: f64| (r_tip * r_tip - rb * rb).sqrt();
        // The pinion flank of a pair at roll s: the string leaves the pinion base circle at -alpha
        // with length s. The gear flank: it leaves the gear base circle at pi - alpha with length
        // a sin(alpha) - s. Both unwind in the sense that makes the strings meet on the line of action.
        let pinion_theta0 = |s: f64| -al + s / rbp;
        let gear_theta0 = |s: f64| PI - al + (loa - s) / rbg;
        let mut checked = 0;
        for d in [20e-6, 100e-6, 300e-6, 0.8e-3, 1.5e-3, 2.5e-3] {
            // Before A: the gear tip corner against the pinion flank.
            let s = geo.s_start - d;
            if let Some(c) = cg.approach(s) {
                let q = string_point((a, 0.0), rbg, gear_theta0(s), tip_roll(geo.gear.tip, rbg));
                let (dist, side) = least_distance(q, (0.0, 0.0), rbp, pinion_theta0(s), 0.0, tip_roll(geo.pinion.tip, rbp), 200_000);
                assert!((dist - c.gap).abs() < 0.1e-6, "approach d = {d}: brute force {dist} vs {}", c.gap);
                assert!(side > 0.0, "approach d = {d}: the corner must lie in front of the pinion flank");
                checked += 1;
            }
            // After E: the pinion tip corner against the gear flank.
            let s = geo.s_end + d;
            if let Some(c) = cg.recess(s) {
                let q = string_point((0.0, 0.0), rbp, pinion_theta0(s), tip_roll(geo.pinion.tip, rbp));
                let (dist, side) = least_distance(q, (a, 0.0), rbg, gear_theta0(s), 0.0, tip_roll(geo.gear.tip, rbg), 200_000);
                assert!((dist - c.gap).abs() < 0.1e-6, "recess d = {d}: brute force {dist} vs {}", c.gap);
                assert!(side > 0.0, "recess d = {d}: the corner must lie in front of the gear flank");
                checked += 1;
            }
        }
        assert_eq!(checked, 12, "every roll position lies within both flanks' reach");
    }
}

#[test]
fn the_reach_covers_the_free_flight_and_stays_within_a_base_pitch() {
    use geardyn::model::Simulation;
    let sim = Simulation::new(Parameters::set_a()).unwrap();
    let cc = sim.corner_contact().expect("corner contact is on by default");
    let pb = sim.geometry().base_pitch;
    for side in [&cc.approach, &cc.recess] {
        assert!(side.reach() > 0.5e-3 && side.reach() < pb, "reach {} m", side.reach());
        // At the outer end the gap is past what errors, backlash and the cut can close, or the
        // touched point has reached the end of the facing flank's involute.
        let outer = if side.from < sim.geometry().s_start { side.from } else { side.to };
        assert!(side.gap(outer) > 0.2e-3, "gap at the reach's end {} m", side.gap(outer));
    }
}

mod quasi_static {
    use geardyn::model::mesh_force::PairKind;
    use geardyn::model::simulation::PairReport;
    use geardyn::model::system::{Mat, Vec13, BRAKE_ROT, GEAR_ROT, PINION_ROT};
    use geardyn::model::{Inputs, Parameters, Simulation};

    /// Static equilibrium K q + sum_i g_i f_i(g_i . q) = -T e_brake over every pair (drive and
    /// back flank), by Newton on the active set, written here independently of the model's solver.
    /// Returns the transmission error and whether a corner pair carries load.
    pub fn static_te(sim: &Simulation, pairs: &[PairReport], brake_torque: f64) -> (f64, bool) {
        let k_support: Mat = sim.system().k_support;
        let mut f_ext = Vec13::zeros();
        f_ext[BRAKE_ROT] = -brake_torque;
        let force = |p: &PairReport, y: f64| -> (f64, f64) {
            if let Some(o) = p.drive_offset {
                if y + o > 0.0 {
                    return (p.stiffness * (y + o), p.stiffness);
                }
            }
            match p.back_offset {
                Some(b) if y + b < 0.0 => (p.stiffness * (y + b), p.stiffness),
                _ => (0.0, 0.0),
            }
        };
        // Start with every reachable pair touching: a non-singular first system.
        let mut active: Vec<bool> = pairs.iter().map(|p| p.drive_offset.is_some()).collect();
        let mut q = Vec13::zeros();
        for _ in 0..100 {
            let mut k = k_support;
            let mut rhs = f_ext;
            for (p, &on) in pairs.iter().zip(&active) {
                if on {
                    let o = p.drive_offset.unwrap_or(0.0);
                    k += p.stiffness * p.direction * p.direction.transpose();
                    rhs -= p.stiffness * o * p.direction;
                }
            }
            q = k.lu().solve(&rhs).expect("a touching pair holds the gear");
            let now: Vec<bool> = pairs.iter().map(|p| force(p, p.direction.dot(&q)).1 > 0.0).collect();
            if now == active {
                break;
            }
            active = now;
        }
        let geo = sim.geometry();
        let te = geo.pinion.base * q[PINION_ROT] - geo.gear.base * q[GEAR_ROT];
        let corner = pairs.iter().any(|p| p.kind != PairKind::Path && force(p, p.direction.dot(&q)).0 > 0.0);
        (te, corner)
    }

    /// Simulated TE at a very low motor speed against the static solution, over one mesh cycle:
    /// (largest deviation, largest |static TE|, corner pair loaded somewhere in the simulation).
    pub fn compare(sim_corner: bool, reference_corner: bool) -> (f64, f64, bool) {
        // 0.05 rad/s: the roughness passes at about 4 Hz, far below the lowest in-plane mode
        // (about 100 Hz, the brake on the output shaft), so the motion is quasi-static.
        let omega = 0.05;
        let inputs = Inputs { motor_speed: omega, brake_torque: 10.0 };
        // The paper's gears, every tooth at its grade's worst: their errors make the static
        // solution load a corner pair somewhere, which is what this compares.
        let mut p = Parameters::set_a().with_seed(0).with_profile_model(geardyn::model::ProfileModel::Paper);
        p.solver_step = 1e-5;
        let mut reference = p.clone();
        p.corner_contact = sim_corner;
        reference.corner_contact = reference_corner;
        let mut sim = Simulation::with_inputs(p, inputs).unwrap();
        let refsim = Simulation::with_inputs(reference, inputs).unwrap();
        let cycle = 2.0 * std::f64::consts::PI / (sim.parameters().pinion.teeth as f64 * omega);
        let n = 400;
        let (mut worst, mut scale, mut corner_loaded) = (0.0f64, 0.0f64, false);
        for _ in 0..n {
            sim.advance(cycle / n as f64, inputs).unwrap();
            let te = sim.outputs().mesh_transmission_error;
            let (te_static, _) = static_te(&refsim, &refsim.pairs_at_motor_angle(omega * sim.time()), 10.0);
            worst = worst.max((te - te_static).abs());
            scale = scale.max(te_static.abs());
            corner_loaded |= sim.pairs().iter().any(|q| q.kind != PairKind::Path && q.force > 0.0);
        }
        (worst, scale, corner_loaded)
    }
}

#[test]
fn quasi_static_transmission_error_follows_the_static_contact_solution() {
    let (worst, scale, corner_loaded) = quasi_static::compare(true, true);
    println!("corner contact on: largest deviation {:.3} um of {:.2} um", worst * 1e6, scale * 1e6);
    assert!(worst < 0.02 * scale, "deviation {worst} m against 2 % of {scale} m");
    assert!(corner_loaded, "some mesh position must load a corner pair");
    // Without corner contact the simulation misses what the static solution with it carries ...
    let (worst_off, _, loaded_off) = quasi_static::compare(false, true);
    println!("corner contact off against the solution with it: {:.3} um", worst_off * 1e6);
    assert!(!loaded_off);
    assert!(worst_off > 5.0 * 0.02 * scale, "switching corner contact off must show: {worst_off} m");
    // ... and follows the static solution without corner pairs instead.
    let (worst_plain, scale_plain, _) = quasi_static::compare(false, false);
    assert!(worst_plain < 0.02 * scale_plain, "{worst_plain} m against 2 % of {scale_plain} m");
}

/// Inside the cut: the largest TE, and the largest overlap at the next (approaching) pair's corner,
/// both judged with the corner geometry of a twin that has corner contact on: its approach along
/// the corner normal plus its drive offset (errors minus gap). A positive overlap is material
/// passing through material; with corner contact only the elastic compression F / k may remain.
fn free_flight(d: f64, corner: bool, seed: u64) -> (f64, f64, f64) {
    use geardyn::model::mesh_force::PairKind;
    use geardyn::model::{Inputs, Simulation};
    let mut p = Parameters::set_a().with_fault(d).with_seed(seed);
    let twin = Simulation::new(p.clone()).unwrap();
    p.corner_contact = corner;
    let mut sim = Simulation::new(p).unwrap();
    let (mut worst_te, mut overlap, mut elastic) = (f64::NEG_INFINITY, f64::NEG_INFINITY, 0.0f64);
    while sim.time() < 0.4 {
        sim.advance(1e-5, Inputs::default()).unwrap();
        if sim.state().fault_error == 0.0 {
            continue; // the faulty pair is not inside its cut
        }
        worst_te = worst_te.max(sim.outputs().mesh_transmission_error);
        let (q, _) = sim.physical_state();
        for r in twin.pairs_at_motor_angle(sim.state().motor_angle) {
            if let (PairKind::ApproachCorner, Some(offset)) = (r.kind, r.drive_offset) {
                overlap = overlap.max(r.direction.dot(&q) + offset);
            }
        }
        for r in sim.pairs().iter().filter(|r| r.kind == PairKind::ApproachCorner) {
            elastic = elastic.max(r.force / r.stiffness);
        }
    }
    (worst_te, overlap, elastic)
}

#[test]
fn corner_contact_bounds_the_free_flight_in_the_cut() {
    for d in [3.0e-3, 3.5e-3, 4.0e-3] {
        let (on, overlap_on, elastic) = free_flight(d, true, 0);
        let (off, overlap_off, _) = free_flight(d, false, 0);
        println!(
            "d = {d}: largest TE in the cut {:.2} um with corner contact, {:.2} um without; corner overlap {:.2} um (elastic {:.2} um) with, {:.2} um without",
            on * 1e6, off * 1e6, overlap_on * 1e6, elastic * 1e6, overlap_off * 1e6
        );
        assert!(on < off, "d = {d}: corner contact must shorten the flight: {on} vs {off}");
        // The gears never fly past the roll at which the next pair's corner gap closes: what
        // overlaps there is the contact's elastic compression, nothing more.
        assert!(overlap_on <= elastic + 1e-9, "d = {d}: overlap {overlap_on} m beyond the elastic {elastic} m");
        // Without corner contact the same check fails: the flanks pass through each other.
        assert!(overlap_off > 10e-6, "d = {d}: without corner contact the corner overlaps by {overlap_off} m");
    }
}

/// Every pair's force over a settled run, by law: (fewest on any drive flank, most on any back flank).
fn pair_force_extremes(p: Parameters) -> (f64, f64) {
    use geardyn::model::mesh_force::Piece;
    use geardyn::model::{Inputs, Simulation};
    let mut sim = Simulation::new(p).unwrap();
    let (mut drive_min, mut back_max) = (f64::INFINITY, f64::NEG_INFINITY);
    while sim.time() < 0.3 {
        sim.advance(2.5e-6 * 4.0, Inputs::default()).unwrap();
        for r in sim.pairs() {
            match r.piece {
                Piece::Drive => drive_min = drive_min.min(r.force),
                Piece::Back => back_max = back_max.max(r.force),
                Piece::Open => assert_eq!(r.force, 0.0),
            }
        }
    }
    (drive_min, back_max)
}

#[test]
fn under_the_unilateral_law_no_pair_ever_pulls() {
    for p in [Parameters::set_a(), Parameters::set_b(), Parameters::set_a().with_fault(3e-3)] {
        let (drive_min, back_max) = pair_force_extremes(p);
        // A drive flank pushes (f >= 0 along its normal); a back flank pushes the other way.
        assert!(drive_min >= 0.0, "a drive flank pulled: {drive_min} N");
        assert!(back_max <= 0.0 || back_max == f64::NEG_INFINITY, "a back flank pulled: {back_max} N");
    }
    // The check can fail: the linear law, the paper group's simplification, pulls.
    let mut linear = Parameters::set_a();
    linear.contact_model = geardyn::model::ContactModel::Linear;
    let (drive_min, _) = pair_force_extremes(linear);
    assert!(drive_min < -1000.0, "the linear law pulls by kN on set A: {drive_min} N");
}
