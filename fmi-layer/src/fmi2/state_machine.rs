//! The FMI 2.0 Co-Simulation state machine (standard §4.2.4): in which states each function may
//! be called. A call in any other state is refused with "illegal call sequence" and changes nothing.

pub use crate::instance::State;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get,
    Set,
    FmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

use State::*;

impl Function {
    /// The states in which the function is allowed.
    pub fn allowed(self) -> &'static [State] {
        match self {
            Function::SetDebugLogging => &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::FreeInstance => &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::SetupExperiment => &[Instantiated],
            Function::EnterInitializationMode => &[Instantiated],
            Function::ExitInitializationMode => &[InitializationMode],
            Function::Terminate => &[StepComplete, StepFailed],
            Function::Reset => &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::Get => &[InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::Set => &[Instantiated, InitializationMode, StepComplete],
            Function::FmuState => &[Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::GetDirectionalDerivative => &[InitializationMode, StepComplete, StepFailed, Terminated, Error],
            Function::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
            Function::GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
            Function::DoStep => &[StepComplete],
            // No step is ever left in progress (fmi2DoStep never returns fmi2Pending).
            Function::CancelStep => &[],
            Function::GetStatus => &[StepComplete, StepFailed, Terminated],
        }
    }

    pub fn is_allowed_in(self, s: State) -> bool {
        self.allowed().contains(&s)
    }
}
