//! The variable table: one row per variable, the single source of truth for value references,
//! the model description, the get/set code and the range checks. Version-neutral and generic: a
//! model hands in its rows; nothing here knows what the variables mean.

use std::collections::HashMap;
use std::fmt::Write;

use serde::{Deserialize, Serialize};

use crate::model::ModelInfo;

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

    /// A Real variable (unit "" for none), fixed if a parameter and continuous otherwise, without a
    /// display unit or range (add them with `display` and `range`): short rows for small models.
    /// `start` is kept for parameters and inputs only: outputs and calculated parameters are
    /// `initial="calculated"` and carry no start (FMI 2.0 §2.2.7).
    pub const fn real(
        name: &'static str,
        vr: u32,
        causality: Causality,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        let variability = match causality {
            Causality::Parameter | Causality::CalculatedParameter => Variability::Fixed,
            Causality::Input | Causality::Output => Variability::Continuous,
        };
        let start = match causality {
            Causality::Parameter | Causality::Input => Start::Real(start),
            Causality::CalculatedParameter | Causality::Output => Start::None,
        };
        Variable {
            name,
            vr,
            ty: VarType::Real,
            causality,
            variability,
            start,
            unit: if unit.is_empty() { None } else { Some(unit) },
            display_unit: None,
            min: None,
            max: None,
            description,
        }
    }
    pub const fn display(mut self, unit: &'static str) -> Self {
        self.display_unit = Some(unit);
        self
    }
    pub const fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// The allowed range as people read it, e.g. `[1, 12]`.
    pub fn range_text(&self) -> String {
        let f = |x: Option<f64>, inf: &str| x.map_or(inf.to_string(), |v| format!("{v}"));
        format!("[{}, {}]", f(self.min, "-inf"), f(self.max, "inf"))
    }
}

/// An array of Real outputs (FMI 3.0; FMI 2.0 has no arrays and does not show them): its
/// values are its scalar rows', or the model's (`CoSimulation::read_array`).
#[derive(Clone, Copy, Debug)]
pub struct ArrayVariable {
    pub name: &'static str,
    pub vr: u32,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    pub length: ArrayLength,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArrayLength {
    /// The values of these scalar Real rows, in order: a vector beside its components.
    Of(&'static [&'static str]),
    /// As many values as this Integer parameter says, filled by the model. The parameter is a
    /// structural parameter (FMI 3.0: UInt64, settable only before initialisation).
    SizedBy(&'static str),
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

/// GUID from everything in the interface but the descriptions and the start values (two FNV-1a
/// 64-bit hashes), so it changes whenever the interface does, and only then. Start values are
/// left out so that one binary serves FMUs with other defaults (see `start_file`).
pub fn interface_guid(info: &ModelInfo, vars: &[Variable]) -> String {
    interface_guid_with_arrays(info, vars, &[])
}

/// The interface GUID of scalars and arrays (FMI 3.0's instantiationToken); without arrays it is
/// `interface_guid`'s.
pub fn interface_guid_with_arrays(info: &ModelInfo, vars: &[Variable], arrays: &[ArrayVariable]) -> String {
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
    for a in arrays {
        let _ = write!(text, "[]{}:{}:{:?}:{:?}:{:?};", a.name, a.vr, a.unit, a.display_unit, a.length);
    }
    let fnv = |seed: u64| text.bytes().fold(seed, |h, b| (h ^ b as u64).wrapping_mul(0x100000001b3));
    let (a, b) = (fnv(0xcbf29ce484222325), fnv(0x84222325cbf29ce4));
    format!("{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}", a >> 32, (a >> 16) & 0xffff, a & 0xffff, b >> 48, b & 0xffff_ffff_ffff)
}

pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Shortest text that reads back to the same f64.
pub(crate) fn num(x: f64) -> String {
    format!("{x:?}")
}

/// A variable's current value, in the table's order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// The table with its lookups. Its rows are borrowed from the table (`vars()`), never handed out
/// as `'static`: a table built at run time frees them when it is dropped (at unload), and a
/// borrow cannot outlive that.
///
/// ```compile_fail
/// use fmi_layer::{Causality, Variable, VariableTable};
/// let table = VariableTable::owning(vec![Variable::real("x", 1, Causality::Output, 0.0, "", "x")]);
/// let rows: &'static [Variable] = table.vars(); // the rows would outlive the table
/// drop(table);
/// println!("{}", rows[0].name);
/// ```
pub struct VariableTable {
    rows: Rows,
    by_vr: HashMap<u32, usize>,
    by_name: HashMap<&'static str, usize>,
    arrays: Vec<ArrayVariable>,
    /// Per array: the rows of its elements (`ArrayLength::Of`), or none.
    elements: Vec<Vec<usize>>,
    arrays_by_vr: HashMap<u32, usize>,
    /// Per row: it sizes an array.
    structural: Vec<bool>,
}

/// Rows a model wrote as a constant, or rows built at run time that the table owns.
enum Rows {
    Static(&'static [Variable]),
    Owned(Box<[Variable]>),
}

impl VariableTable {
    pub fn new(vars: &'static [Variable]) -> Self {
        Self::from_rows(Rows::Static(vars))
    }

    /// A table of rows built at run time; they live as long as the table (a `Global`, freed at
    /// unload).
    pub fn owning(rows: Vec<Variable>) -> Self {
        Self::from_rows(Rows::Owned(rows.into_boxed_slice()))
    }

    fn from_rows(rows: Rows) -> Self {
        let vars: &[Variable] = match &rows {
            Rows::Static(v) => v,
            Rows::Owned(v) => v,
        };
        let by_vr = vars.iter().enumerate().map(|(i, v)| (v.vr, i)).collect();
        let by_name = vars.iter().enumerate().map(|(i, v)| (v.name, i)).collect();
        let structural = vec![false; vars.len()];
        VariableTable { rows, by_vr, by_name, arrays: vec![], elements: vec![], arrays_by_vr: HashMap::new(), structural }
    }

    /// The table with arrays beside its rows. Panics (a programming error, caught in tests) on an
    /// array whose value reference a row has, whose element is not a Real row, or whose size is
    /// not an Integer parameter.
    pub fn with_arrays(mut self, arrays: &[ArrayVariable]) -> Self {
        for a in arrays {
            assert!(
                !self.by_vr.contains_key(&a.vr) && !self.arrays_by_vr.contains_key(&a.vr),
                "array {}: value reference {} is taken",
                a.name,
                a.vr
            );
            let elements = match a.length {
                ArrayLength::Of(names) => names
                    .iter()
                    .map(|n| {
                        let i = self.index(n);
                        assert!(self.vars()[i].ty == VarType::Real, "array {}: element {n} is not Real", a.name);
                        i
                    })
                    .collect(),
                ArrayLength::SizedBy(n) => {
                    let i = self.index(n);
                    let v = &self.vars()[i];
                    // Fixed: a size that could change mid-run would need Reconfiguration Mode.
                    assert!(
                        v.ty == VarType::Integer
                            && v.causality == Causality::Parameter
                            && v.variability == Variability::Fixed
                            && v.min.is_some_and(|m| m >= 1.0),
                        "array {}: its size {n} is not a fixed Integer parameter with min >= 1",
                        a.name
                    );
                    self.structural[i] = true;
                    vec![]
                }
            };
            self.arrays_by_vr.insert(a.vr, self.arrays.len());
            self.arrays.push(*a);
            self.elements.push(elements);
        }
        self
    }

    pub fn arrays(&self) -> &[ArrayVariable] {
        &self.arrays
    }
    pub fn index_of_array_vr(&self, vr: u32) -> Option<usize> {
        self.arrays_by_vr.get(&vr).copied()
    }
    /// The rows of array `k`'s elements (empty for an array the model fills).
    pub fn array_elements(&self, k: usize) -> &[usize] {
        &self.elements[k]
    }
    /// Array `k`'s unit and display unit: its own, else its first element row's.
    pub fn array_units(&self, k: usize) -> (Option<&'static str>, Option<&'static str>) {
        let (a, first) = (&self.arrays[k], self.elements[k].first().map(|&i| &self.vars()[i]));
        (a.unit.or(first.and_then(|v| v.unit)), a.display_unit.or(first.and_then(|v| v.display_unit)))
    }
    /// Row `i` sizes an array: a structural parameter.
    pub fn is_structural(&self, i: usize) -> bool {
        self.structural[i]
    }

    /// The rows, in the model's order, for as long as the table (the misuse above, with the
    /// borrow kept within the table's life, compiles):
    ///
    /// ```
    /// use fmi_layer::{Causality, Variable, VariableTable};
    /// let table = VariableTable::owning(vec![Variable::real("x", 1, Causality::Output, 0.0, "", "x")]);
    /// let rows: &[Variable] = table.vars();
    /// assert_eq!(rows[0].name, "x");
    /// drop(table);
    /// ```
    pub fn vars(&self) -> &[Variable] {
        match &self.rows {
            Rows::Static(v) => v,
            Rows::Owned(v) => v,
        }
    }

    pub fn index_of_vr(&self, vr: u32) -> Option<usize> {
        // (lookups by value reference)
        self.by_vr.get(&vr).copied()
    }
    /// Index by name, None when no variable has it.
    pub fn lookup(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }
    /// Index by name; panics on a name not in the table (a programming error, caught in tests).
    pub fn index(&self, name: &str) -> usize {
        *self.by_name.get(name).unwrap_or_else(|| panic!("no variable named {name}"))
    }
    pub fn start_values(&self) -> Values {
        Values(
            self.vars()
                .iter()
                .map(|v| match (v.ty, v.start) {
                    (_, Start::Real(x)) => Value::Real(x),
                    (_, Start::Integer(x)) => Value::Integer(x),
                    (_, Start::Boolean(x)) => Value::Boolean(x),
                    (_, Start::String(x)) => Value::String(x.to_string()),
                    (VarType::Real, Start::None) => Value::Real(0.0),
                    (VarType::Integer | VarType::Enumeration(_), Start::None) => Value::Integer(0),
                    (VarType::Boolean, Start::None) => Value::Boolean(false),
                    (VarType::String, Start::None) => Value::String(String::new()),
                })
                .collect(),
        )
    }
}

/// All current values, indexed like the table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values(pub Vec<Value>);

impl Values {
    pub fn real(&self, i: usize) -> f64 {
        match &self.0[i] {
            Value::Real(x) => *x,
            v => panic!("variable {i} is not Real: {v:?}"),
        }
    }
    pub fn integer(&self, i: usize) -> i32 {
        match &self.0[i] {
            Value::Integer(x) => *x,
            v => panic!("variable {i} is not Integer: {v:?}"),
        }
    }
    pub fn string(&self, i: usize) -> &str {
        match &self.0[i] {
            Value::String(x) => x,
            v => panic!("variable {i} is not String: {v:?}"),
        }
    }
    pub fn boolean(&self, i: usize) -> bool {
        match &self.0[i] {
            Value::Boolean(x) => *x,
            v => panic!("variable {i} is not Boolean: {v:?}"),
        }
    }
    pub fn set(&mut self, i: usize, v: Value) {
        self.0[i] = v;
    }
}
