//! `export_fmu!(Model)`: one shared library with both versions' C ABI (`__export_fmi2!`,
//! `__export_fmi3!`, which a model crate does not call itself) and the one unload hook that frees
//! the model's globals (unload.rs).

#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__export_fmi2!($model);
        $crate::__export_fmi3!($model);

        #[allow(non_snake_case)]
        mod fmu_unload {
            /// Runs when the library is unloaded (dlclose, FreeLibrary): frees the model's
            /// globals and the panic hook, so reloading the FMU does not leak (unload.rs).
            extern "C" fn unload_globals() {
                $crate::instance::guarded((), || {
                    // SAFETY: the library is going away; no FMI call runs or follows.
                    unsafe { <$model as $crate::CoSimulation>::unload() };
                    $crate::panic::uninstall();
                })
            }

            $crate::on_unload!(unload_globals);
        }
    };
}
