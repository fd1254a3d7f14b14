//! Parts of modelDescription.xml that FMI 2.0 and FMI 3.0 write alike: the unit definitions, the
//! log categories and the default experiment, variability names, and a row's range and start.

use std::fmt::Write;

use crate::model::ModelInfo;
use crate::table::{esc, num, Start, VarType, Variability, Variable};

pub(crate) fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

/// A row's min, max and (non-String) start attributes, as both versions write them.
pub(crate) fn range_and_start(v: &Variable) -> String {
    let mut attrs = String::new();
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
        Start::String(_) | Start::None => {}
    }
    attrs
}

pub(crate) fn unit_definitions(w: &mut String, info: &ModelInfo) {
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
}

pub(crate) fn log_categories_and_experiment(w: &mut String, info: &ModelInfo) {
    let _ = writeln!(w, "  <LogCategories>");
    for (name, desc) in info.log_categories {
        let _ = writeln!(w, r#"    <Category name="{}" description="{}"/>"#, esc(name), esc(desc));
    }
    let _ = writeln!(w, "  </LogCategories>");
    let (start, stop, step) = info.default_experiment;
    let _ = writeln!(w, r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#, num(start), num(stop), num(step));
}
