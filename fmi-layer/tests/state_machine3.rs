//! The FMI 3.0 face of the layer, on the model with no physics in it: the standard's allowed calls
//! for Co-Simulation without event mode (FMI 3.0 §2.3), instantiation's checks, logging,
//! Configuration Mode, the experiment's times in fmi3EnterInitializationMode, refused values
//! named by their FMI 3.0 function, and time as a variable.
mod common;

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use common::*;
use fmi_layer::fmi3::instance::{self as imp, instantiation_token};
use fmi_layer::fmi3::state_machine::{Function as F, State};
use fmi_layer::fmi3::sys::*;
use fmi_layer::instance::{self as core, Status};

static LOG3: Mutex<Vec<String>> = Mutex::new(Vec::new());

unsafe extern "C" fn log3(_env: *mut c_void, _status: fmi3Status, _category: *const c_char, message: *const c_char) {
    // SAFETY: the layer passes a NUL-terminated message that lives for the call.
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy().into_owned();
    LOG3.lock().unwrap().push(text);
}

fn take3() -> String {
    std::mem::take(&mut *LOG3.lock().unwrap()).join("\n")
}

fn new3(token: &str, event_mode: bool) -> fmi3Instance {
    new3_logging(token, event_mode, true)
}

/// With earlyReturnAllowed true: allowed, and never taken.
fn new3_logging(token: &str, event_mode: bool, logging_on: bool) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    // SAFETY: NUL-terminated strings that outlive the call, and a callback of the header's type.
    unsafe {
        imp::instantiate::<Counter>(
            c"t".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            logging_on,
            event_mode,
            true,
            std::ptr::null_mut(),
            Some(log3),
        )
    }
}

fn call3(c: fmi3Instance, f: F, g: impl FnOnce(&mut core::Instance<Counter>) -> Status) -> fmi3Status {
    // SAFETY: `c` came from `new3` and is not freed.
    unsafe { imp::with_instance::<Counter>(c, "test", f, g) }
}

const STATES: [State; 7] = [
    State::Instantiated,
    State::ConfigurationMode,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
];

#[test]
fn the_standard_s_table_of_allowed_calls_holds() {
    let _s = serial();
    use State::*;
    // Rows written out from FMI 3.0 §2.3 (the states and their allowed functions) for
    // Co-Simulation without event mode: the "FMU State Settable" super-state (every state) for
    // reset, free and debug logging; fmi3Get in Instantiated and Configuration Mode for start
    // values; the error state as FMI 3.0's Terminated after an error. Not from the code.
    let settable: &[State] = &STATES;
    let expected: &[(F, &[State])] = &[
        (F::EnterConfigurationMode, &[Instantiated]),
        (F::ExitConfigurationMode, &[ConfigurationMode]),
        (F::EnterInitializationMode, &[Instantiated]),
        (F::ExitInitializationMode, &[InitializationMode]),
        (F::DoStep, &[StepComplete]),
        (F::Terminate, &[StepComplete]),
        (F::Set, &[Instantiated, ConfigurationMode, InitializationMode, StepComplete]),
        (F::Get, &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error]),
        (F::FmuState, &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error]),
        (F::Reset, settable),
        (F::FreeInstance, settable),
        (F::SetDebugLogging, settable),
        (F::NotProvided, settable),
    ];
    let c = new3(&instantiation_token::<Counter>(), false);
    assert!(!c.is_null());
    for (f, allowed) in expected {
        for s in STATES {
            call3(c, F::Reset, |i| {
                i.state = s;
                Status::Ok
            });
            take3();
            let mut ran = false;
            let status = call3(c, *f, |_| {
                ran = true;
                Status::Ok
            });
            let ok = allowed.contains(&s);
            assert_eq!((status == imp::OK, ran), (ok, ok), "{f:?} in {s:?}");
            if !ok {
                assert!(take3().contains("illegal call sequence"), "{f:?} in {s:?} refused without saying why");
            }
        }
    }
    // SAFETY: from `new3`, freed once.
    unsafe { imp::free_instance::<Counter>(c) };
}

#[test]
fn with_logging_off_nothing_is_logged_not_even_an_error() {
    let _s = serial();
    take3();
    let c = new3_logging(&instantiation_token::<Counter>(), false, false);
    assert_eq!(call3(c, F::DoStep, |_| Status::Ok), imp::ERROR);
    assert_eq!(take3(), "", "FMI 3.0 §2.3.1: with loggingOn = false logMessage is never called");
    assert!(new3_logging("{not-this}", false, false).is_null());
    assert_eq!(take3(), "");
    // SAFETY: from `new3_logging`, freed once.
    unsafe { imp::free_instance::<Counter>(c) };
}

#[test]
fn instantiation_refuses_a_wrong_token_and_event_mode() {
    let _s = serial();
    take3();
    assert!(new3("{not-this}", false).is_null());
    assert!(take3().contains("instantiationToken \"{not-this}\" does not match"));
    assert!(new3(&instantiation_token::<Counter>(), true).is_null());
    assert!(take3().contains("eventModeUsed = true"));
}

#[test]
fn a_master_s_order_of_calls_with_times_refusals_and_time_as_a_variable() {
    let _s = serial();
    let c = new3(&instantiation_token::<Counter>(), false);
    take3();
    // No structural parameter: no Configuration Mode.
    assert_eq!(call3(c, F::EnterConfigurationMode, |i| core::enter_configuration_mode(i, "fmi3EnterConfigurationMode")), imp::ERROR);
    assert!(take3().contains("has no structural parameters"));
    // A stop before the start is refused, and nothing changes.
    assert_eq!(call3(c, F::EnterInitializationMode, |i| imp::enter_initialization_mode(i, 1.0, Some(0.5))), imp::ERROR);
    assert!(take3().contains("fmi3EnterInitializationMode: stopTime = 0.5 must be finite and >= startTime = 1"));
    assert_eq!(call3(c, F::EnterInitializationMode, |i| imp::enter_initialization_mode(i, 1.0, Some(2.0))), imp::OK);
    assert_eq!(call3(c, F::Set, |i| imp::set_float64(i, &[2], &[11.0])), imp::ERROR);
    assert!(take3().contains("fmi3SetFloat64: k = 11 is out of range: allowed [0, 10]"));
    assert_eq!(call3(c, F::Set, |i| imp::set_float64(i, &[1, 2], &[2.0, 3.0])), imp::OK);
    assert_eq!(call3(c, F::ExitInitializationMode, |i| core::exit_initialization_mode(i, "fmi3ExitInitializationMode")), imp::OK);
    assert_eq!(call3(c, F::Set, |i| imp::set_float64(i, &[2], &[4.0])), imp::ERROR);
    assert!(take3().contains("before fmi3ExitInitializationMode (use fmi3Reset"));
    let mut last = 0.0;
    assert_eq!(call3(c, F::DoStep, |i| imp::do_step(i, 1.0, 0.5, &mut last)), imp::OK);
    assert_eq!(last, 1.5);
    assert_eq!(call3(c, F::DoStep, |i| imp::do_step(i, 1.5, 1.0, &mut last)), imp::ERROR, "past stopTime");
    assert_eq!(last, 1.5, "a refused step reports the last successful time");
    // y = g k u t = 1 x 3 x 2 x 0.5; time is the independent variable (value reference 0 here).
    let time = imp::time_vr(<Counter as fmi_layer::CoSimulation>::table());
    let mut v = [0.0; 2];
    assert_eq!(call3(c, F::Get, |i| imp::get_float64(i, &[4, time], &mut v)), imp::OK);
    assert_eq!(v, [3.0, 1.5]);
    assert_eq!(call3(c, F::Set, |i| imp::set_float64(i, &[time], &[0.0])), imp::ERROR);
    assert!(take3().contains("time is the independent variable"));
    // The wrong number of values, and a type this model has none of.
    assert_eq!(call3(c, F::Get, |i| imp::get_float64(i, &[4], &mut [0.0; 2])), imp::ERROR);
    assert!(take3().contains("2 values asked for, but the value references hold 1"));
    assert_eq!(call3(c, F::Get, |i| imp::get_int32(i, &[4], &mut [0; 1])), imp::ERROR);
    assert!(take3().contains("value reference 4 is y of type Float64"));
    assert_eq!(call3(c, F::Get, |i| imp::no_variable_of_type(i, "fmi3GetInt8", &[])), imp::OK);
    // SAFETY: from `new3`, freed once.
    unsafe { imp::free_instance::<Counter>(c) };
}
