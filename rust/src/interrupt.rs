//! A stop request that long computations check between chunks of their work.
//!
//! A loop that may run for more than a fraction of a second (a time response, a
//! continuation, a sweep) takes an [`Interrupt`] and calls [`Interrupt::check`] between
//! chunks of its work: every few milliseconds of work, so that a request is answered
//! promptly, and not so often that the checks cost more than about 1 % of the run. A check
//! that finds a request returns [`BogieError::Interrupted`], which the loop passes on with
//! `?` (it is not a failure of the numerics, so it is never turned into a partial result).
//!
//! The checks read nothing and change nothing of the computation: a run that is not
//! stopped gives bitwise the same result with any interrupt, [`Interrupt::NEVER`]
//! included. The Python bindings pass a callback that asks the interpreter whether a signal
//! (Ctrl-C) arrived; Rust callers pass [`Interrupt::NEVER`] or their own callback.

use std::fmt;

use crate::error::{BogieError, Result};

/// A stop request: a callback that says whether to stop, or none ([`Interrupt::NEVER`]).
///
/// The callback must be cheap (it is called every few milliseconds of work) and may be
/// called from any thread (hence `Sync`); once it has returned `true` the computation ends
/// with [`BogieError::Interrupted`].
#[derive(Clone, Copy)]
pub struct Interrupt<'a>(Option<&'a (dyn Fn() -> bool + Sync)>);

impl<'a> Interrupt<'a> {
    /// No stop request ever: the computation runs to its end.
    pub const NEVER: Interrupt<'static> = Interrupt(None);

    /// A stop request asked of `stop` at every [`Interrupt::check`] (`true`: stop).
    pub fn new(stop: &'a (dyn Fn() -> bool + Sync)) -> Self {
        Interrupt(Some(stop))
    }

    /// [`BogieError::Interrupted`] if the callback asks to stop, else `Ok(())`. Call it
    /// between chunks of work lasting a few milliseconds each.
    pub fn check(&self) -> Result<()> {
        match self.0 {
            Some(stop) if stop() => Err(BogieError::Interrupted),
            _ => Ok(()),
        }
    }
}

impl Default for Interrupt<'_> {
    /// [`Interrupt::NEVER`].
    fn default() -> Self {
        Interrupt(None)
    }
}

impl fmt::Debug for Interrupt<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self.0 {
            Some(_) => "Interrupt(callback)",
            None => "Interrupt::NEVER",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn never_and_a_callback_that_says_no_let_the_work_go_on() {
        assert_eq!(Interrupt::NEVER.check(), Ok(()));
        assert_eq!(Interrupt::default().check(), Ok(()));
        let no = || false;
        assert_eq!(Interrupt::new(&no).check(), Ok(()));
    }

    #[test]
    fn a_callback_is_asked_at_every_check_and_its_yes_stops() {
        let calls = AtomicUsize::new(0);
        let third = || calls.fetch_add(1, Ordering::Relaxed) == 2;
        let stop = Interrupt::new(&third);
        assert_eq!(stop.check(), Ok(()));
        assert_eq!(stop.check(), Ok(()));
        assert_eq!(stop.check(), Err(BogieError::Interrupted));
        assert_eq!(calls.load(Ordering::Relaxed), 3);
    }
}
