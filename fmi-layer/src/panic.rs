//! Panics at the C boundary: caught, and silenced. A panic inside an FMI call must neither unwind
//! into the importer nor write to the host's stderr (with a backtrace under RUST_BACKTRACE). A
//! panic hook, installed once, records the message while an FMI call runs on this thread and
//! defers to the previous hook otherwise; the boundary logs the message through the FMI logger.
//! A cdylib links its own copy of std, so the hook governs only this library's panics.

use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

thread_local! {
    static DEPTH: Cell<u32> = const { Cell::new(0) };
    static MESSAGE: RefCell<Option<String>> = const { RefCell::new(None) };
}

fn install() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if DEPTH.with(|d| d.get()) > 0 {
                MESSAGE.with(|m| *m.borrow_mut() = Some(info.to_string()));
            } else {
                previous(info);
            }
        }));
    });
}

/// Run `f`; a panic becomes Err with its message (file, line and text), printed nowhere.
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    install();
    DEPTH.with(|d| d.set(d.get() + 1));
    let r = catch_unwind(AssertUnwindSafe(f));
    DEPTH.with(|d| d.set(d.get() - 1));
    r.map_err(|payload| {
        MESSAGE.with(|m| m.borrow_mut().take()).unwrap_or_else(|| {
            payload.downcast_ref::<&str>().map(|s| s.to_string()).or_else(|| payload.downcast_ref::<String>().cloned()).unwrap_or_default()
        })
    })
}

/// Remove the hook (at unload): the previous hook is not restored, std's default takes over,
/// and the boxed hook is freed.
pub fn uninstall() {
    drop(std::panic::take_hook());
}
