//! The FMUs' log messages, kept per thread so that a failed point can say what the FMU said.
//!
//! The `fmi` crate passes every message an FMU logs to the `log` facade, with the module path
//! `logger` and the instance name as the target; [`capture`] installs the logger that keeps
//! them. An FMU logs from inside the call that fails, on the calling thread, so the messages of
//! a thread are those of its own instances.

use std::cell::RefCell;
use std::sync::OnceLock;

thread_local! {
    static MESSAGES: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

struct Keeper;

impl log::Log for Keeper {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }

    fn log(&self, record: &log::Record<'_>) {
        if record.module_path() == Some("logger") {
            let text = format!("{}: {}", record.target(), record.args());
            MESSAGES.with(|m| m.borrow_mut().push(text));
        }
    }

    fn flush(&self) {}
}

static KEEPER: Keeper = Keeper;

/// Keeps the FMUs' log messages from now on, so that a failed point's error ends with them.
/// Returns false (and keeps nothing) when the process already has another logger.
pub fn capture() -> bool {
    static INSTALLED: OnceLock<bool> = OnceLock::new();
    *INSTALLED.get_or_init(|| {
        let installed = log::set_logger(&KEEPER).is_ok();
        if installed {
            // The fmi crate passes an FMU's fmi2Discard messages at the trace level.
            log::set_max_level(log::LevelFilter::Trace);
        }
        installed
    })
}

/// Forgets the messages kept so far on this thread.
pub(crate) fn clear() {
    MESSAGES.with(|m| m.borrow_mut().clear());
}

/// The messages kept on this thread since the last [`clear`] or `take`.
pub(crate) fn take() -> Vec<String> {
    MESSAGES.with(|m| std::mem::take(&mut *m.borrow_mut()))
}
