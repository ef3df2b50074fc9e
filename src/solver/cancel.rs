//! Stopping a computation whose answer nobody waits for any more.
//!
//! The HTTP layer runs each large computation on a blocking thread inside [`scope`] with a
//! token that it sets when the request is dropped (its client has gone, or its time is up).
//! The solver's long loops (series sampling, the exact peak search, the friction half cycles)
//! call [`requested`] every few thousand steps and stop early; what they return then is
//! incomplete and is discarded by the caller, which checks [`Token::is_set`].
//!
//! A thread-local rather than a parameter: the solver's functions stay the pure functions of
//! their physical inputs that their documentation and tests describe, and a computation run
//! outside any scope (a test, a benchmark) is never cancelled.

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// How many steps a long loop takes between two looks at the token.
pub const CHECK_EVERY: usize = 4096;

/// A cancellation flag shared between a request and its computation.
#[derive(Debug, Clone, Default)]
pub struct Token(Arc<AtomicBool>);

impl Token {
    /// A token not set.
    pub fn new() -> Token {
        Token::default()
    }

    /// Asks the computation to stop.
    pub fn set(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether it has been asked to stop.
    pub fn is_set(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

thread_local! {
    static CURRENT: RefCell<Option<Token>> = const { RefCell::new(None) };
}

/// Runs `work` with `token` as this thread's cancellation token.
pub fn scope<R>(token: &Token, work: impl FnOnce() -> R) -> R {
    struct Restore(Option<Token>);
    impl Drop for Restore {
        fn drop(&mut self) {
            let previous = self.0.take();
            CURRENT.with(|c| *c.borrow_mut() = previous);
        }
    }
    let previous = CURRENT.with(|c| c.borrow_mut().replace(token.clone()));
    let _restore = Restore(previous);
    work()
}

/// Whether the computation running on this thread has been asked to stop.
pub fn requested() -> bool {
    CURRENT.with(|c| c.borrow().as_ref().is_some_and(Token::is_set))
}

/// This thread's token, if it runs inside a [`scope`]: for a helper thread of the same
/// computation to run inside it too.
pub fn current() -> Option<Token> {
    CURRENT.with(|c| c.borrow().clone())
}

/// Runs `work` inside `token`'s scope, or outside any if there is none.
pub fn within<R>(token: Option<&Token>, work: impl FnOnce() -> R) -> R {
    match token {
        Some(token) => scope(token, work),
        None => work(),
    }
}

/// `requested()`, looked at only every [`CHECK_EVERY`] steps of a loop over `step`.
#[inline]
pub fn requested_at(step: usize) -> bool {
    step.is_multiple_of(CHECK_EVERY) && requested()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_seen_only_inside_its_scope() {
        let token = Token::new();
        assert!(!requested());
        scope(&token, || {
            assert!(!requested());
            token.set();
            assert!(requested());
            assert!(requested_at(0));
            assert!(!requested_at(1));
        });
        assert!(!requested(), "restored after the scope");
    }

    #[test]
    fn a_helper_thread_sees_the_token_it_is_given() {
        let token = Token::new();
        scope(&token, || {
            let inherited = current();
            token.set();
            let seen = std::thread::scope(|s| {
                s.spawn(|| within(inherited.as_ref(), requested))
                    .join()
                    .unwrap_or(false)
            });
            assert!(seen);
            // Without the token handed over, a new thread sees none.
            let bare = std::thread::scope(|s| s.spawn(requested).join().unwrap_or(true));
            assert!(!bare);
        });
        assert!(current().is_none());
    }
}
