//! Fixed-rate scheduling: a timer interrupt counts ticks (one per period); the main loop runs
//! one period per tick. A period that is still running when the next tick comes is an overrun;
//! the ticks it covered are not made up (the node does not run periods back to back to catch
//! up beyond the one pending tick).

/// Tick bookkeeping of the main loop. `ticks` is the interrupt's free-running (wrapping) count.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Schedule {
    /// The tick count when the last period started.
    last_start: Option<u32>,
    /// Periods that overran (the next tick came before they ended).
    pub overruns: u32,
    /// Ticks that passed without a period of their own.
    pub missed_ticks: u32,
    /// Periods run.
    pub periods: u32,
}

/// What the main loop should do now.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// No new tick since the last period started: wait.
    Wait,
    /// Run a period; `missed` ticks came and went without one.
    Run {
        /// Ticks skipped since the previous period.
        missed: u32,
    },
}

impl Schedule {
    /// A schedule that has run nothing.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            last_start: None,
            overruns: 0,
            missed_ticks: 0,
            periods: 0,
        }
    }

    /// Whether to start a period at tick count `ticks`.
    pub fn start(&mut self, ticks: u32) -> Start {
        let missed = match self.last_start {
            Some(t) if t == ticks => return Start::Wait,
            Some(t) => ticks.wrapping_sub(t).saturating_sub(1),
            None => 0,
        };
        self.last_start = Some(ticks);
        self.missed_ticks = self.missed_ticks.saturating_add(missed);
        self.periods = self.periods.wrapping_add(1);
        Start::Run { missed }
    }

    /// The period that started last ended at tick count `ticks`; returns whether it overran.
    pub fn finish(&mut self, ticks: u32) -> bool {
        let overran = self.last_start.is_some_and(|t| t != ticks);
        if overran {
            self.overruns = self.overruns.saturating_add(1);
        }
        overran
    }
}

#[cfg(test)]
mod tests {
    use super::{Schedule, Start};

    #[test]
    fn one_period_per_tick() {
        let mut s = Schedule::new();
        assert_eq!(s.start(0), Start::Run { missed: 0 });
        assert!(!s.finish(0));
        assert_eq!(s.start(0), Start::Wait);
        assert_eq!(s.start(1), Start::Run { missed: 0 });
        assert!(!s.finish(1));
        assert_eq!(s.start(1), Start::Wait);
        assert_eq!((s.periods, s.overruns, s.missed_ticks), (2, 0, 0));
    }

    #[test]
    fn overruns_and_missed_ticks() {
        let mut s = Schedule::new();
        assert_eq!(s.start(10), Start::Run { missed: 0 });
        // The period ran until tick 13: it overran, and ticks 11 and 12 had no period.
        assert!(s.finish(13));
        assert_eq!(s.start(13), Start::Run { missed: 2 });
        assert!(!s.finish(13));
        assert_eq!((s.periods, s.overruns, s.missed_ticks), (2, 1, 2));
    }

    #[test]
    fn the_tick_counter_wraps() {
        let mut s = Schedule::new();
        assert_eq!(s.start(u32::MAX), Start::Run { missed: 0 });
        assert!(s.finish(0));
        assert_eq!(s.start(1), Start::Run { missed: 1 });
        assert_eq!(s.missed_ticks, 1);
    }
}
