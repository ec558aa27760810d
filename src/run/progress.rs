//! The progress of a run on standard error: a progress line on a terminal, a line every
//! `-progress N` seconds otherwise, with the recent speed and the time left at that speed.

use crate::sim::Sim;
use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Seconds between progress lines when standard error is not a terminal (`-progress N`; 0:
/// none).
static PROGRESS_EVERY: AtomicU64 = AtomicU64::new(60);

pub fn set_progress_interval(seconds: u64) {
    PROGRESS_EVERY.store(seconds, Ordering::Relaxed);
}

/// The recent speed of a run: steps per second over the last `window` seconds (the speed of a
/// pour falls as beads come in: the time left is counted at the recent speed, not the mean).
#[derive(Clone, Debug)]
pub(crate) struct RecentRate {
    window: f64,
    /// (seconds since the start, step)
    samples: std::collections::VecDeque<(f64, i64)>,
}

impl RecentRate {
    pub fn new(window: f64) -> RecentRate {
        RecentRate {
            window,
            samples: Default::default(),
        }
    }
    pub fn add(&mut self, t: f64, step: i64) {
        self.samples.push_back((t, step));
        // keep one sample at or before the window's start
        while self.samples.len() > 2 && self.samples[1].0 <= t - self.window {
            self.samples.pop_front();
        }
    }
    /// Steps per second over the window, once two samples are apart.
    pub(crate) fn rate(&self) -> Option<f64> {
        let (&(t0, s0), &(t1, s1)) = (self.samples.front()?, self.samples.back()?);
        (t1 > t0).then(|| (s1 - s0) as f64 / (t1 - t0))
    }
    /// Seconds to reach `last` at the recent rate.
    pub fn left(&self, last: i64) -> Option<f64> {
        let &(_, s) = self.samples.back()?;
        let r = self.rate().filter(|&r| r > 0.0)?;
        Some((last - s).max(0) as f64 / r)
    }
}

/// Progress of a run on standard error: on a terminal a progress line (indicatif), cleared
/// before each screen line (src/io/output.rs); otherwise (batch, nohup) one line every
/// `-progress N` seconds (60 by default). Both give the step, the percent done, the recent
/// speed and the time left at that speed.
pub(crate) struct Progress {
    bar: Option<indicatif::ProgressBar>,
    /// seconds between lines when not on a terminal (0: none)
    every: f64,
    start_step: i64,
    last_step: i64,
    t0: Instant,
    next: f64,
    rate: RecentRate,
}

impl Progress {
    pub(crate) fn new(sim: &mut Sim, total: i64) -> Progress {
        let tty = std::io::stderr().is_terminal();
        let every = PROGRESS_EVERY.load(Ordering::Relaxed) as f64;
        let bar = (tty && total > 0 && !sim.check_mode).then(|| {
            let b = indicatif::ProgressBar::with_draw_target(
                Some(total as u64),
                indicatif::ProgressDrawTarget::stderr(),
            );
            // one row whatever the terminal's width: the message is cut to what is left
            if let Ok(st) =
                indicatif::ProgressStyle::with_template("[{bar:20}] {percent:>3}% {wide_msg}")
            {
                b.set_style(st.progress_chars("=> "));
            }
            b
        });
        if let Some(b) = &bar {
            sim.out.progress = Some(b.clone());
        }
        let window = if tty { 30.0 } else { every.max(10.0) };
        let mut rate = RecentRate::new(window);
        rate.add(0.0, sim.sys.step);
        Progress {
            bar,
            every: if tty || total <= 0 { 0.0 } else { every },
            start_step: sim.sys.step,
            last_step: sim.sys.step + total,
            t0: Instant::now(),
            next: every,
            rate,
        }
    }
    fn text(&self, step: i64) -> String {
        let rate = self.rate.rate().map_or("-".into(), |r| {
            crate::printf::c_format("%.4g", r).unwrap_or_default()
        });
        let left = self
            .rate
            .left(self.last_step)
            .map_or("-".into(), |s| crate::files::hms(s.round() as u64));
        format!(
            "step {step} of {}, {rate} steps/s, {left} left",
            self.last_step
        )
    }
    pub(crate) fn tick(&mut self, sim: &Sim) {
        if (self.bar.is_none() && self.every <= 0.0) || sim.sys.step % 16 != 0 {
            return;
        }
        let t = self.t0.elapsed().as_secs_f64();
        if let Some(b) = &self.bar {
            if self
                .rate
                .samples
                .back()
                .is_some_and(|&(t1, _)| t - t1 >= 0.25)
            {
                self.rate.add(t, sim.sys.step);
                b.set_position((sim.sys.step - self.start_step) as u64);
                b.set_message(self.text(sim.sys.step));
            }
        } else if t >= self.next {
            self.rate.add(t, sim.sys.step);
            self.next = t + self.every;
            let done = 100.0 * (sim.sys.step - self.start_step) as f64
                / (self.last_step - self.start_step).max(1) as f64;
            let _ = writeln!(
                std::io::stderr(),
                "sable: {} ({done:.1}% of this run, {} elapsed)",
                self.text(sim.sys.step),
                crate::files::hms(t as u64)
            );
        }
    }
    pub(crate) fn done(&mut self, sim: &mut Sim) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
            sim.out.progress = None;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::RecentRate;

    /// A run that slows down (a pour: 1000 steps/s for 60 s, then 100 steps/s): the time left
    /// follows the recent speed within one window, where the mean speed would be 5x off.
    #[test]
    fn time_left_comes_from_the_recent_speed() {
        let mut r = RecentRate::new(30.0);
        let mut step = 0;
        for k in 0..=120 {
            let t = k as f64;
            r.add(t, step);
            step += if k < 60 { 1000 } else { 100 };
        }
        let last = step + 100 * 1000;
        // the last 30 s ran at 100 steps/s
        assert!((r.rate().unwrap() - 100.0).abs() < 1e-9, "{:?}", r.rate());
        let left = r.left(last).unwrap();
        assert!((left - 1001.0).abs() < 1e-6, "{left}");
        // the mean speed (66,000 steps in 120 s) would say 182 s
        let mean_left = (last - 66_000) as f64 / (66_000.0 / 120.0);
        assert!(mean_left < left / 5.0, "{mean_left}");
    }
}
