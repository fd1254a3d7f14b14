//! The variable table and what is written from it: lookups, start values, the interface GUID,
//! modelDescription.xml as an XML reader sees it, the documentation page and the start file.
mod common;

use common::*;
use fmi_layer::table::interface_guid;
use fmi_layer::*;
use quick_xml::events::Event;

#[test]
fn lookups_by_value_reference_and_name_and_typed_start_values() {
    let t = <Counter as CoSimulation>::table();
    assert_eq!(t.index_of_vr(3), Some(2));
    assert_eq!(t.index_of_vr(99), None);
    assert_eq!(t.lookup("y"), Some(3));
    assert_eq!(t.lookup("nope"), None);
    let v = t.start_values();
    assert_eq!(v.0, vec![Value::Real(0.0), Value::Real(1.0), Value::Real(1.0), Value::Real(0.0)]);
    assert_eq!(VARS[1].range_text(), "[0, 10]");
    assert_eq!(VARS[1].variability, Variability::Fixed);
    assert_eq!(VARS[0].variability, Variability::Continuous);
}

#[test]
fn the_guid_follows_the_interface_and_nothing_else() {
    let info = Counter::info_static();
    let base = interface_guid(info, &VARS);
    assert_eq!(base, interface_guid(info, &VARS), "deterministic");
    let mut described = VARS;
    described[0].description = "another text";
    described[1].start = Start::Real(5.0);
    assert_eq!(interface_guid(info, &described), base, "descriptions and start values stay out");
    let changes: [fn(&mut [Variable; 4]); 5] =
        [|v| v[0].name = "w", |v| v[1].vr = 9, |v| v[1].max = Some(11.0), |v| v[3].unit = Some("m"), |v| v[2].causality = Causality::Input];
    for (k, change) in changes.iter().enumerate() {
        let mut vars = VARS;
        change(&mut vars);
        assert_ne!(interface_guid(info, &vars), base, "change {k} kept the GUID");
    }
}

#[test]
fn the_model_description_reads_back_as_the_table_says() {
    let xml = fmi2::model_description::<Counter>();
    let mut reader = quick_xml::Reader::from_str(&xml);
    let (mut names, mut outputs, mut in_outputs, mut xml_guid) = (vec![], vec![], false, String::new());
    loop {
        match reader.read_event().expect("well-formed") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes()
                        .flatten()
                        .find(|a| a.key.as_ref() == k.as_bytes())
                        .map(|a| String::from_utf8_lossy(&a.value).into_owned())
                };
                match e.name().as_ref() {
                    b"fmiModelDescription" => xml_guid = attr("guid").unwrap(),
                    b"ScalarVariable" => {
                        names.push((attr("name").unwrap(), attr("valueReference").unwrap(), attr("causality").unwrap(), attr("initial")))
                    }
                    b"Outputs" => in_outputs = true,
                    b"Unknown" if in_outputs => outputs.push(attr("index").unwrap()),
                    _ => {}
                }
            }
            Event::End(e) if e.name().as_ref() == b"Outputs" => in_outputs = false,
            _ => {}
        }
    }
    assert_eq!(xml_guid, guid::<Counter>());
    let expect: Vec<(String, String, String, Option<String>)> = VARS
        .iter()
        .map(|v| {
            let c = match v.causality {
                Causality::Input => "input",
                Causality::Parameter => "parameter",
                Causality::Output => "output",
                Causality::CalculatedParameter => "calculatedParameter",
            };
            (v.name.to_string(), v.vr.to_string(), c.to_string(), v.initial().map(str::to_string))
        })
        .collect();
    assert_eq!(names, expect);
    assert_eq!(outputs, vec!["4".to_string()], "the output y is variable 4 and listed");
    // Inputs carry no initial attribute (FMI 2.0 §2.2.7).
    assert_eq!(names[0].3, None);
}

#[test]
fn other_start_values_change_the_xml_but_not_the_guid() {
    let with = fmi2::model_description_with::<Counter>(&[("k", Value::Real(4.5))]).unwrap();
    let plain = fmi2::model_description::<Counter>();
    assert!(with.contains(r#"start="4.5""#) && !plain.contains(r#"start="4.5""#));
    assert!(with.contains(&guid::<Counter>()));
    assert!(fmi2::model_description_with::<Counter>(&[("k", Value::Real(40.0))]).is_err(), "out of range");
    assert!(fmi2::model_description_with::<Counter>(&[("y", Value::Real(1.0))]).is_err(), "an output has no start");
}

#[test]
fn the_documentation_lists_every_variable() {
    let html = documentation::<Counter>("<p>intro</p>");
    assert!(html.contains("<p>intro</p>"));
    for v in VARS {
        assert!(html.contains(&format!("<code>{}</code>", v.name)), "{}", v.name);
    }
}

const SIZE: Variable = Variable {
    ty: VarType::Integer,
    start: Start::Integer(4),
    min: Some(1.0),
    max: Some(64.0),
    ..Variable::real("n", 5, Causality::Parameter, 0.0, "", "array size")
};

fn rows_with_size() -> Vec<Variable> {
    let mut rows = VARS.to_vec();
    rows.push(SIZE);
    rows
}

fn array(vr: u32, length: ArrayLength) -> ArrayVariable {
    ArrayVariable { name: "a", vr, unit: None, display_unit: None, description: "an array", length }
}

#[test]
fn arrays_resolve_their_rows_and_mark_their_size_structural() {
    let t = VariableTable::owning(rows_with_size())
        .with_arrays(&[array(10, ArrayLength::Of(&["u", "y"])), ArrayVariable { name: "b", ..array(11, ArrayLength::SizedBy("n")) }]);
    assert_eq!(t.index_of_array_vr(10), Some(0));
    assert_eq!(t.index_of_array_vr(11), Some(1));
    assert_eq!(t.index_of_array_vr(5), None, "a scalar's value reference is no array's");
    assert_eq!(t.array_elements(0), &[0, 3]);
    assert!(t.array_elements(1).is_empty());
    assert_eq!((0..5).filter(|&i| t.is_structural(i)).collect::<Vec<_>>(), [4]);
    // The arrays are part of the FMI 3.0 token, and each of their facts is.
    let info = Counter::info_static();
    let token = table::interface_guid_with_arrays(info, t.vars(), t.arrays());
    assert_ne!(token, interface_guid(info, t.vars()));
    let mut other = t.arrays().to_vec();
    other[1].length = ArrayLength::Of(&["u"]);
    assert_ne!(table::interface_guid_with_arrays(info, t.vars(), &other), token);
}

#[test]
#[should_panic(expected = "value reference 3 is taken")]
fn an_array_may_not_take_a_scalar_s_value_reference() {
    let _ = VariableTable::owning(rows_with_size()).with_arrays(&[array(3, ArrayLength::Of(&["u"]))]);
}

#[test]
#[should_panic(expected = "is not a fixed Integer parameter with min >= 1")]
fn an_array_is_sized_only_by_an_integer_parameter() {
    let _ = VariableTable::owning(rows_with_size()).with_arrays(&[array(10, ArrayLength::SizedBy("k"))]);
}

#[test]
#[should_panic(expected = "is not a fixed Integer parameter with min >= 1")]
fn an_array_is_not_sized_by_a_tunable_parameter() {
    let mut rows = rows_with_size();
    rows[4].variability = Variability::Tunable;
    let _ = VariableTable::owning(rows).with_arrays(&[array(10, ArrayLength::SizedBy("n"))]);
}

#[test]
#[should_panic(expected = "no variable named w")]
fn an_array_names_only_rows_of_the_table() {
    let _ = VariableTable::owning(rows_with_size()).with_arrays(&[array(10, ArrayLength::Of(&["w"]))]);
}

#[test]
fn the_fmi3_description_declares_the_arrays_with_their_dimensions_and_time() {
    let t = VariableTable::owning(rows_with_size())
        .with_arrays(&[array(10, ArrayLength::Of(&["u", "y"])), ArrayVariable { name: "b", ..array(11, ArrayLength::SizedBy("n")) }]);
    let xml = fmi_layer::fmi3::xml::model_description(Counter::info_static(), &t, t.vars(), "{token}");
    assert!(xml.contains(r#"<UInt64 name="n" valueReference="5" description="array size" causality="structuralParameter""#), "{xml}");
    assert!(xml.contains(r#"<Dimension start="2"/>"#) && xml.contains(r#"<Dimension valueReference="5"/>"#), "{xml}");
    assert!(xml.contains(r#"name="time" valueReference="0""#) && xml.contains(r#"causality="independent""#), "{xml}");
    assert!(xml.contains(r#"<Output valueReference="10"/>"#) && xml.contains(r#"<Output valueReference="11"/>"#), "{xml}");
    // Well-formed, as an XML reader sees it.
    let mut r = quick_xml::Reader::from_str(&xml);
    loop {
        match r.read_event().expect("well-formed") {
            Event::Eof => break,
            _ => continue,
        }
    }
}
