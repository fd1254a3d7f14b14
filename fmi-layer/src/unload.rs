//! A function the shared library runs when it is unloaded, on each object format: the hook that
//! frees the model's globals (`global.rs`), so that an importer that loads and unloads the FMU
//! for every run does not leak. Version-neutral: the FMI exports call `on_unload!` once.
//!
//! - ELF (Linux): a destructor in `.fini_array`, which `dlclose` and `exit` run.
//! - Mach-O (macOS): dyld no longer runs `__mod_term_func` terminators; it runs the `__cxa_atexit`
//!   handlers registered against an image's `__dso_handle` when `dlclose` unloads that image (and
//!   at exit). So a constructor in `__mod_init_func` registers the hook there.
//! - PE (Windows): `DllMain` on `DLL_PROCESS_DETACH`, which `FreeLibrary` calls (the linker drops
//!   a `.fini_array` section from a DLL without a word). mingw's startup code calls the DLL's own
//!   `DllMain`. Only when `FreeLibrary` unloads the DLL: at process exit the other threads are
//!   gone mid-call and Windows frees everything anyway. It runs under the loader lock; it takes
//!   the build cache's and the panic hook's locks, which no other thread holds unless the
//!   importer unloads the library while calling it.
//!
//! Known limits: the ELF and Mach-O hooks also run at `exit`, while another thread could still
//! be inside a call; and macOS does not unload an image that has registered thread-local
//! destructors (the layer's panic message registers one after the first caught panic), so
//! there `dlclose` then keeps the image and its globals, which the next load uses again.

#[macro_export]
#[doc(hidden)]
macro_rules! on_unload {
    ($hook:path) => {
        // The loader calls each `.fini_array` entry as an `extern "C" fn()`, which this is.
        #[cfg(all(not(target_vendor = "apple"), not(windows)))]
        #[used]
        #[unsafe(link_section = ".fini_array")]
        static ON_UNLOAD: extern "C" fn() = $hook;

        #[cfg(target_vendor = "apple")]
        const _: () = {
            unsafe extern "C" {
                static __dso_handle: u8;
                fn __cxa_atexit(
                    f: extern "C" fn(*mut ::std::ffi::c_void),
                    arg: *mut ::std::ffi::c_void,
                    dso: *const u8,
                ) -> ::std::ffi::c_int;
            }
            extern "C" fn run(_: *mut ::std::ffi::c_void) {
                $hook()
            }
            extern "C" fn register() {
                // SAFETY: `__dso_handle` is the linker's handle of this image, which names the
                // image to `__cxa_atexit`; `run` takes no data and is called once, at unload.
                unsafe { __cxa_atexit(run, ::std::ptr::null_mut(), &raw const __dso_handle) };
            }
            // dyld calls each `__mod_init_func` entry as an `extern "C" fn()` when it loads
            // the image, which this is.
            #[used]
            #[unsafe(link_section = "__DATA,__mod_init_func")]
            static REGISTER: extern "C" fn() = register;
        };

        #[cfg(windows)]
        #[no_mangle]
        pub extern "system" fn DllMain(_module: *mut ::std::ffi::c_void, reason: u32, reserved: *mut ::std::ffi::c_void) -> i32 {
            const DLL_PROCESS_DETACH: u32 = 0;
            // `reserved` is NULL when FreeLibrary unloads the DLL, not NULL at process exit.
            if reason == DLL_PROCESS_DETACH && reserved.is_null() {
                $hook();
            }
            1 // TRUE: attaching never fails
        }
    };
}
