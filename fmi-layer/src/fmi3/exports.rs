//! The C ABI: `__export_fmi3!(Model)`, which `export_fmu!` invokes, defines every function of the FMI 3.0 headers for one model
//! type. Each wrapper only converts pointers and hands over to `instance`; each is checked at
//! compile time against the header's function typedef (`let _: fmi3DoStepTYPE =
//! Some(fmi3DoStep);`). The functions of Model Exchange, Scheduled Execution, clocks, event mode
//! and derivatives exist because importers bind every symbol; they return fmi3Error with a log
//! line. The unload hook is `export_fmu!`'s, shared with FMI 2.0.

#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3 {
    ($model:ty) => {
        #[allow(non_snake_case, clippy::missing_safety_doc)]
        pub mod fmi3_exports {
            use std::ffi::c_char;
            use $crate::fmi3::instance::{self as imp, with_instance, ERROR, OK};
            use $crate::fmi3::state_machine::Function as F;
            use $crate::fmi3::sys::*;

            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                c"3.0".as_ptr()
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(c: fmi3Instance, on: fmi3Boolean, n: usize, cats: *const fmi3String) -> fmi3Status {
                with_instance::<M>(c, "fmi3SetDebugLogging", F::SetDebugLogging, |i| {
                    // SAFETY: `cats` points to `n` category strings (n = 0 may be NULL), as fmi3SetDebugLogging defines.
                    unsafe { $crate::instance::set_debug_logging_from(i, "fmi3SetDebugLogging", on, n, cats) }
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: fmi3String,
                token: fmi3String,
                resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                event_mode_used: fmi3Boolean,
                early_return_allowed: fmi3Boolean,
                _required: *const fmi3ValueReference,
                _n_required: usize,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _intermediate: fmi3IntermediateUpdateCallback,
            ) -> fmi3Instance {
                // SAFETY: the importer passes what fmi3InstantiateCoSimulation defines: NULL or NUL-terminated strings; instantiate checks each for NULL. The flags are C `bool` by value, which holds only 0 or 1 (C converts any value assigned to it), so they are valid Rust bools.
                unsafe { imp::instantiate::<M>(name, token, resources, logging_on, event_mode_used, early_return_allowed, env, log) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                _name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
            ) -> fmi3Instance {
                $crate::fmi3::instance::refuse_interface(env, log, logging_on, "fmi3InstantiateModelExchange", "Model Exchange")
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                _name: fmi3String,
                _token: fmi3String,
                _resources: fmi3String,
                _visible: fmi3Boolean,
                logging_on: fmi3Boolean,
                env: fmi3InstanceEnvironment,
                log: fmi3LogMessageCallback,
                _clock_update: fmi3ClockUpdateCallback,
                _lock: fmi3LockPreemptionCallback,
                _unlock: fmi3UnlockPreemptionCallback,
            ) -> fmi3Instance {
                $crate::fmi3::instance::refuse_interface(env, log, logging_on, "fmi3InstantiateScheduledExecution", "Scheduled Execution")
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                // SAFETY: `c` is NULL or an instance fmi3InstantiateCoSimulation returned, freed once, as the standard requires of the importer.
                unsafe { imp::free_instance::<M>(c) }
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                with_instance::<M>(c, "fmi3EnterConfigurationMode", F::EnterConfigurationMode, |i| {
                    $crate::instance::enter_configuration_mode(i, "fmi3EnterConfigurationMode")
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                with_instance::<M>(c, "fmi3ExitConfigurationMode", F::ExitConfigurationMode, $crate::instance::exit_configuration_mode)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                _tol_defined: fmi3Boolean,
                _tol: fmi3Float64,
                start: fmi3Float64,
                stop_defined: fmi3Boolean,
                stop: fmi3Float64,
            ) -> fmi3Status {
                with_instance::<M>(c, "fmi3EnterInitializationMode", F::EnterInitializationMode, |i| {
                    imp::enter_initialization_mode(i, start, stop_defined.then_some(stop))
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                with_instance::<M>(c, "fmi3ExitInitializationMode", F::ExitInitializationMode, |i| {
                    $crate::instance::exit_initialization_mode(i, "fmi3ExitInitializationMode")
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                with_instance::<M>(c, "fmi3Terminate", F::Terminate, $crate::instance::terminate)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                with_instance::<M>(c, "fmi3Reset", F::Reset, $crate::instance::reset)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                t: fmi3Float64,
                h: fmi3Float64,
                _no_set_prior: fmi3Boolean,
                event_handling_needed: *mut fmi3Boolean,
                terminate_simulation: *mut fmi3Boolean,
                early_return: *mut fmi3Boolean,
                last_successful_time: *mut fmi3Float64,
            ) -> fmi3Status {
                with_instance::<M>(c, "fmi3DoStep", F::DoStep, |i| {
                    if event_handling_needed.is_null() || terminate_simulation.is_null() || early_return.is_null() || last_successful_time.is_null() {
                        return i.report("fmi3DoStep", "an output argument is NULL");
                    }
                    let mut last = 0.0;
                    let s = imp::do_step(i, t, h, &mut last);
                    // SAFETY: the four pointers are non-NULL (checked above) and point to the importer's variables.
                    unsafe {
                        *event_handling_needed = false;
                        *terminate_simulation = false;
                        *early_return = false;
                        *last_successful_time = last;
                    }
                    s
                })
            }

            $crate::__fmi3_getter!(fmi3GetFloat64, fmi3Float64, get_float64);
            $crate::__fmi3_getter!(fmi3GetInt32, fmi3Int32, get_int32);
            $crate::__fmi3_getter!(fmi3GetInt64, fmi3Int64, get_int64);
            $crate::__fmi3_getter!(fmi3GetUInt64, fmi3UInt64, get_uint64);
            $crate::__fmi3_getter!(fmi3GetBoolean, fmi3Boolean, get_boolean);
            $crate::__fmi3_getter!(fmi3GetString, fmi3String, get_string);
            $crate::__fmi3_setter!(fmi3SetFloat64, fmi3Float64, set_float64);
            $crate::__fmi3_setter!(fmi3SetInt32, fmi3Int32, set_int32);
            $crate::__fmi3_setter!(fmi3SetInt64, fmi3Int64, set_int64);
            $crate::__fmi3_setter!(fmi3SetUInt64, fmi3UInt64, set_uint64);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, val: *const fmi3Boolean, nv: usize) -> fmi3Status {
                // The values are read as bytes (fmi3Boolean is a C bool, one byte): a byte other
                // than 0 or 1 is not a valid Rust bool, and an importer's array may hold one.
                // SAFETY: `vr` holds `n` and `val` `nv` one-byte elements, as the standard defines; slice refuses NULL with a non-zero count.
                with_instance::<M>(c, "fmi3SetBoolean", F::Set, |i| match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice(val as *const u8, nv) }) {
                    (Some(vr), Some(val)) => imp::set_boolean(i, vr, &val.iter().map(|&b| b != 0).collect::<Vec<bool>>()),
                    _ => i.null_argument("fmi3SetBoolean"),
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, val: *const fmi3String, nv: usize) -> fmi3Status {
                // SAFETY: `vr` holds `n` and `val` `nv` elements, as the standard defines; slice refuses NULL with a non-zero count.
                with_instance::<M>(c, "fmi3SetString", F::Set, |i| match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice(val, nv) }) {
                    // SAFETY: each string of the importer's array is NULL or NUL-terminated; set_string checks for NULL.
                    (Some(vr), Some(val)) => unsafe { imp::set_string(i, vr, val) },
                    _ => i.null_argument("fmi3SetString"),
                })
            }

            // Types no variable of this FMU has: nothing to do for no value references, else refused by name.
            $crate::__fmi3_no_type!(fmi3GetFloat32, *mut fmi3Float32, F::Get);
            $crate::__fmi3_no_type!(fmi3GetInt8, *mut fmi3Int8, F::Get);
            $crate::__fmi3_no_type!(fmi3GetUInt8, *mut fmi3UInt8, F::Get);
            $crate::__fmi3_no_type!(fmi3GetInt16, *mut fmi3Int16, F::Get);
            $crate::__fmi3_no_type!(fmi3GetUInt16, *mut fmi3UInt16, F::Get);
            $crate::__fmi3_no_type!(fmi3GetUInt32, *mut fmi3UInt32, F::Get);
            $crate::__fmi3_no_type!(fmi3SetFloat32, *const fmi3Float32, F::Set);
            $crate::__fmi3_no_type!(fmi3SetInt8, *const fmi3Int8, F::Set);
            $crate::__fmi3_no_type!(fmi3SetUInt8, *const fmi3UInt8, F::Set);
            $crate::__fmi3_no_type!(fmi3SetInt16, *const fmi3Int16, F::Set);
            $crate::__fmi3_no_type!(fmi3SetUInt16, *const fmi3UInt16, F::Set);
            $crate::__fmi3_no_type!(fmi3SetUInt32, *const fmi3UInt32, F::Set);

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _sizes: *mut usize, _v: *mut fmi3Binary, _nv: usize) -> fmi3Status {
                // SAFETY: `vr` holds `n` elements, as the standard defines; slice refuses NULL with n > 0.
                with_instance::<M>(c, "fmi3GetBinary", F::Get, |i| match unsafe { imp::slice(vr, n) } {
                    Some(vr) => imp::no_variable_of_type(i, "fmi3GetBinary", vr),
                    None => i.null_argument("fmi3GetBinary"),
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _sizes: *const usize, _v: *const fmi3Binary, _nv: usize) -> fmi3Status {
                // SAFETY: `vr` holds `n` elements, as the standard defines; slice refuses NULL with n > 0.
                with_instance::<M>(c, "fmi3SetBinary", F::Set, |i| match unsafe { imp::slice(vr, n) } {
                    Some(vr) => imp::no_variable_of_type(i, "fmi3SetBinary", vr),
                    None => i.null_argument("fmi3SetBinary"),
                })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: `s` is NULL (checked inside) or the importer's FMUState slot.
                with_instance::<M>(c, "fmi3GetFMUState", F::FmuState, |i| unsafe { $crate::instance::get_fmu_state(i, "fmi3GetFMUState", s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
                // SAFETY: `s` is NULL (checked inside) or a state this FMU handed out and the importer has not freed.
                with_instance::<M>(c, "fmi3SetFMUState", F::FmuState, |i| unsafe { $crate::instance::set_fmu_state(i, "fmi3SetFMUState", s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: `s` is NULL (checked inside) or the importer's slot holding NULL or a state of this instance.
                with_instance::<M>(c, "fmi3FreeFMUState", F::FmuState, |i| unsafe { $crate::instance::free_fmu_state(i, "fmi3FreeFMUState", s) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(c: fmi3Instance, s: fmi3FMUState, size: *mut usize) -> fmi3Status {
                // SAFETY: `s` is NULL or a state this FMU handed out and the importer has not freed; `size` is NULL or the importer's size_t.
                with_instance::<M>(c, "fmi3SerializedFMUStateSize", F::FmuState, |i| unsafe { $crate::instance::serialized_size(i, "fmi3SerializedFMUStateSize", s, size) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(c: fmi3Instance, s: fmi3FMUState, buf: *mut fmi3Byte, size: usize) -> fmi3Status {
                // SAFETY: `s` as above; `buf` is NULL or the importer's buffer of `size` bytes.
                with_instance::<M>(c, "fmi3SerializeFMUState", F::FmuState, |i| unsafe { $crate::instance::serialize_into(i, "fmi3SerializeFMUState", s, buf, size) })
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(c: fmi3Instance, buf: *const fmi3Byte, size: usize, s: *mut fmi3FMUState) -> fmi3Status {
                // SAFETY: `buf` is NULL or holds `size` bytes; `s` is NULL or the importer's FMUState slot.
                with_instance::<M>(c, "fmi3DeserializeFMUState", F::FmuState, |i| unsafe { $crate::instance::deserialize_into(i, "fmi3DeserializeFMUState", buf, size, s) })
            }

            // What this FMU does not provide: refused in any state with a log line saying why.
            $crate::__fmi3_not_provided!(fmi3GetNumberOfVariableDependencies(vr: fmi3ValueReference, n: *mut usize), "no variable dependencies are declared");
            $crate::__fmi3_not_provided!(fmi3GetVariableDependencies(d: fmi3ValueReference, e: *mut usize, i: *mut fmi3ValueReference, ei: *mut usize, k: *mut fmi3DependencyKind, n: usize), "no variable dependencies are declared");
            $crate::__fmi3_not_provided!(fmi3GetDirectionalDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, s: *const fmi3Float64, ns: usize, v: *mut fmi3Float64, nv: usize), "providesDirectionalDerivatives is false");
            $crate::__fmi3_not_provided!(fmi3GetAdjointDerivative(u: *const fmi3ValueReference, nu: usize, k: *const fmi3ValueReference, nk: usize, s: *const fmi3Float64, ns: usize, v: *mut fmi3Float64, nv: usize), "providesAdjointDerivatives is false");
            $crate::__fmi3_not_provided!(fmi3GetOutputDerivatives(vr: *const fmi3ValueReference, n: usize, o: *const fmi3Int32, v: *mut fmi3Float64, nv: usize), "maxOutputDerivativeOrder is 0");
            $crate::__fmi3_not_provided!(fmi3EnterEventMode(), "this FMU has no event mode");
            $crate::__fmi3_not_provided!(fmi3EnterStepMode(), "this FMU has no event mode: it is in Step Mode after fmi3ExitInitializationMode");
            $crate::__fmi3_not_provided!(fmi3UpdateDiscreteStates(a: *mut fmi3Boolean, b: *mut fmi3Boolean, c2: *mut fmi3Boolean, d: *mut fmi3Boolean, e: *mut fmi3Boolean, t: *mut fmi3Float64), "this FMU has no event mode");
            $crate::__fmi3_not_provided!(fmi3EvaluateDiscreteStates(), "this FMU has no event mode");
            $crate::__fmi3_not_provided!(fmi3GetClock(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Clock), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3SetClock(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Clock), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3GetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float64, q: *mut fmi3IntervalQualifier), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3GetIntervalFraction(vr: *const fmi3ValueReference, n: usize, a: *mut fmi3UInt64, b: *mut fmi3UInt64, q: *mut fmi3IntervalQualifier), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3GetShiftDecimal(vr: *const fmi3ValueReference, n: usize, v: *mut fmi3Float64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3GetShiftFraction(vr: *const fmi3ValueReference, n: usize, a: *mut fmi3UInt64, b: *mut fmi3UInt64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3SetIntervalDecimal(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3SetIntervalFraction(vr: *const fmi3ValueReference, n: usize, a: *const fmi3UInt64, b: *const fmi3UInt64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3SetShiftDecimal(vr: *const fmi3ValueReference, n: usize, v: *const fmi3Float64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3SetShiftFraction(vr: *const fmi3ValueReference, n: usize, a: *const fmi3UInt64, b: *const fmi3UInt64), "this FMU has no clocks");
            $crate::__fmi3_not_provided!(fmi3ActivateModelPartition(vr: fmi3ValueReference, t: fmi3Float64), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3EnterContinuousTimeMode(), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3CompletedIntegratorStep(p: fmi3Boolean, e: *mut fmi3Boolean, t: *mut fmi3Boolean), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3SetTime(t: fmi3Float64), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3SetContinuousStates(x: *const fmi3Float64, n: usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetContinuousStateDerivatives(x: *mut fmi3Float64, n: usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetEventIndicators(x: *mut fmi3Float64, n: usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetContinuousStates(x: *mut fmi3Float64, n: usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetNominalsOfContinuousStates(x: *mut fmi3Float64, n: usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetNumberOfEventIndicators(n: *mut usize), "this FMU is Co-Simulation only");
            $crate::__fmi3_not_provided!(fmi3GetNumberOfContinuousStates(n: *mut usize), "this FMU is Co-Simulation only");

            /// Compile-time check of every export against the FMI 3.0 header typedefs.
            #[allow(dead_code)]
            fn type_check() {
                let _: fmi3GetVersionTYPE = Some(fmi3GetVersion);
                let _: fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
                let _: fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
                let _: fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
                let _: fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
                let _: fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
                let _: fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
                let _: fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
                let _: fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
                let _: fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
                let _: fmi3TerminateTYPE = Some(fmi3Terminate);
                let _: fmi3ResetTYPE = Some(fmi3Reset);
                let _: fmi3DoStepTYPE = Some(fmi3DoStep);
                let _: fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
                let _: fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
                let _: fmi3GetInt8TYPE = Some(fmi3GetInt8);
                let _: fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
                let _: fmi3GetInt16TYPE = Some(fmi3GetInt16);
                let _: fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
                let _: fmi3GetInt32TYPE = Some(fmi3GetInt32);
                let _: fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
                let _: fmi3GetInt64TYPE = Some(fmi3GetInt64);
                let _: fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
                let _: fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
                let _: fmi3GetStringTYPE = Some(fmi3GetString);
                let _: fmi3GetBinaryTYPE = Some(fmi3GetBinary);
                let _: fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
                let _: fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
                let _: fmi3SetInt8TYPE = Some(fmi3SetInt8);
                let _: fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
                let _: fmi3SetInt16TYPE = Some(fmi3SetInt16);
                let _: fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
                let _: fmi3SetInt32TYPE = Some(fmi3SetInt32);
                let _: fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
                let _: fmi3SetInt64TYPE = Some(fmi3SetInt64);
                let _: fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
                let _: fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
                let _: fmi3SetStringTYPE = Some(fmi3SetString);
                let _: fmi3SetBinaryTYPE = Some(fmi3SetBinary);
                let _: fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
                let _: fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
                let _: fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
                let _: fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
                let _: fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
                let _: fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
                let _: fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
                let _: fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
                let _: fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
                let _: fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
                let _: fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
                let _: fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
                let _: fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
                let _: fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
                let _: fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
                let _: fmi3GetClockTYPE = Some(fmi3GetClock);
                let _: fmi3SetClockTYPE = Some(fmi3SetClock);
                let _: fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
                let _: fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
                let _: fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
                let _: fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
                let _: fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
                let _: fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
                let _: fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
                let _: fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
                let _: fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
                let _: fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
                let _: fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
                let _: fmi3SetTimeTYPE = Some(fmi3SetTime);
                let _: fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
                let _: fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
                let _: fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
                let _: fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
                let _: fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
                let _: fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
                let _: fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
            }
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_getter {
    ($fname:ident, $ty:ty, $imp:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, out: *mut $ty, nv: usize) -> fmi3Status {
            // SAFETY: `vr` holds `n` and `out` `nv` elements, as the standard defines; slice refuses NULL with a non-zero count, and the importer's arrays do not alias.
            with_instance::<M>(c, stringify!($fname), F::Get, |i| {
                match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice_mut(out, nv) }) {
                    (Some(vr), Some(out)) => imp::$imp(i, vr, out),
                    _ => i.null_argument(stringify!($fname)),
                }
            })
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_setter {
    ($fname:ident, $ty:ty, $imp:ident) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            n: usize,
            val: *const $ty,
            nv: usize,
        ) -> fmi3Status {
            // SAFETY: `vr` holds `n` and `val` `nv` elements, as the standard defines; slice refuses NULL with a non-zero count.
            with_instance::<M>(c, stringify!($fname), F::Set, |i| match (unsafe { imp::slice(vr, n) }, unsafe { imp::slice(val, nv) }) {
                (Some(vr), Some(val)) => imp::$imp(i, vr, val),
                _ => i.null_argument(stringify!($fname)),
            })
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_no_type {
    ($fname:ident, $ptr:ty, $function:expr) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi3Instance, vr: *const fmi3ValueReference, n: usize, _v: $ptr, _nv: usize) -> fmi3Status {
            // SAFETY: `vr` holds `n` elements, as the standard defines; slice refuses NULL with n > 0.
            with_instance::<M>(c, stringify!($fname), $function, |i| match unsafe { imp::slice(vr, n) } {
                Some(vr) => imp::no_variable_of_type(i, stringify!($fname), vr),
                None => i.null_argument(stringify!($fname)),
            })
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_not_provided {
    ($fname:ident ( $($arg:ident : $ty:ty),* ), $why:expr) => {
        #[no_mangle]
        pub unsafe extern "C" fn $fname(c: fmi3Instance, $($arg: $ty),*) -> fmi3Status {
            $(let _ = $arg;)*
            with_instance::<M>(c, stringify!($fname), F::NotProvided, |i| $crate::instance::unsupported(i, stringify!($fname), $why))
        }
    };
}
