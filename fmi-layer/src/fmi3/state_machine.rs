//! The FMI 3.0 Co-Simulation state machine (standard §4.2, "State Machine for Co-Simulation"), for
//! an FMU without event mode, early return or clocks: in which states each function may be
//! called. A call in any other state is refused with "illegal call sequence" and changes nothing.
//!
//! The states are the layer's (`crate::instance::State`): FMI 3.0's Step Mode is `StepComplete`,
//! and after a function returned fmi3Error the instance is in `Error`, where the standard allows
//! only getting variables (for diagnostics), the FMU state functions, fmi3Reset and
//! fmi3FreeInstance. Event Mode, Intermediate Update Mode and Reconfiguration Mode are never
//! entered: eventModeUsed and earlyReturnAllowed are refused at instantiation, and no parameter is
//! tunable-structural. `StepFailed` is FMI 2.0's only: fmi3DoStep never returns fmi3Discard.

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
            Function::SetDebugLogging | Function::FreeInstance | Function::Reset | Function::NotProvided => {
                &[Instantiated, ConfigurationMode, InitializationMode, StepComplete, Terminated, Error]
            }
            Function::EnterConfigurationMode => &[Instantiated],
            Function::ExitConfigurationMode => &[ConfigurationMode],
            Function::EnterInitializationMode => &[Instantiated],
            Function::ExitInitializationMode => &[InitializationMode],
            Function::Terminate => &[StepComplete],
            Function::Get => &[InitializationMode, StepComplete, Terminated, Error],
            Function::Set => &[Instantiated, ConfigurationMode, InitializationMode, StepComplete],
            Function::FmuState => &[Instantiated, InitializationMode, StepComplete, Terminated, Error],
            Function::DoStep => &[StepComplete],
        }
    }

    pub fn is_allowed_in(self, s: State) -> bool {
        self.allowed().contains(&s)
    }
}
