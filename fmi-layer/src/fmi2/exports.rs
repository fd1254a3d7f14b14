//! The C ABI: `__export_fmi2!(Model)`, which `export_fmu!` invokes, defines every function of the FMI 2.0 common,
//! Co-Simulation and Model Exchange interfaces for one model type. Each wrapper only converts
//! pointers and hands over to `instance`; each is checked at compile time against the header's
//! function typedef (`let _: fmi2DoStepTYPE = Some(fmi2DoStep);`). Model Exchange functions
//! exist because some importers bind every symbol; they return fmi2Error with a log line. The
//! unload hook is `export_fmu!`'s, shared with FMI 3.0.

#[macro_export]
#[doc(hidden)]
macro_rules! __export_fmi2 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub mod fmi2_exports {
            use std::ffi::c_char;
            use $crate::fmi2::instance::{self as imp, status, with_instance, ERROR, OK};
            use $crate::fmi2::state_machine::Function as F;
            use $crate::fmi2::sys::*;

            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                c"default".as_ptr()
            }

            #[no_mangle]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                c"2.0".as_ptr()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetDebugLogging(c: fmi2Component, on: fmi2Boolean, n: usize, cats: *const fmi2String) -> fmi2Status {
                with_instance::<M>(c, "fmi2SetDebugLogging", F::SetDebugLogging, |i| {
                    // SAFETY: `cats` points to `n` category strings (n = 0 may be NULL), as fmi2SetDebugLogging defines.
                    status(unsafe { $crate::instance::set_debug_logging_from(i, "fmi2SetDebugLogging", on != 0, n, cats) })
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                resources: fmi2String,
                functions: *const fmi2CallbackFunctions,
                _visible: fmi2Boolean,
                logging_on: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the importer passes what fmi2Instantiate defines: NULL or NUL-terminated strings and a callback struct; instantiate checks each for NULL.
                unsafe { imp::instantiate::<M>(name, ty, guid, resources, functions, logging_on) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: `c` is NULL or a component fmi2Instantiate returned, freed once, as the standard requires of the importer.
                unsafe { imp::free_instance::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                _tol_defined: fmi2Boolean,
                _tol: fmi2Real,
                start: fmi2Real,
                stop_defined: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                with_instance::<M>(c, "fmi2SetupExperiment", F::SetupExperiment, |i| {
                    imp::setup_experiment(i, start, (stop_defined != 0).then_some(stop))
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                with_instance::<M>(c, "fmi2EnterInitializationMode", F::EnterInitializationMode, imp::enter_initialization_mode)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                with_instance::<M>(c, "fmi2ExitInitializationMode", F::ExitInitializationMode, imp::exit_initialization_mode)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                with_instance::<M>(c, "fmi2Terminate", F::Terminate, imp::terminate)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                with_instance::<M>(c, "fmi2Reset", F::Reset, imp::reset)
            }

            $crate::__fmi2_getter!(fmi2GetReal, fmi2Real, get_real);
            $crate::__fmi2_getter!(fmi2GetInteger, fmi2Integer, get_integer);
            $crate::__fmi2_getter!(fmi2GetBoolean, fmi2Boolean, get_boolean);
            $crate::__fmi2_getter!(fmi2GetString, fmi2String, get_string);
            $crate::__fmi2_setter!(fmi2SetReal, fmi2Real, set_real);
            $crate::__fmi2_setter!(fmi2SetInteger, fmi2Integer, set_integer);
            $crate::__fmi2_setter!(fmi2SetBoolean, fmi2Boolean, set_boolean);
            $crate::__fmi2_setter!(fmi2SetString, fmi2String, set_string);

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: `s` is NULL (checked inside) or the importer's FMUstate slot.
                with_instance::<M>(c, "fmi2GetFMUstate", F::FmuState, |i| unsafe { imp::get_fmu_state(i, s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
                // SAFETY: `s` is NULL (checked inside) or a state this FMU handed out and the importer has not freed.
                with_instance::<M>(c, "fmi2SetFMUstate", F::FmuState, |i| unsafe { imp::set_fmu_state(i, s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: `s` is NULL (checked inside) or the importer's slot holding NULL or a state of this instance.
                with_instance::<M>(c, "fmi2FreeFMUstate", F::FmuState, |i| unsafe { imp::free_fmu_state(i, s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(c: fmi2Component, s: fmi2FMUstate, size: *mut usize) -> fmi2Status {
                // SAFETY: `s` is NULL or a state this FMU handed out and the importer has not freed; `size` is NULL or the importer's size_t.
                with_instance::<M>(c, "fmi2SerializedFMUstateSize", F::FmuState, |i| status(unsafe { $crate::instance::serialized_size(i, "fmi2SerializedFMUstateSize", s, size) }))
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(c: fmi2Component, s: fmi2FMUstate, buf: *mut fmi2Byte, size: usize) -> fmi2Status {
                // SAFETY: `s` as above; `buf` is NULL or the importer's buffer of `size` bytes (fmi2Byte is a C char, one byte).
                with_instance::<M>(c, "fmi2SerializeFMUstate", F::FmuState, |i| status(unsafe { $crate::instance::serialize_into(i, "fmi2SerializeFMUstate", s, buf as *mut u8, size) }))
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(c: fmi2Component, buf: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate) -> fmi2Status {
                // SAFETY: `buf` is NULL or holds `size` bytes; `s` is NULL or the importer's FMUstate slot.
                with_instance::<M>(c, "fmi2DeSerializeFMUstate", F::FmuState, |i| status(unsafe { $crate::instance::deserialize_into(i, "fmi2DeSerializeFMUstate", buf as *const u8, size, s) }))
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _k: *const fmi2ValueReference,
                _nk: usize,
                _dk: *const fmi2Real,
                _du: *mut fmi2Real,
            ) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetDirectionalDerivative", F::GetDirectionalDerivative, |i| {
                    imp::unsupported(i, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false")
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                with_instance::<M>(c, "fmi2SetRealInputDerivatives", F::SetRealInputDerivatives, |i| {
                    imp::unsupported(i, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false: inputs are constant over a step")
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _order: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetRealOutputDerivatives", F::GetRealOutputDerivatives, |i| {
                    imp::unsupported(i, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0")
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
                with_instance::<M>(c, "fmi2DoStep", F::DoStep, |i| imp::do_step(i, t, h))
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                with_instance::<M>(c, "fmi2CancelStep", F::CancelStep, |_| ERROR)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Status) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetStatus", F::GetStatus, |i| match imp::get_status_kind(i, "fmi2GetStatus", k) {
                    Ok(_) if !v.is_null() => {
                        // SAFETY: `v` is non-NULL (the match guard) and points to the importer's fmi2Status.
                        unsafe { *v = OK };
                        OK
                    }
                    Ok(_) => status(i.null_argument("fmi2GetStatus")),
                    Err(s) => s,
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetRealStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Real) -> fmi2Status {
                // SAFETY: `v` is NULL or points to the importer's fmi2Real; as_mut turns NULL into None.
                with_instance::<M>(c, "fmi2GetRealStatus", F::GetStatus, |i| match unsafe { v.as_mut() } {
                    Some(v) => imp::get_real_status(i, k, v),
                    None => status(i.null_argument("fmi2GetRealStatus")),
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2Integer) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetIntegerStatus", F::GetStatus, |i| {
                    status(i.discard("fmi2GetIntegerStatus: no integer status is provided"))
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(c: fmi2Component, k: fmi2StatusKind, v: *mut fmi2Boolean) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetBooleanStatus", F::GetStatus, |i| match imp::get_status_kind(i, "fmi2GetBooleanStatus", k) {
                    Ok(b) if !v.is_null() => {
                        // SAFETY: `v` is non-NULL (the match guard) and points to the importer's fmi2Boolean.
                        unsafe { *v = b as fmi2Boolean };
                        OK
                    }
                    Ok(_) => status(i.null_argument("fmi2GetBooleanStatus")),
                    Err(s) => s,
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi2GetStringStatus(c: fmi2Component, _k: fmi2StatusKind, _v: *mut fmi2String) -> fmi2Status {
                with_instance::<M>(c, "fmi2GetStringStatus", F::GetStatus, |i| {
                    status(i.discard("fmi2GetStringStatus: no pending step, no status text"))
                })
            }

            // Model Exchange: not provided (Co-Simulation only), but present for importers that bind
            // every symbol. Each is refused with a log line, in any state.
            $crate::__fmi2_model_exchange!(fmi2EnterEventMode());
            $crate::__fmi2_model_exchange!(fmi2NewDiscreteStates(info: *mut fmi2EventInfo));
            $crate::__fmi2_model_exchange!(fmi2EnterContinuousTimeMode());
            $crate::__fmi2_model_exchange!(fmi2CompletedIntegratorStep(no_prior: fmi2Boolean, enter: *mut fmi2Boolean, term: *mut fmi2Boolean));
            $crate::__fmi2_model_exchange!(fmi2SetTime(t: fmi2Real));
            $crate::__fmi2_model_exchange!(fmi2SetContinuousStates(x: *const fmi2Real, n: usize));
            $crate::__fmi2_model_exchange!(fmi2GetDerivatives(x: *mut fmi2Real, n: usize));
            $crate::__fmi2_model_exchange!(fmi2GetEventIndicators(x: *mut fmi2Real, n: usize));
            $crate::__fmi2_model_exchange!(fmi2GetContinuousStates(x: *mut fmi2Real, n: usize));
            $crate::__fmi2_model_exchange!(fmi2GetNominalsOfContinuousStates(x: *mut fmi2Real, n: usize));

            /// Compile-time check of every export against the FMI 2.0 header typedefs.
            #[allow(dead_code)]
            fn type_check() {
                let _: fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
                let _: fmi2GetVersionTYPE = Some(fmi2GetVersion);
                let _: fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
                let _: fmi2InstantiateTYPE = Some(fmi2Instantiate);
                let _: fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
                let _: fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
                let _: fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
                let _: fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
                let _: fmi2TerminateTYPE = Some(fmi2Terminate);
                let _: fmi2ResetTYPE = Some(fmi2Reset);
                let _: fmi2GetRealTYPE = Some(fmi2GetReal);
                let _: fmi2GetIntegerTYPE = Some(fmi2GetInteger);
                let _: fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
                let _: fmi2GetStringTYPE = Some(fmi2GetString);
                let _: fmi2SetRealTYPE = Some(fmi2SetReal);
                let _: fmi2SetIntegerTYPE = Some(fmi2SetInteger);
                let _: fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
                let _: fmi2SetStringTYPE = Some(fmi2SetString);
                let _: fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
                let _: fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
                let _: fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
                let _: fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
                let _: fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
                let _: fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
                let _: fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
                let _: fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
                let _: fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
                let _: fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
                let _: fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
                let _: fmi2SetTimeTYPE = Some(fmi2SetTime);
                let _: fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
                let _: fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
                let _: fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
                let _: fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
                let _: fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
                let _: fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
                let _: fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
                let _: fmi2DoStepTYPE = Some(fmi2DoStep);
                let _: fmi2CancelStepTYPE = Some(fmi2CancelStep);
                let _: fmi2GetStatusTYPE = Some(fmi2GetStatus);
                let _: fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
                let _: fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
                let _: fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
                let _: fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
            }
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_getter {
    ($fname:ident, $ty:ty, $imp:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, out: *mut $ty) -> fmi2Status {
            // SAFETY: `vr` and `out` point to `n` elements each, as the standard defines; slice refuses NULL with n > 0, and the importer's arrays do not alias.
            with_instance::<M>(c, stringify!($fname), F::Get, |i| match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice_mut(out, n) }) {
                (Some(vr), Some(out)) => imp::$imp(i, vr, out),
                _ => status(i.null_argument(stringify!($fname))),
            })
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_setter {
    ($fname:ident, $ty:ty, $imp:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, val: *const $ty) -> fmi2Status {
            // SAFETY: `vr` and `val` point to `n` elements each, as the standard defines; slice refuses NULL with n > 0.
            with_instance::<M>(c, stringify!($fname), F::Set, |i| match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice(val, n) }) {
                (Some(vr), Some(val)) => imp::$imp(i, vr, val),
                _ => status(i.null_argument(stringify!($fname))),
            })
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_model_exchange {
    ($fname:ident ( $($arg:ident : $ty:ty),* )) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi2Component, $($arg: $ty),*) -> fmi2Status {
            $(let _ = $arg;)*
            if c.is_null() {
                return ERROR;
            }
            $crate::fmi2::instance::guarded(ERROR, || {
                // SAFETY: `c` is non-NULL (checked above) and a component this library returned from fmi2Instantiate, not freed.
                let i = unsafe { &mut *(c as *mut imp::Instance<M>) };
                imp::unsupported(i, stringify!($fname), "this FMU is Co-Simulation only")
            })
        }
    };
}
