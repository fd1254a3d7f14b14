//! The FMI 3.0 Co-Simulation state machine (standard §4.2, "State Machine for Co-Simulation"), for
//! an FMU without event mode, early return or clocks: in which states each function may be
//! called. A call in any other state is refused with "illegal call sequence" and changes nothing.
//!
//! The states are the layer's (`crate::instance::State`): FMI 3.0's Step Mode is `StepComplete`.
//! A failed step (or a caught panic) leaves the instance in `Error`, which allows what FMI 3.0's
//! Terminated allows after an error: getting variables, the FMU state functions, fmi3Reset and
//! fmi3FreeInstance. A refused call (a bad value, a call out of order) changes nothing, as under
//! FMI 2.0: FMI 3.0 would have the instance go to Terminated after any fmi3Error, and this is more
//! lenient (a master that follows the standard never notices). Event Mode, Intermediate Update
//! Mode and Reconfiguration Mode are never entered: eventModeUsed is refused at instantiation,
//! no early return is ever taken, and no parameter is tunable-structural. `StepFailed` is FMI
//! 2.0's only: fmi3DoStep never returns fmi3Discard, and a serialised state in it is refused.

pub use crate::instance::State;
use State::*;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    DoStep,
    /// Functions this FMU does not provide (Model Exchange, clocks, derivatives, event mode): they
    /// are refused in every state with a log line saying why.
    NotProvided,
}

impl Function {
    /// The states in which the function is allowed.
    pub fn allowed(self) -> &'static [State] {
        match self {
            // FMI 3.0's "FMU State Settable" super-state: every state (StepFailed too, which 3.0
            // never enters, so that no state, however reached, locks an instance).
            Function::SetDebugLogging | Function::FreeInstance | Function::Reset | Function::NotProvided => {
                &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, StepFailed, Terminated, Error]
            }
            Function::EnterConfigurationMode => &[Instantiated],
            Function::ExitConfigurationMode => &[ConfigurationMode],
            Function::EnterInitializationMode => &[Instantiated],
            Function::ExitInitializationMode => &[InitializationMode],
            Function::Terminate => &[StepComplete],
            // Start values may be read in Instantiated and Configuration Mode.
            Function::Get => &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error],
            Function::Set => &[Instantiated, ConfigurationMode, InitializationMode, StepComplete],
            Function::FmuState => &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error],
            Function::DoStep => &[StepComplete],
        }
    }

    pub fn is_allowed_in(self, s: State) -> bool {
        self.allowed().contains(&s)
    }
}
