//! Where a render's time goes: shading, mapping (u-v points to 3D pixel space, and the
//! pieces' conservative bounds: the geometry the sampler asks for), filtering (Step 6's
//! sends into object images, finalizing them and compositing), and the rest (the
//! sampler's own bookkeeping: the rate tests, splitting, gathering points; and reading the
//! RIB). Mapping and the rest together are the sampler's share.
//!
//! Why CPU time: the work runs on every thread of the pool at once, so wall-clock spans
//! of the parts overlap. Each part's spans are summed over threads (their durations on
//! whichever thread ran them), and the whole is the process's CPU time over the world
//! block, so the three shares add up to it. With more than one thread, rayon's idle
//! threads spin briefly before sleeping, and that CPU time lands in "the rest": the shares
//! are cleanest with `--threads 1`.
//!
//! Spans are exclusive per thread: a thread waiting inside a film send may run other
//! rayon work meanwhile (a sampler block that shades, say); the inner span's time is taken
//! out of the outer one, so nothing is counted twice.

use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

/// Nanoseconds spent per part, summed over threads.
#[derive(Debug, Default)]
pub struct Timing {
    shading: AtomicU64,
    mapping: AtomicU64,
    filtering: AtomicU64,
}

/// Which part a span of work belongs to.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Part {
    Shading,
    Mapping,
    Filtering,
}

thread_local! {
    /// The span open on this thread: its timing, part, and when it (last) resumed.
    static OPEN: Cell<Option<(*const Timing, Part, Instant)>> = const { Cell::new(None) };
}

impl Timing {
    /// Runs `f`, adding its duration to `part`, less the time of spans nested in it.
    pub(crate) fn time<T>(&self, part: Part, f: impl FnOnce() -> T) -> T {
        let now = Instant::now();
        let outer = OPEN.with(|o| o.replace(Some((std::ptr::from_ref(self), part, now))));
        if let Some((timing, outer_part, since)) = outer {
            Self::add_from(timing, self, outer_part, now - since);
        }
        let r = f();
        let end = Instant::now();
        if let Some((_, _, since)) = OPEN.with(Cell::get) {
            self.add(part, end - since);
        }
        OPEN.with(|o| o.set(outer.map(|(t, p, _)| (t, p, end))));
        r
    }

    /// Adds `d` to the outer span's timing: `self` if it is the same one, else nothing
    /// (spans of two renders nested on one thread are each other's business only by
    /// accident; their totals are per world block).
    fn add_from(outer: *const Timing, inner: &Timing, part: Part, d: Duration) {
        if std::ptr::eq(outer, inner) {
            inner.add(part, d);
        }
    }

    fn add(&self, part: Part, d: Duration) {
        let ns = u64::try_from(d.as_nanos()).unwrap_or(u64::MAX);
        self.counter(part).fetch_add(ns, Ordering::Relaxed);
    }

    fn counter(&self, part: Part) -> &AtomicU64 {
        match part {
            Part::Shading => &self.shading,
            Part::Mapping => &self.mapping,
            Part::Filtering => &self.filtering,
        }
    }

    fn get(&self, part: Part) -> Duration {
        Duration::from_nanos(self.counter(part).load(Ordering::Relaxed))
    }
}

/// The time of one world block, by part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeShares {
    /// Surface and light shaders, with the surface globals they are given.
    pub shading: Duration,
    /// Mapping u-v points to pixel space and bounding pieces (the sampler's geometry).
    pub mapping: Duration,
    /// Sends into object images, finalizing and compositing them.
    pub filtering: Duration,
    /// Everything else: sampling, and reading the scene.
    pub rest: Duration,
    /// Process CPU time over the world block (or wall time where CPU time is unknown).
    pub total: Duration,
}

impl TimeShares {
    /// The shares of `timing` in a world block that took `total`.
    pub(crate) fn of(timing: &Timing, total: Duration) -> TimeShares {
        let shading = timing.get(Part::Shading);
        let mapping = timing.get(Part::Mapping);
        let filtering = timing.get(Part::Filtering);
        // The parts are measured apart from the total; never let rounding go negative.
        let parts = shading + mapping + filtering;
        let total = total.max(parts);
        TimeShares {
            shading,
            mapping,
            filtering,
            rest: total - parts,
            total,
        }
    }

    /// One line for `--stats`.
    pub fn line(&self) -> String {
        let pct = |d: Duration| {
            if self.total.is_zero() {
                0.0
            } else {
                100.0 * d.as_secs_f64() / self.total.as_secs_f64()
            }
        };
        let sampling = self.mapping + self.rest;
        format!(
            "time (CPU, all threads): shading {:.3} s ({:.1}%), sampling {:.3} s ({:.1}%: \
             mapping {:.3} s, the rest {:.3} s), filtering {:.3} s ({:.1}%), total {:.3} s",
            self.shading.as_secs_f64(),
            pct(self.shading),
            sampling.as_secs_f64(),
            pct(sampling),
            self.mapping.as_secs_f64(),
            self.rest.as_secs_f64(),
            self.filtering.as_secs_f64(),
            pct(self.filtering),
            self.total.as_secs_f64()
        )
    }
}

/// A clock for the world block's total: process CPU time where the platform tells it
/// (Linux's /proc/self/stat), wall time otherwise.
#[derive(Debug)]
pub(crate) struct Clock {
    cpu0: Option<Duration>,
    wall0: Instant,
}

impl Clock {
    pub(crate) fn start() -> Clock {
        Clock {
            cpu0: process_cpu(),
            wall0: Instant::now(),
        }
    }

    pub(crate) fn elapsed(&self) -> Duration {
        match (self.cpu0, process_cpu()) {
            (Some(a), Some(b)) if b >= a => b - a,
            _ => self.wall0.elapsed(),
        }
    }
}

/// User + system CPU time of this process.
fn process_cpu() -> Option<Duration> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15,
    // in clock ticks of 1/100 s (USER_HZ on Linux).
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<u64>().ok());
    Some(Duration::from_millis((ticks(11)? + ticks(12)?) * 10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nested_spans_are_not_counted_twice() {
        // Against the whole span's own wall time rather than fixed bounds, so that a loaded
        // machine (sleeps that overrun) cannot fail it: counted twice, the inner 40 ms
        // would make the two parts add up to more than the whole.
        let t = Timing::default();
        let start = Instant::now();
        t.time(Part::Filtering, || {
            std::thread::sleep(Duration::from_millis(20));
            t.time(Part::Shading, || {
                std::thread::sleep(Duration::from_millis(40))
            });
        });
        let whole = start.elapsed();
        let (f, s) = (t.get(Part::Filtering), t.get(Part::Shading));
        assert!(s >= Duration::from_millis(40), "{s:?}");
        assert!(f >= Duration::from_millis(20), "{f:?}");
        assert!(
            f + s <= whole,
            "filtering {f:?} + shading {s:?} exceed the whole {whole:?}: counted twice"
        );
    }

    #[test]
    fn parts_add_up_to_the_total() {
        let t = Timing::default();
        t.time(Part::Shading, || {
            std::thread::sleep(Duration::from_millis(3))
        });
        t.time(Part::Filtering, || {
            std::thread::sleep(Duration::from_millis(2))
        });
        let s = TimeShares::of(&t, Duration::from_millis(10));
        assert!(s.shading >= Duration::from_millis(3));
        assert!(s.filtering >= Duration::from_millis(2));
        assert_eq!(s.shading + s.mapping + s.filtering + s.rest, s.total);
        // A total measured smaller than its parts is raised to them.
        let s = TimeShares::of(&t, Duration::ZERO);
        assert_eq!(s.rest, Duration::ZERO);
        assert_eq!(s.total, s.shading + s.mapping + s.filtering);
        assert!(s.line().contains("shading"));
    }
}
