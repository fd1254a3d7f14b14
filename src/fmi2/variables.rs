//! The variable table's types and the modelDescription.xml produced from it. Generic: a model
//! hands in its table; nothing here knows what the variables mean.

use std::fmt::Write;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    /// An Integer-valued enumeration of the named type.
    Enumeration(&'static str),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    None,
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// One row of the table: everything the XML, the get/set code and the checks need.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub vr: u32,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub start: Start,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    /// Inclusive range; None is unbounded.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: &'static str,
}

impl Variable {
    /// `initial` attribute (FMI 2.0 §2.2.7 table of allowed combinations): none for inputs,
    /// which must not carry one.
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality {
            Causality::Parameter => Some("exact"),
            Causality::Input => None,
            Causality::CalculatedParameter | Causality::Output => Some("calculated"),
        }
    }

    /// The allowed range as people read it, e.g. `[1, 12]`.
    pub fn range_text(&self) -> String {
        let f = |x: Option<f64>, inf: &str| x.map_or(inf.to_string(), |v| format!("{v}"));
        format!("[{}, {}]", f(self.min, "-inf"), f(self.max, "inf"))
    }
}

/// A unit with SI base exponents (kg, m, s, rad) and display units `(name, factor)`:
/// display value = factor x value.
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub display: &'static [(&'static str, f64)],
}

#[derive(Clone, Copy, Debug)]
pub struct EnumType {
    pub name: &'static str,
    pub items: &'static [(&'static str, i32, &'static str)],
}

/// The model's fixed facts for the XML.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    pub default_experiment: (f64, f64, f64),
    pub log_categories: &'static [(&'static str, &'static str)],
    pub units: &'static [Unit],
    pub enum_types: &'static [EnumType],
}

/// GUID from everything in the interface but the descriptions and the start values (two FNV-1a
/// 64-bit hashes), so it changes whenever the interface does, and only then. Start values are
/// left out so that one binary serves FMUs with other defaults (see `start_file`).
pub fn interface_guid(info: &ModelInfo, vars: &[Variable]) -> String {
    let mut text = String::new();
    let _ = write!(text, "{}|{}|", info.model_name, info.model_identifier);
    for v in vars {
        let _ = write!(
            text,
            "{}:{}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?}:{:?};",
            v.name, v.vr, v.ty, v.causality, v.variability, v.unit, v.display_unit, v.min, v.max
        );
    }
    for e in info.enum_types {
        let _ = write!(text, "{}{:?};", e.name, e.items.iter().map(|i| (i.0, i.1)).collect::<Vec<_>>());
    }
    let fnv = |seed: u64| text.bytes().fold(seed, |h, b| (h ^ b as u64).wrapping_mul(0x100000001b3));
    let (a, b) = (fnv(0xcbf29ce484222325), fnv(0x84222325cbf29ce4));
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Shortest text that reads back to the same f64.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// modelDescription.xml for FMI 2.0 Co-Simulation.
pub fn model_description(info: &ModelInfo, vars: &[Variable]) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" version="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(info.model_name),
        interface_guid(info, vars),
        esc(info.description),
        esc(info.version),
        esc(info.generation_tool)
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        info.model_identifier
    );
    let _ = writeln!(w, "  <UnitDefinitions>");
    for u in info.units {
        let _ = writeln!(w, r#"    <Unit name="{}">"#, esc(u.name));
        let mut base = String::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(base, r#" {k}="{e}""#);
            }
        }
        let _ = writeln!(w, "      <BaseUnit{base}/>");
        for (name, factor) in u.display {
            let _ = writeln!(w, r#"      <DisplayUnit name="{}" factor="{}"/>"#, esc(name), num(*factor));
        }
        let _ = writeln!(w, "    </Unit>");
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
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
    let _ = writeln!(w, "  <LogCategories>");
    for (name, desc) in info.log_categories {
        let _ = writeln!(w, r#"    <Category name="{}" description="{}"/>"#, esc(name), esc(desc));
    }
    let _ = writeln!(w, "  </LogCategories>");
    let (start, stop, step) = info.default_experiment;
    let _ = writeln!(w, r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#, num(start), num(stop), num(step));
    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in vars.iter().enumerate() {
        let caus = match v.causality {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let var = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        };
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
        let int_like = matches!(v.ty, VarType::Integer | VarType::Enumeration(_));
        for (k, b) in [("min", v.min), ("max", v.max)] {
            if let Some(b) = b {
                let text = if int_like { format!("{}", b as i64) } else { num(b) };
                let _ = write!(attrs, r#" {k}="{text}""#);
            }
        }
        match v.start {
            Start::Real(s) => {
                let _ = write!(attrs, r#" start="{}""#, num(s));
            }
            Start::Integer(s) => {
                let _ = write!(attrs, r#" start="{s}""#);
            }
            Start::Boolean(s) => {
                let _ = write!(attrs, r#" start="{s}""#);
            }
            Start::String(s) => {
                let _ = write!(attrs, r#" start="{}""#, esc(s));
            }
            Start::None => {}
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

/// The variable list as an HTML page (the FMU's documentation/index.html).
pub fn documentation_html(info: &ModelInfo, vars: &[Variable], intro_html: &str) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\
         <style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}td,th{{border-bottom:1px solid #ccc;padding:2px 8px;text-align:left}}</style>\
         </head><body><h1>{0}</h1><p>{1}</p>{2}<h2>Variables</h2><table><tr><th>name</th><th>vr</th><th>type</th><th>causality</th><th>unit (display)</th><th>start</th><th>range</th><th>description</th></tr>\n",
        esc(info.model_name),
        esc(info.description),
        intro_html
    );
    for v in vars {
        let start = match v.start {
            Start::None => String::new(),
            Start::Real(x) => num(x),
            Start::Integer(x) => x.to_string(),
            Start::Boolean(x) => x.to_string(),
            Start::String(x) => esc(x),
        };
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let range = if v.min.is_some() || v.max.is_some() { v.range_text() } else { String::new() };
        let _ = writeln!(
            h,
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}</td><td>{:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(v.name),
            v.vr,
            v.ty,
            v.causality,
            esc(&unit),
            start,
            range,
            esc(v.description)
        );
    }
    h.push_str("</table></body></html>\n");
    h
}
