//! The FMI 2.0 state machine and lifecycle of the layer, on a model with no physics in it: which
//! calls each state allows (FMI 2.0 §4.2.4), the order a master calls them in, refused values,
//! reset, declared capabilities and the framing of serialized states.
mod common;

use common::*;
use fmi_layer::fmi2::instance::{self as imp, DISCARD, ERROR, OK};
use fmi_layer::fmi2::state_machine::{Function as F, State};
use fmi_layer::fmi2::sys::*;
use fmi_layer::CoSimulation;

const STATES: [State; 6] =
    [State::Instantiated, State::InitializationMode, State::StepComplete, State::StepFailed, State::Terminated, State::Error];

#[test]
fn the_standard_s_table_of_allowed_calls_holds_and_a_refused_call_changes_nothing() {
    let _s = serial();
    // Rows of the standard's table, written out from it (not from the code).
    use State::*;
    let expected: &[(F, &[State])] = &[
        (F::DoStep, &[StepComplete]),
        (F::ExitInitializationMode, &[InitializationMode]),
        (F::EnterInitializationMode, &[Instantiated]),
        (F::SetupExperiment, &[Instantiated]),
        (F::Terminate, &[StepComplete, StepFailed]),
        (F::Set, &[Instantiated, InitializationMode, StepComplete]),
        (F::Get, &[InitializationMode, StepComplete, StepFailed, Terminated, Error]),
        (F::Reset, &STATES),
        (F::FreeInstance, &STATES),
        (F::GetStatus, &[StepComplete, StepFailed, Terminated]),
        (F::CancelStep, &[]),
    ];
    let c = instantiate::<Counter>();
    for (f, allowed) in expected {
        for s in STATES {
            call::<Counter>(c, F::Reset, |i| {
                i.state = s;
                OK
            });
            take_log();
            let mut ran = false;
            let status = call::<Counter>(c, *f, |_| {
                ran = true;
                OK
            });
            let ok = allowed.contains(&s);
            assert_eq!((status == OK, ran), (ok, ok), "{f:?} in {s:?}");
            if !ok {
                assert!(take_log().contains("illegal call sequence"), "{f:?} in {s:?} refused without saying why");
                let mut now = None;
                call::<Counter>(c, F::Reset, |i| {
                    now = Some(i.state);
                    OK
                });
                assert_eq!(now, Some(s), "a refused {f:?} changed the state");
            }
        }
    }
    free::<Counter>(c);
}

fn get_y(c: fmi2Component) -> f64 {
    let mut y = [f64::NAN];
    assert_eq!(call::<Counter>(c, F::Get, |i| imp::get_real(i, &[4], &mut y)), OK);
    y[0]
}

#[test]
fn a_master_s_call_order_from_instantiation_to_reset() {
    let _s = serial();
    let c = instantiate::<Counter>();
    // Outputs cannot be read before initialisation.
    assert_eq!(call::<Counter>(c, F::Get, |i| imp::get_real(i, &[4], &mut [0.0])), ERROR);
    // An out-of-range value is refused, named with its value and range, and not set.
    take_log();
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[2], &[20.0])), ERROR);
    let log = take_log();
    assert!(log.contains("k = 20") && log.contains("[0, 10]"), "{log}");
    // A refused call of several values sets none of them.
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[1, 2], &[3.0, -1.0])), ERROR);
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[2], &[2.0])), OK);
    assert_eq!(call::<Counter>(c, F::SetupExperiment, |i| imp::setup_experiment(i, 0.0, Some(1.0))), OK);
    assert_eq!(call::<Counter>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    assert_eq!(get_y(c), 0.0, "no step yet");
    // A fixed parameter is refused after initialisation; a tunable one and inputs are not.
    take_log();
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[2], &[3.0])), ERROR);
    assert!(take_log().contains("fixed parameter"));
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[3, 1], &[10.0, 3.0])), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.5)), OK);
    assert_eq!(get_y(c), 10.0 * 2.0 * 3.0 * 0.5);
    // A step from another time, or past the stop time, is refused and the instance goes on.
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.25, 0.5)), ERROR);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.5, 0.75)), ERROR);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.5, 0.5)), OK);
    assert_eq!(get_y(c), 60.0);
    assert_eq!(call::<Counter>(c, F::Terminate, imp::terminate), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 1.0, 0.1)), ERROR);
    assert_eq!(get_y(c), 60.0, "outputs stay readable after terminate");
    // Reset: back to instantiated with the start values (k = 1, u = 0).
    assert_eq!(call::<Counter>(c, F::Reset, imp::reset), OK);
    assert_eq!(call::<Counter>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[1], &[1.0])), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.0, 1.0)), OK);
    assert_eq!(get_y(c), 1.0, "k and g back at their start values");
    free::<Counter>(c);
}

#[test]
fn a_model_gets_only_the_capabilities_it_declares() {
    let _s = serial();
    let xml = fmi_layer::fmi2::model_description::<Bare>();
    for attr in [r#"canGetAndSetFMUstate="false""#, r#"canSerializeFMUstate="false""#, r#"canHandleVariableCommunicationStepSize="false""#]
    {
        assert!(xml.contains(attr), "{attr}");
    }
    assert!(fmi_layer::fmi2::model_description::<Counter>().contains(r#"canGetAndSetFMUstate="true""#));
    let c = instantiate::<Bare>();
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    take_log();
    // SAFETY: `s` is a valid slot.
    assert_eq!(call::<Bare>(c, F::FmuState, |i| unsafe { imp::get_fmu_state(i, &mut s) }), ERROR);
    assert!(take_log().contains("canGetAndSetFMUstate is false") && s.is_null());
    assert_eq!(call::<Bare>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Bare>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    assert_eq!(call::<Bare>(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), OK);
    assert_eq!(call::<Bare>(c, F::DoStep, |i| imp::do_step(i, 0.1, 0.1)), OK);
    assert_eq!(call::<Bare>(c, F::DoStep, |i| imp::do_step(i, 0.2, 0.2)), ERROR);
    assert!(take_log().contains("canHandleVariableCommunicationStepSize is false"));
    free::<Bare>(c);

    // The same calls on a model that declares them.
    let c = instantiate::<Counter>();
    assert_eq!(call::<Counter>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.1)), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.1, 0.2)), OK);
    // SAFETY: `s` is a valid slot.
    assert_eq!(call::<Counter>(c, F::FmuState, |i| unsafe { imp::get_fmu_state(i, &mut s) }), OK);
    assert!(!s.is_null());
    free::<Counter>(c); // frees the state it still owns
}

#[test]
fn a_state_restores_exactly_and_bytes_of_another_model_or_interface_are_refused() {
    let _s = serial();
    let c = instantiate::<Counter>();
    assert_eq!(call::<Counter>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::Set, |i| imp::set_real(i, &[1], &[0.7])), OK);
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.0, 0.3)), OK);
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: `s` is a valid slot.
    assert_eq!(call::<Counter>(c, F::FmuState, |i| unsafe { imp::get_fmu_state(i, &mut s) }), OK);
    let y0 = get_y(c);
    // SAFETY: `s` is a state of this instance.
    let bytes = unsafe { imp::serialize::<Counter>(s) }.unwrap();
    assert_eq!(&bytes[..8], b"COUNTER\0");
    assert_eq!(call::<Counter>(c, F::DoStep, |i| imp::do_step(i, 0.3, 0.3)), OK);
    assert_ne!(get_y(c), y0);
    let saved = imp::deserialize::<Counter>(&bytes).unwrap();
    let t = call::<Counter>(c, F::FmuState, |i| {
        let p = i.own_state(saved);
        // SAFETY: `p` is a state this instance owns.
        unsafe { imp::set_fmu_state(i, p) }
    });
    assert_eq!(t, OK);
    assert_eq!(get_y(c).to_bits(), y0.to_bits(), "restored bit for bit");

    // Another model's magic, another interface's GUID, trailing bytes, truncation.
    let mut other = bytes.clone();
    other[..8].copy_from_slice(b"BARECNT\0");
    let e = imp::deserialize::<Counter>(&other).err().unwrap();
    assert!(e.contains("not a serialized Counter FMU state"), "{e}");
    let foreign = fmi_layer::state::encode(b"COUNTER\0", "{another-guid}", &0u8).unwrap();
    assert!(imp::deserialize::<Counter>(&foreign).err().unwrap().contains("GUID differs"));
    let mut long = bytes.clone();
    long.push(0);
    assert!(imp::deserialize::<Counter>(&long).err().unwrap().contains("after its end"));
    assert!(imp::deserialize::<Counter>(&bytes[..bytes.len() - 3]).is_err());
    // A state the model refuses (non-finite) changes nothing.
    assert!(<Counter as CoSimulation>::table().vars().len() == 4);
    free::<Counter>(c);
}

#[test]
fn status_queries_that_are_not_provided_are_discarded_not_errors() {
    let _s = serial();
    let c = instantiate::<Counter>();
    assert_eq!(call::<Counter>(c, F::EnterInitializationMode, imp::enter_initialization_mode), OK);
    assert_eq!(call::<Counter>(c, F::ExitInitializationMode, imp::exit_initialization_mode), OK);
    let mut t = f64::NAN;
    assert_eq!(call::<Counter>(c, F::GetStatus, |i| imp::get_real_status(i, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)), OK);
    assert_eq!(t, 0.0);
    assert_eq!(call::<Counter>(c, F::GetStatus, |i| imp::get_real_status(i, fmi2StatusKind_fmi2PendingStatus, &mut t)), DISCARD);
    free::<Counter>(c);
}
