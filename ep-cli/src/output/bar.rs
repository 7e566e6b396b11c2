//! The `ep` program's progress bars on stderr (indicatif, feature `cli`): the time bar of a long
//! run ([`time_bar`], the [`ProgressDisplay`] `ep simulate` hands its runs when stderr is a
//! terminal and `--quiet` is off) and the particle counter of a beam ([`ParticleBar`]).

use std::sync::OnceLock;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::progress::{CountProgress, ProgressDisplay, ProgressView};

/// Resolution of the time bar.
const TICKS: u64 = 1000;

/// The time bar: `t = 12.3 / 50 [=====>    ] 25% eta 3s`.
struct TimeBar(ProgressBar);

impl ProgressView for TimeBar {
    fn show(&mut self, t: f64, t_end: f64, fraction: f64) {
        self.0.set_message(format!("{t:.1} / {t_end}"));
        self.0.set_position((fraction * TICKS as f64) as u64);
    }

    fn finish(&mut self) {
        self.0.finish_and_clear();
    }
}

fn new_time_bar() -> Box<dyn ProgressView> {
    let bar = ProgressBar::with_draw_target(Some(TICKS), ProgressDrawTarget::stderr());
    if let Ok(style) =
        ProgressStyle::with_template("{spinner} t = {msg} [{bar:30}] {percent:>3}% eta {eta}")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    Box::new(TimeBar(bar))
}

/// The terminal's time bar for a run.
pub fn time_bar() -> ProgressDisplay {
    ProgressDisplay(new_time_bar)
}

/// The particles of a beam counted on stderr: `particles 12/100 [===>  ] 12% eta 3s`.
#[derive(Default)]
pub struct ParticleBar(OnceLock<ProgressBar>);

impl CountProgress for ParticleBar {
    fn start(&self, total: u64) {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        if let Ok(style) =
            ProgressStyle::with_template("particles {pos}/{len} [{bar:30}] {percent:>3}% eta {eta}")
        {
            bar.set_style(style.progress_chars("=> "));
        }
        let _ = self.0.set(bar);
    }

    fn advance(&self) {
        if let Some(bar) = self.0.get() {
            bar.inc(1);
        }
    }

    fn finish(&self) {
        if let Some(bar) = self.0.get() {
            bar.finish_and_clear();
        }
    }
}
