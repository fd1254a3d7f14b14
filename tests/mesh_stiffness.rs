//! docs/model.md §2: potential-energy pair stiffness in the published band, and its trends.
use geardyn::model::mesh_stiffness::iso6336_stiffness;
use geardyn::model::{Geometry, MeshStiffness, Parameters};

fn stiffness(p: &Parameters) -> (Geometry, MeshStiffness) {
    let g = Geometry::new(p).unwrap();
    let k = MeshStiffness::new(p, &g);
    (g, k)
}

#[test]
fn set_a_in_the_published_band() {
    let (g, k) = stiffness(&Parameters::set_a());
    assert!(k.mean > 1.9e8 && k.mean < 2.4e8, "mean {:e}", k.mean);
    // docs/model.md §2 band, with the test margin of the issue: single min 1.3-1.5e8, double max 2.4-2.7e8.
    assert!(k.single_pair_min > 1.3e8 && k.single_pair_min < 1.5e8, "single-pair min {:e}", k.single_pair_min);
    assert!(k.double_pair_max > 2.4e8 && k.double_pair_max < 2.7e8, "double-pair max {:e}", k.double_pair_max);
    let (c1, cg) = iso6336_stiffness(&Parameters::set_a(), g.contact_ratio);
    println!(
        "set A mean {:.4e} N/m: {:.3} x ISO 6336 c_gamma_alpha ({:.3e}); single max {:.3} x c' ({:.3e})",
        k.mean,
        k.mean / cg,
        cg,
        k.pair.values().iter().cloned().fold(0.0, f64::max) / c1,
        c1
    );
    // docs/model.md appendix C quotes c' = 12.65 and c_gamma_alpha = 18.7 N/(mm um) for 17/49: those figures are
    // for the reference modulus 206 GPa (its formula's E/206 factor is 1.019 at 210 GPa).
    let e = 210.0 / 206.0;
    assert!((c1 / 15e6 / e - 12.65).abs() < 0.05 && (cg / 15e6 / e - 18.7).abs() < 0.2, "{c1:e} {cg:e}");
}

#[test]
fn pair_stiffness_peaks_inside_the_path_and_is_positive() {
    let (_, k) = stiffness(&Parameters::set_a());
    let v = k.pair.values();
    assert!(v.iter().all(|&x| x > 0.0 && x.is_finite()));
    let imax = v.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    // Tip contacts (either end) are softer than mid-flank contacts.
    assert!(imax > v.len() / 5 && imax < 4 * v.len() / 5, "max at {imax} of {}", v.len());
}

#[test]
fn wider_face_stiffer_in_proportion_and_larger_bore_stiffer() {
    let base = Parameters::set_a();
    let (_, k0) = stiffness(&base);
    let mut wide = base.clone();
    wide.face_width *= 2.0;
    let (_, k2) = stiffness(&wide);
    // Every compliance term is 1/(E b): stiffness scales exactly with face width.
    assert!((k2.mean / k0.mean - 2.0).abs() < 1e-9);
    let mut bore = base.clone();
    bore.pinion.bore_radius = 14e-3;
    bore.gear.bore_radius = 40e-3;
    let (_, kb) = stiffness(&bore);
    assert!(kb.mean > k0.mean, "docs/model.md appendix B: a larger bore raises the stiffness");
}
