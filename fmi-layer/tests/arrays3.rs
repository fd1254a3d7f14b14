//! Arrays through the layer's FMI 3.0 face, on a model with no physics: a vector of two scalar
//! rows and an array the model fills, sized by a structural parameter. The values asked for must
//! be exactly what the value references hold; the array follows its size; FMI 2.0 knows neither.
mod common;

use std::ffi::{c_char, c_void, CString};

use fmi_layer::fmi3::instance::{self as imp, instantiation_token};
use fmi_layer::fmi3::state_machine::Function as F;
use fmi_layer::fmi3::sys::*;
use fmi_layer::global::Global;
use fmi_layer::instance::{self as core, Status};
use fmi_layer::*;
use serde::{Deserialize, Serialize};

const ROWS: [Variable; 3] = [
    Variable::real("u", 1, Causality::Input, 0.0, "", "input"),
    Variable {
        ty: VarType::Integer,
        start: Start::Integer(3),
        min: Some(1.0),
        max: Some(8.0),
        ..Variable::real("n", 2, Causality::Parameter, 0.0, "", "size of w")
    },
    Variable::real("y", 3, Causality::Output, 0.0, "", "integral of u"),
];
const ARRAYS: [ArrayVariable; 2] = [
    ArrayVariable { name: "v", vr: 10, unit: None, display_unit: None, description: "(u, y)", length: ArrayLength::Of(&["u", "y"]) },
    ArrayVariable { name: "w", vr: 11, unit: None, display_unit: None, description: "y, 2 y, ..., n y", length: ArrayLength::SizedBy("n") },
];

struct Arrays {
    y: f64,
}

#[derive(Clone, Serialize, Deserialize)]
struct Snap(f64);

static INFO: ModelInfo = ModelInfo {
    model_name: "Arrays",
    model_identifier: "Arrays",
    description: "arrays",
    version: "0",
    generation_tool: "fmi-layer tests",
    default_experiment: (0.0, 1.0, 0.1),
    log_categories: &[("logStatusError", "errors"), ("logAll", "all")],
    units: &[],
    enum_types: &[],
    capabilities: Capabilities::ALL,
    state_magic: *b"ARRAYS3\0",
};

impl CoSimulation for Arrays {
    type Snapshot = Snap;
    fn info() -> &'static ModelInfo {
        &INFO
    }
    fn table() -> &'static VariableTable {
        static T: Global<VariableTable> = Global::new();
        T.get_or_init(|| VariableTable::new(&ROWS).with_arrays(&ARRAYS))
    }
    fn build(_: &Values) -> Result<Self, ModelError> {
        Ok(Arrays { y: 0.0 })
    }
    fn publish(&self, v: &mut Values) {
        v.set(2, Value::Real(self.y));
    }
    fn do_step(&mut self, h: f64, v: &Values) -> Result<(), ModelError> {
        self.y += v.real(0) * h;
        Ok(())
    }
    fn read_array(&self, k: usize, out: &mut [f64]) {
        assert_eq!(k, 1, "only w is the model's");
        for (i, o) in out.iter_mut().enumerate() {
            *o = (i + 1) as f64 * self.y;
        }
    }
    fn snapshot(&self) -> Snap {
        Snap(self.y)
    }
    fn restore(&mut self, s: &Snap) -> Result<(), ModelError> {
        self.y = s.0;
        Ok(())
    }
}

unsafe extern "C" fn quiet(_: *mut c_void, _: fmi3Status, _: *const c_char, _: *const c_char) {}

fn call(c: fmi3Instance, f: F, g: impl FnOnce(&mut core::Instance<Arrays>) -> Status) -> fmi3Status {
    // SAFETY: `c` came from fmi3 instantiate below and is not freed.
    unsafe { imp::with_instance::<Arrays>(c, "test", f, g) }
}

#[test]
fn arrays_hold_their_rows_and_the_model_s_values_at_their_structural_size() {
    let token = CString::new(instantiation_token::<Arrays>()).unwrap();
    // SAFETY: NUL-terminated strings that outlive the call, and a callback of the header's type.
    let c = unsafe {
        imp::instantiate::<Arrays>(c"a".as_ptr(), token.as_ptr(), std::ptr::null(), true, false, false, std::ptr::null_mut(), Some(quiet))
    };
    assert!(!c.is_null());
    // The size is set before initialisation (Configuration Mode), then fixed.
    assert_eq!(call(c, F::EnterConfigurationMode, |i| core::enter_configuration_mode(i, "fmi3EnterConfigurationMode")), imp::OK);
    assert_eq!(call(c, F::Set, |i| imp::set_uint64(i, &[2], &[5])), imp::OK);
    assert_eq!(call(c, F::Set, |i| imp::set_float64(i, &[1], &[1.0])), imp::ERROR, "only structural parameters here");
    assert_eq!(call(c, F::ExitConfigurationMode, core::exit_configuration_mode), imp::OK);
    assert_eq!(call(c, F::EnterInitializationMode, |i| imp::enter_initialization_mode(i, 0.0, None)), imp::OK);
    assert_eq!(call(c, F::Set, |i| imp::set_uint64(i, &[2], &[4])), imp::ERROR, "a structural parameter is fixed from here");
    assert_eq!(call(c, F::Set, |i| imp::set_float64(i, &[1], &[2.0])), imp::OK);
    assert_eq!(call(c, F::ExitInitializationMode, |i| core::exit_initialization_mode(i, "fmi3ExitInitializationMode")), imp::OK);
    let mut last = 0.0;
    assert_eq!(call(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.25, &mut last)), imp::OK);
    // y = 0.5: v = (u, y), w = (y, 2y, ..., 5y), between two scalars, in the order asked for.
    let mut out = [0.0; 9];
    assert_eq!(call(c, F::Get, |i| imp::get_float64(i, &[3, 10, 11, 1], &mut out)), imp::OK);
    assert_eq!(out, [0.5, 2.0, 0.5, 0.5, 1.0, 1.5, 2.0, 2.5, 2.0]);
    for n in [8, 10] {
        assert_eq!(call(c, F::Get, |i| imp::get_float64(i, &[3, 10, 11, 1], &mut vec![0.0; n])), imp::ERROR, "{n} values");
    }
    // An array is an output: never set. The structural parameter reads back as UInt64.
    assert_eq!(call(c, F::Set, |i| imp::set_float64(i, &[10], &[0.0, 0.0])), imp::ERROR);
    let mut size = [0u64];
    assert_eq!(call(c, F::Get, |i| imp::get_uint64(i, &[2], &mut size)), imp::OK);
    assert_eq!(size, [5]);
    assert_eq!(call(c, F::Get, |i| imp::get_int32(i, &[2], &mut [0])), imp::ERROR, "a UInt64 in FMI 3.0, not an Int32");
    // SAFETY: from instantiate, freed once.
    unsafe { imp::free_instance::<Arrays>(c) };
}

#[test]
fn fmi2_knows_no_arrays_and_n_is_a_plain_integer_there() {
    use fmi_layer::fmi2::instance as imp2;
    use fmi_layer::fmi2::state_machine::Function as F2;
    let _s = common::serial();
    let xml = fmi_layer::fmi2::model_description::<Arrays>();
    assert!(!xml.contains(r#"name="v""#) && !xml.contains("structuralParameter") && xml.contains(r#"name="n""#));
    let md = fmi_layer::variables_markdown::<Arrays>("test");
    assert!(md.contains("| `w` | 11 |  | n (structural parameter) |") && md.contains("| `v` | 10 |  | u, y |"), "{md}");
    let xml3 = fmi_layer::fmi3::model_description::<Arrays>();
    assert!(xml3.contains(r#"<Float64 name="w" valueReference="11""#) && xml3.contains(r#"<Dimension valueReference="2"/>"#));
    let c = common::instantiate::<Arrays>();
    common::take_log();
    assert_eq!(common::call::<Arrays>(c, F2::EnterInitializationMode, imp2::enter_initialization_mode), imp2::OK);
    assert_eq!(common::call::<Arrays>(c, F2::Get, |i| imp2::get_real(i, &[10], &mut [0.0; 2])), imp2::ERROR);
    assert!(common::take_log().contains("fmi2GetReal: unknown value reference 10"));
    // A plain Integer parameter in FMI 2.0, settable in Initialization Mode.
    assert_eq!(common::call::<Arrays>(c, F2::Set, |i| imp2::set_integer(i, &[2], &[6])), imp2::OK);
    common::free::<Arrays>(c);
}
