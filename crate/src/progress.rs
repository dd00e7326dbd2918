//! Progress and cancellation for long calls. The core reports `(stage, fraction)`; the
//! caller's callback answers whether to go on. The worker answers from a shared cancel flag,
//! so a cancelled call stops at the next report and returns `Error::Cancelled` with the
//! workspace as it was (long operations build their result aside and commit it only at the end).

use crate::error::{Error, Result};

/// `(stage, fraction)` → go on?
pub type Callback<'a> = dyn FnMut(&str, f64) -> bool + 'a;

pub struct Progress<'a> {
    callback: Option<&'a mut Callback<'a>>,
}

impl<'a> Progress<'a> {
    /// `callback(stage, fraction)` returns `false` to cancel.
    pub fn new(callback: &'a mut Callback<'a>) -> Self {
        Progress { callback: Some(callback) }
    }

    /// Reports nowhere and never cancels.
    pub fn none() -> Progress<'static> {
        Progress { callback: None }
    }

    /// Call at stage boundaries and every few thousand items of a loop, not per item.
    pub fn report(&mut self, stage: &str, fraction: f64) -> Result<()> {
        let go_on = match &mut self.callback {
            Some(f) => f(stage, fraction.clamp(0.0, 1.0)),
            None => true,
        };
        if go_on {
            Ok(())
        } else {
            Err(Error::Cancelled)
        }
    }

    /// Reborrows for a sub-step (so a helper can take `&mut Progress` and the caller keep it).
    pub fn reborrow(&mut self) -> Progress<'_> {
        match &mut self.callback {
            Some(f) => Progress { callback: Some(&mut **f) },
            None => Progress { callback: None },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn false_cancels() {
        let mut calls = 0;
        let mut f = |_: &str, x: f64| {
            calls += 1;
            x < 0.5
        };
        {
            let mut p = Progress::new(&mut f);
            assert!(p.report("a", 0.1).is_ok());
            assert_eq!(p.report("a", 0.9), Err(Error::Cancelled));
        }
        assert_eq!(calls, 2);
        assert!(Progress::none().report("x", 1.0).is_ok());
    }
}
