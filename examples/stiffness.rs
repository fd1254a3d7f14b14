//! Prints the mesh stiffness of set A and set B and its ratio to ISO 6336-1 method B (docs/model.md §2).
//! Run: cargo run --release --example stiffness
use geardyn::model::{mesh_stiffness::iso6336_stiffness, Geometry, MeshStiffness, Parameters};

fn main() {
    for (name, p) in [("set A", Parameters::set_a()), ("set B", Parameters::set_b())] {
        let geo = Geometry::new(&p).expect("valid preset");
        let k = MeshStiffness::new(&p, &geo);
        let (c1, cg) = iso6336_stiffness(&p, geo.contact_ratio);
        println!(
            "{name}: contact ratio {:.4}; mean {:.3e} N/m, single-pair min {:.3e}, double-pair max {:.3e}",
            geo.contact_ratio, k.mean, k.single_pair_min, k.double_pair_max
        );
        println!(
            "        ISO 6336-1 B: c' {:.3e}, c_gamma_alpha {:.3e} N/m; ratio mean/c_gamma_alpha {:.3}, single max/c' {:.3}",
            c1,
            cg,
            k.mean / cg,
            k.pair.values().iter().cloned().fold(0.0, f64::max) / c1
        );
    }
}
