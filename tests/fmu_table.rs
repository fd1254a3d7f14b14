//! The variable table is the single source of truth: the checked-in modelDescription.xml, the
//! start values and the library's parameter checks must all agree with it.
use std::collections::HashSet;

use geardyn::fmi_layer::table::interface_guid;
use geardyn::fmi_layer::{CoSimulation, ModelError, Value, Values};
use geardyn::fmu::{self, variables, GearDynFmu};
use geardyn::model::parameters::check_ranges;
use geardyn::model::{Inputs, Parameters};

fn table() -> &'static geardyn::fmi_layer::VariableTable {
    GearDynFmu::table()
}

#[test]
fn the_variable_page_in_docs_is_what_the_table_produces() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/variables.md");
    let on_disk = std::fs::read_to_string(path).expect("docs/variables.md");
    assert!(
        on_disk == fmu::variables_markdown(),
        "docs/variables.md differs from the variable table: run `cargo run --release -p fmu-build -- --write-model-description`"
    );
    // Every variable has its row.
    for v in table().vars() {
        assert!(on_disk.contains(&format!("| `{}` |", v.name)), "{}", v.name);
    }
}

#[test]
fn checked_in_model_description_is_what_the_table_produces() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/modelDescription.xml");
    let on_disk = std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml");
    assert!(
        on_disk == fmu::model_description(),
        "modelDescription/modelDescription.xml differs from the variable table: run `cargo run --release -p fmu-build -- --write-model-description`"
    );
}

#[test]
fn checked_in_fmi3_model_description_is_what_the_table_produces() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/modelDescription/fmi3/modelDescription.xml");
    let on_disk = std::fs::read_to_string(path).expect("modelDescription/fmi3/modelDescription.xml");
    assert!(
        on_disk == fmu::model_description_fmi3(),
        "modelDescription/fmi3/modelDescription.xml differs from the variable table: run `cargo run --release -p fmu-build -- --write-model-description`"
    );
}

#[test]
fn the_arrays_are_vectors_of_their_scalar_rows_and_one_sized_by_a_structural_parameter() {
    let t = table();
    let arrays = t.arrays();
    let scalars: HashSet<u32> = t.vars().iter().map(|v| v.vr).collect();
    assert!(arrays.iter().all(|a| !scalars.contains(&a.vr)), "array value references are their own");
    for (k, a) in arrays.iter().enumerate().skip(1) {
        let names: Vec<&str> = t.array_elements(k).iter().map(|&i| t.vars()[i].name).collect();
        assert_eq!(names, ["x", "y", "z"].map(|c| format!("{}_{c}", a.name)), "{}", a.name);
    }
    assert_eq!(arrays[variables::SA_WAVEFORM].name, "sa.waveform");
    let structural: Vec<&str> = (0..t.vars().len()).filter(|&i| t.is_structural(i)).map(|i| t.vars()[i].name).collect();
    assert_eq!(structural, [variables::SA_POINTS.0]);
    // FMI 2.0's description keeps the GUID of the scalars alone, so FMI 3.0's arrays leave it
    // as it was; the checked-in 2.0 description carries it (checked above against the table).
    let xml = fmu::model_description();
    assert!(xml.contains(&format!(r#"guid="{}""#, interface_guid(GearDynFmu::info(), t.vars()))));
    assert!(!xml.contains("sa.waveform"));
}

#[test]
fn names_and_value_references_are_unique_and_every_model_8_name_is_there() {
    let vars = table().vars();
    let names: HashSet<_> = vars.iter().map(|v| v.name).collect();
    let vrs: HashSet<_> = vars.iter().map(|v| v.vr).collect();
    assert_eq!(names.len(), vars.len());
    assert_eq!(vrs.len(), vars.len());
    // A sample of docs/model.md §8, one per group.
    for n in [
        "motor.speed",
        "brake.torque",
        "pinion.teeth",
        "gear.bore_radius",
        "pinion.tilt_stiffness",
        "mesh.contact_model",
        "profile_errors",
        "fault.depth_ratio",
        "seed",
        "solver.step",
        "mesh.frequency",
        "gear.Err",
        "vibration.acceleration_z",
        "mesh.pairs_in_contact",
        "mesh.in_contact",
        "motor.torque",
        "brake.speed",
        "fault.displacement_error",
    ] {
        assert!(names.contains(n), "{n} missing");
    }
    // Every row comes from one of the definition lists, once: the two inputs, the parameters
    // (with the SA's two and the sensor's rate), the calculated parameters, the outputs (with the SA's).
    use geardyn::fmi_layer::Causality as C;
    let count = |c: C| vars.iter().filter(|v| v.causality == c).count();
    assert_eq!(count(C::Input), 2);
    assert_eq!(count(C::Parameter), variables::parameters().len() + 3);
    assert_eq!(count(C::CalculatedParameter), variables::calculated().len());
    assert_eq!(count(C::Output), variables::outputs().len());
    assert_eq!(vars.len(), 2 + variables::parameters().len() + 3 + variables::calculated().len() + variables::outputs().len());
}

#[test]
fn start_values_are_set_a_and_the_default_inputs() {
    let start = table().start_values();
    assert_eq!(fmu::parameters_from(&start).unwrap(), Parameters::set_a());
    assert_eq!(fmu::inputs_from(&start), Inputs::default());
}

#[test]
fn set_b_start_values_give_set_b() {
    let mut values = table().start_values();
    for (name, v) in fmu::start_values_for(&Parameters::set_b()) {
        values.set(table().index(name), v);
    }
    assert_eq!(fmu::parameters_from(&values).unwrap(), Parameters::set_b());
    // The shipped JSON carries the same pairs.
    let json = fmu::set_b_json();
    assert!(json.contains("\"gear.teeth\": 38") && json.contains("\"module\": 0.003") && json.contains("\"pinion.grade\": 7"));
}

#[test]
fn table_ranges_lie_inside_the_library_checks() {
    // Each bound of the table, the rest at set A: the library's scalar checks must accept it.
    // Exceptions are the bounds that depend on another parameter, checked where both are known.
    let cross = ["fault.tooth", "dedendum_coefficient", "addendum_coefficient"];
    for p in variables::parameters() {
        if cross.contains(&p.name) {
            continue;
        }
        for bound in [p.min, p.max] {
            let mut q = Parameters::set_a();
            match &p.kind {
                variables::ParamKind::Real(_, set) => set(&mut q, bound),
                variables::ParamKind::Integer(_, set) => set(&mut q, bound as i32),
                _ => continue,
            }
            if let Err(e) = check_ranges(&q) {
                panic!("{} = {bound} is inside the FMU's range but the library refuses it: {e}", p.name);
            }
        }
    }
}

#[test]
fn the_library_refuses_what_the_table_refuses_by_name() {
    // Just outside each bound of the table, the rest at set A: the library refuses the value and
    // names the parameter (one range for both, parameters::range). Up to 0.5.0 they differed:
    // poisson_ratio 0.495 was refused by the FMU and built by the library. A parameter the
    // library forgot to check fails here.
    let mut checked = 0;
    for p in variables::parameters() {
        // The next number below the minimum and above the maximum: an open bound at the same
        // number, or a stand-in, would accept it.
        for outside in [p.min.next_down(), p.max.next_up()] {
            let mut q = Parameters::set_a();
            match &p.kind {
                variables::ParamKind::Real(_, set) => set(&mut q, outside),
                // One step beyond for integers, where the type holds it.
                variables::ParamKind::Integer(_, set) if p.name != "seed" => {
                    let v = if outside < p.min { p.min as i64 - 1 } else { p.max as i64 + 1 };
                    if v < 0 {
                        continue;
                    }
                    set(&mut q, v as i32)
                }
                _ => continue,
            }
            match check_ranges(&q) {
                Err(e) => assert_eq!(e.name, p.name, "{} just outside its range: the library names {} ({e})", p.name, e.name),
                Ok(()) => panic!("{} = {outside} lies outside the FMU's range [{}, {}] but the library accepts it", p.name, p.min, p.max),
            }
            checked += 1;
        }
    }
    assert!(checked > 50, "{checked} bounds checked");
}

#[test]
fn a_bad_combination_is_reported_by_the_model_with_the_variable_name() {
    let mut values = table().start_values();
    values.set(table().index("pinion.teeth"), Value::Integer(12));
    // A typed error: the variable, its value and the allowed range, as the layer logs them.
    let e = GearDynFmu::build(&values).err().unwrap();
    assert!(matches!(&e, ModelError::OutOfRange { name, value, .. } if name == "pinion.teeth" && value == "12"), "{e:?}");
    let text = e.to_string();
    assert!(text.starts_with("pinion.teeth = 12") && text.contains("allowed"), "{text}");
    let mut values = table().start_values();
    values.set(table().index("fault.diameter"), Value::Real(9e-3));
    assert!(GearDynFmu::build(&values).err().unwrap().to_string().starts_with("fault.diameter = 0.009"));
}

#[test]
fn guid_follows_the_interface() {
    let info = GearDynFmu::info();
    let vars = table().vars();
    let g = interface_guid(info, vars);
    assert_eq!(g, interface_guid(info, vars));
    assert!(fmu::model_description().contains(&format!("guid=\"{g}\"")));
    let mut changed: Vec<_> = vars.to_vec();
    changed[5].vr += 1000;
    assert_ne!(g, interface_guid(info, &changed));
    let mut renamed: Vec<_> = vars.to_vec();
    renamed[0].name = "motor.velocity";
    assert_ne!(g, interface_guid(info, &renamed));
    let mut described: Vec<_> = vars.to_vec();
    described[0].description = "another text";
    assert_eq!(g, interface_guid(info, &described), "descriptions are not interface");
    // Nor are start values: one binary serves case FMUs with other defaults (fmi2::start_file).
    let mut started: Vec<_> = vars.to_vec();
    let i = table().index("fault.diameter");
    started[i].start = geardyn::fmi_layer::Start::Real(3e-3);
    assert_eq!(g, interface_guid(info, &started), "start values are not interface");
}

#[test]
fn every_real_has_an_si_unit_declared_in_unit_definitions() {
    let units: HashSet<_> = variables::UNITS.iter().map(|u| u.name).collect();
    for v in table().vars() {
        if let Some(u) = v.unit {
            assert!(units.contains(u), "{}: unit {u} not declared", v.name);
        }
        if let Some(d) = v.display_unit {
            let unit = variables::UNITS.iter().find(|u| Some(u.name) == v.unit).unwrap();
            assert!(unit.display.iter().any(|(n, _)| *n == d), "{}: display unit {d} not of {:?}", v.name, v.unit);
        }
    }
    // Display factors are right: 1 rad/s = 60/(2 pi) rpm, 1 rad = 180/pi deg.
    let f = |u: &str, d: &str| variables::UNITS.iter().find(|x| x.name == u).unwrap().display.iter().find(|x| x.0 == d).unwrap().1;
    assert!((f("rad/s", "rpm") - 60.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
    assert!((f("rad", "deg") - 180.0 / std::f64::consts::PI).abs() < 1e-12);
}

#[test]
fn outputs_published_after_build_are_the_library_outputs() {
    let values = table().start_values();
    let m = GearDynFmu::build(&values).unwrap();
    let mut v: Values = values.clone();
    m.publish(&mut v);
    let sim = geardyn::model::Simulation::new(Parameters::set_a()).unwrap();
    assert_eq!(v.real(table().index("mesh.force")), sim.outputs().mesh_force);
    assert_eq!(v.real(table().index("contact_ratio")), sim.geometry().contact_ratio);
    assert_eq!(v.real(table().index("gear.f_Ha")), 28e-6);
}

#[test]
fn contact_models_come_from_one_table_and_unknown_values_are_refused() {
    use geardyn::model::parameters::CONTACT_MODELS;
    use geardyn::model::ContactModel;
    let xml = fmu::model_description();
    for (law, (name, value, _)) in CONTACT_MODELS {
        assert_eq!(ContactModel::from_value(value).unwrap(), law);
        assert!(xml.contains(&format!(r#"<Item name="{name}" value="{value}""#)), "{name} missing from the XML");
    }
    // A value outside the table decodes to an error naming the variable, not to a default law.
    let mut values = table().start_values();
    values.set(table().index("mesh.contact_model"), geardyn::fmi_layer::Value::Integer(3));
    let err = fmu::parameters_from(&values).unwrap_err().to_string();
    assert!(err.contains("mesh.contact_model = 3") && err.contains("1 = unilateral") && err.contains("2 = linear"), "{err}");
}

#[test]
fn start_value_files_are_read_as_set_calls_would_check_them() {
    use geardyn::fmi_layer::start_file::{parse, uri_to_path};
    let enum_items = |t: &str| geardyn::fmi_layer::enum_items::<GearDynFmu>(t);
    let ok = parse(
        table(),
        "# a case\nfault.diameter = 0.003\nmesh.contact_model = 2\nmesh.corner_contact = false\n\nseed = 7 # trailing\n",
        &enum_items,
    )
    .unwrap();
    let names: Vec<&str> = ok.iter().map(|(i, _)| table().vars()[*i].name).collect();
    assert_eq!(names, ["fault.diameter", "mesh.contact_model", "mesh.corner_contact", "seed"]);
    assert_eq!(ok[0].1, Value::Real(0.003));
    assert_eq!(ok[2].1, Value::Boolean(false));
    for (text, expected) in [
        ("gear.grade = 0", "line 1: gear.grade = 0 is out of range: allowed [1, 12]"),
        ("no.such = 1", "no variable named \"no.such\""),
        ("mesh.force = 1", "mesh.force is not a parameter or an input"),
        ("mesh.contact_model = 3", "mesh.contact_model = 3 is out of range: allowed [1, 2]"),
        ("seed = 1.5", "is not an integer"),
        ("fault.diameter 0.003", "expected `name = value`"),
    ] {
        let err = parse(table(), text, &enum_items).unwrap_err();
        assert!(err.contains(expected), "{text}: {err}");
    }
    assert_eq!(uri_to_path("file:///tmp/a%20b/resources").unwrap(), std::path::PathBuf::from("/tmp/a b/resources"));
    assert_eq!(uri_to_path("file:/tmp/r").unwrap(), std::path::PathBuf::from("/tmp/r"));
    assert_eq!(uri_to_path("file://localhost/tmp/r").unwrap(), std::path::PathBuf::from("/tmp/r"));
    assert!(uri_to_path("http://example/r").is_none());
}

#[test]
fn a_case_description_changes_only_its_start_values() {
    let base = fmu::model_description();
    let case = geardyn::fmi_layer::fmi2::model_description_with::<GearDynFmu>(&[("fault.diameter", Value::Real(0.003))]).unwrap();
    let diff: Vec<(&str, &str)> = base.lines().zip(case.lines()).filter(|(a, b)| a != b).collect();
    assert_eq!(diff.len(), 1, "{diff:?}");
    assert!(diff[0].1.contains(r#"start="0.003""#), "{diff:?}");
}
