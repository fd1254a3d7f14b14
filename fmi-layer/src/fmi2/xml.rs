//! modelDescription.xml for FMI 2.0 Co-Simulation, written from a model's facts and table.

use std::fmt::Write;

use crate::model::ModelInfo;
use crate::table::{esc, Causality, Start, VarType, Variable};
use crate::xml_parts;

/// modelDescription.xml for FMI 2.0 Co-Simulation.
pub fn model_description(info: &ModelInfo, vars: &[Variable]) -> String {
    let caps = info.capabilities;
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" version="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(info.model_name),
        crate::table::interface_guid(info, vars),
        esc(info.description),
        esc(info.version),
        esc(info.generation_tool)
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="{}" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="{}" canSerializeFMUstate="{}" providesDirectionalDerivative="false"/>"#,
        info.model_identifier,
        caps.variable_step,
        caps.get_set_state,
        caps.get_set_state && caps.serialize_state
    );
    xml_parts::unit_definitions(w, info);
    if !info.enum_types.is_empty() {
        let _ = writeln!(w, "  <TypeDefinitions>");
        for e in info.enum_types {
            let _ = writeln!(w, r#"    <SimpleType name="{}">"#, esc(e.name));
            let _ = writeln!(w, "      <Enumeration>");
            for (name, value, desc) in e.items {
                let _ = writeln!(w, r#"        <Item name="{}" value="{}" description="{}"/>"#, esc(name), value, esc(desc));
            }
            let _ = writeln!(w, "      </Enumeration>");
            let _ = writeln!(w, "    </SimpleType>");
        }
        let _ = writeln!(w, "  </TypeDefinitions>");
    }
    xml_parts::log_categories_and_experiment(w, info);
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let caus = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let var = xml_parts::variability(v.variability);
        let _ = writeln!(w, "    <!-- {} -->", i + 1);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{caus}" variability="{var}"{}>"#,
            esc(v.name),
            v.vr,
            esc(v.description),
            v.initial().map(|i| format!(r#" initial="{i}""#)).unwrap_or_default()
        );
        let mut attrs = String::new();
        if let VarType::Enumeration(t) = v.ty {
            let _ = write!(attrs, r#" declaredType="{t}""#);
        }
        if let Some(u) = v.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        if let Some(u) = v.display_unit {
            let _ = write!(attrs, r#" displayUnit="{}""#, esc(u));
        }
        attrs.push_str(&xml_parts::range_and_start(v));
        if let Start::String(s) = v.start {
            let _ = write!(attrs, r#" start="{}""#, esc(s));
        }
        let tag = match v.ty {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration(_) => "Enumeration",
        };
        let _ = writeln!(w, "      <{tag}{attrs}/>");
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let outputs: Vec<usize> = vars.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output).map(|(i, _)| i + 1).collect();
    let _ = writeln!(w, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
    }
    let _ = writeln!(w, "    </Outputs>");
    let _ = writeln!(w, "    <InitialUnknowns>");
    for (i, v) in vars.iter().enumerate() {
        if matches!(v.causality, Causality::Output | Causality::CalculatedParameter) {
            let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, i + 1);
        }
    }
    let _ = writeln!(w, "    </InitialUnknowns>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
