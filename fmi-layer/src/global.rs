//! Lazily built globals that the library frees when it is unloaded. A `OnceLock` is never
//! dropped, so every dlopen/dlclose of the FMU leaked its tables (about 29 KB): importers unload
//! the library after each run, and a Monte Carlo of thousands of runs in one process grew by
//! megabytes. `export_fmu!` registers a hook that frees them at unload, on every platform (unload.rs).

use std::sync::atomic::{AtomicPtr, Ordering};

pub struct Global<T>(AtomicPtr<T>);

impl<T> Global<T> {
    pub const fn new() -> Self {
        Global(AtomicPtr::new(std::ptr::null_mut()))
    }

    /// The value, built by `f` on first use (by one thread; a racing build is dropped).
    pub fn get_or_init(&'static self, f: impl FnOnce() -> T) -> &'static T {
        let p = self.0.load(Ordering::Acquire);
        if !p.is_null() {
            // SAFETY: a pointer from Box::into_raw below, freed only by `free` at unload.
            return unsafe { &*p };
        }
        let new = Box::into_raw(Box::new(f()));
        match self.0.compare_exchange(std::ptr::null_mut(), new, Ordering::AcqRel, Ordering::Acquire) {
            // SAFETY: `new` came from Box::into_raw and is now owned by the global.
            Ok(_) => unsafe { &*new },
            Err(existing) => {
                // SAFETY: `new` lost the race and was never shared; `existing` is the global's.
                drop(unsafe { Box::from_raw(new) });
                // SAFETY: `existing` is the global's value, from Box::into_raw, freed only at unload.
                unsafe { &*existing }
            }
        }
    }

    /// Free the value.
    ///
    /// # Safety
    /// No reference `get_or_init` handed out may be used afterwards: call it only when the
    /// library is being unloaded.
    pub unsafe fn free(&self) {
        let p = self.0.swap(std::ptr::null_mut(), Ordering::AcqRel);
        if !p.is_null() {
            // SAFETY: the pointer came from Box::into_raw in get_or_init; it is freed once.
            drop(unsafe { Box::from_raw(p) });
        }
    }
}

impl<T> Default for Global<T> {
    fn default() -> Self {
        Self::new()
    }
}
