//! modelDescription.xml for FMI 3.0 Co-Simulation, written from a model's facts and table: the
//! same rows as FMI 2.0's, under FMI 3.0's types (Float64, Int32, Enumeration, Boolean, String;
//! UInt64 structural parameters), and the table's arrays with their dimensions.

use std::fmt::Write;

use crate::model::ModelInfo;
use crate::table::{esc, ArrayLength, Causality, Start, VarType, Variable, VariableTable};
use crate::xml_parts;

/// The declared type that carries a Float64's unit and display unit. FMI 3.0 lets a variable name
/// them itself too, but importers differ there (fmi-rs 0.8 reads them only from a type), while
/// every importer reads a declared type.
fn float_type(unit: &str, display: Option<&str>) -> String {
    match display {
        Some(d) => format!("{unit}:{d}"),
        None => unit.to_string(),
    }
}

/// modelDescription.xml for FMI 3.0 Co-Simulation of `vars` (the table's rows, or rows with other
/// start values) and the table's arrays.
pub fn model_description(info: &ModelInfo, table: &VariableTable, vars: &[Variable], token: &str) -> String {
    let caps = info.capabilities;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{token}" description="{}" version="{}" generationTool="{}" variableNamingConvention="structured">"#,
        esc(info.model_name),
        esc(info.description),
        esc(info.version),
        esc(info.generation_tool)
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="{}" canSerializeFMUState="{}" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="{}" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        info.model_identifier,
        caps.get_set_state,
        caps.get_set_state && caps.serialize_state,
        caps.variable_step
    );
    xml_parts::unit_definitions(w, info);
    let has_seconds = info.units.iter().any(|u| u.name == "s");
    // The unit pairs of the Float64 variables, in order of first use: one Float64Type each.
    let mut floats: Vec<(&str, Option<&str>)> = vec![];
    let pairs = vars.iter().filter(|v| v.ty == VarType::Real).filter_map(|v| v.unit.map(|u| (u, v.display_unit)));
    let array_pairs = (0..table.arrays().len()).filter_map(|k| match table.array_units(k) {
        (Some(u), d) => Some((u, d)),
        (None, _) => None,
    });
    for p in has_seconds.then_some(("s", None)).into_iter().chain(pairs).chain(array_pairs) {
        if !floats.contains(&p) {
            floats.push(p);
        }
    }
    if !info.enum_types.is_empty() || !floats.is_empty() {
        let _ = writeln!(w, "  <TypeDefinitions>");
        for (unit, display) in &floats {
            let d = display.map(|d| format!(r#" displayUnit="{}""#, esc(d))).unwrap_or_default();
            let _ = writeln!(w, r#"    <Float64Type name="{}" unit="{}"{d}/>"#, esc(&float_type(unit, *display)), esc(unit));
        }
        for e in info.enum_types {
            let _ = writeln!(w, r#"    <EnumerationType name="{}">"#, esc(e.name));
            for (name, value, desc) in e.items {
                let _ = writeln!(w, r#"      <Item name="{}" value="{}" description="{}"/>"#, esc(name), value, esc(desc));
            }
            let _ = writeln!(w, "    </EnumerationType>");
        }
        let _ = writeln!(w, "  </TypeDefinitions>");
    }
    xml_parts::log_categories_and_experiment(w, info);
    let _ = writeln!(w, "  <ModelVariables>");
    // The one independent variable FMI 3.0 requires; in seconds where the model defines "s".
    let unit = if has_seconds { r#" declaredType="s""# } else { "" };
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{}" description="simulation time" causality="independent" variability="continuous"{unit}/>"#,
        super::instance::time_vr(table)
    );
    for (i, v) in vars.iter().enumerate() {
        let structural = table.is_structural(i);
        let caus = match v.causality {
            Causality::Parameter if structural => "structuralParameter",
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let tag = match v.ty {
            VarType::Real => "Float64",
            VarType::Integer if structural => "UInt64",
            VarType::Integer => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration(_) => "Enumeration",
        };
        let mut attrs = format!(
            r#" name="{}" valueReference="{}" description="{}" causality="{caus}" variability="{}""#,
            esc(v.name),
            v.vr,
            esc(v.description),
            xml_parts::variability(v.variability)
        );
        if let Some(init) = v.initial() {
            let _ = write!(attrs, r#" initial="{init}""#);
        }
        match (v.ty, v.unit) {
            (VarType::Enumeration(t), _) => {
                let _ = write!(attrs, r#" declaredType="{t}""#);
            }
            (VarType::Real, Some(u)) => {
                let _ = write!(attrs, r#" declaredType="{}""#, esc(&float_type(u, v.display_unit)));
            }
            _ => {}
        }
        attrs.push_str(&xml_parts::range_and_start(v));
        // A String's start is an element in FMI 3.0.
        if let Start::String(s) = v.start {
            let _ = writeln!(w, "    <{tag}{attrs}>");
            let _ = writeln!(w, r#"      <Start value="{}"/>"#, esc(s));
            let _ = writeln!(w, "    </{tag}>");
            continue;
        }
        let _ = writeln!(w, "    <{tag}{attrs}/>");
    }
    for (k, a) in table.arrays().iter().enumerate() {
        // An array of rows takes their unit; an array the model fills, its own.
        let (unit, display) = table.array_units(k);
        let mut attrs = format!(
            r#" name="{}" valueReference="{}" description="{}" causality="output" variability="continuous" initial="calculated""#,
            esc(a.name),
            a.vr,
            esc(a.description)
        );
        if let Some(u) = unit {
            let _ = write!(attrs, r#" declaredType="{}""#, esc(&float_type(u, display)));
        }
        let dimension = match a.length {
            ArrayLength::Of(names) => format!(r#"<Dimension start="{}"/>"#, names.len()),
            ArrayLength::SizedBy(name) => format!(r#"<Dimension valueReference="{}"/>"#, vars[table.index(name)].vr),
        };
        let _ = writeln!(w, "    <Float64{attrs}>");
        let _ = writeln!(w, "      {dimension}");
        let _ = writeln!(w, "    </Float64>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs = vars.iter().filter(|v| v.causality == Causality::Output).map(|v| v.vr).chain(table.arrays().iter().map(|a| a.vr));
    let outputs: Vec<u32> = outputs.collect();
    for vr in &outputs {
        let _ = writeln!(w, r#"    <Output valueReference="{vr}"/>"#);
    }
    let calculated = vars.iter().filter(|v| v.causality == Causality::CalculatedParameter).map(|v| v.vr);
    for vr in outputs.iter().copied().chain(calculated) {
        let _ = writeln!(w, r#"    <InitialUnknown valueReference="{vr}"/>"#);
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
