//! A small progress bar on standard error: redrawn in place on a terminal, one line per
//! step otherwise (so that logs stay readable).

use std::io::IsTerminal;
use std::time::Instant;

use crate::input::print_stderr;

/// Progress over a known number of steps.
pub struct Progress {
    total: usize,
    done: usize,
    start: Instant,
    terminal: bool,
    label: String,
}

impl Progress {
    /// A bar for `total` steps, titled `label`.
    pub fn new(label: &str, total: usize) -> Progress {
        let p = Progress {
            total,
            done: 0,
            start: Instant::now(),
            terminal: std::io::stderr().is_terminal(),
            label: label.to_string(),
        };
        if p.terminal {
            p.draw("");
        }
        p
    }

    fn draw(&self, note: &str) {
        const WIDTH: usize = 30;
        let filled = (WIDTH * self.done).checked_div(self.total).unwrap_or(WIDTH);
        let elapsed = self.start.elapsed().as_secs_f64();
        let eta = if self.done > 0 && self.done < self.total {
            let left = elapsed / self.done as f64 * (self.total - self.done) as f64;
            format!(", about {} left", clock(left))
        } else {
            String::new()
        };
        let bar = format!(
            "{} [{}{}] {}/{} {}{eta} {note}",
            self.label,
            "#".repeat(filled),
            "-".repeat(WIDTH - filled),
            self.done,
            self.total,
            clock(elapsed),
        );
        if self.terminal {
            print_stderr(&format!("\r\x1b[2K{bar}"));
        } else {
            print_stderr(&format!("{}\n", bar.trim_end()));
        }
    }

    /// Marks one more step done; `note` describes it.
    pub fn step(&mut self, note: &str) {
        self.done += 1;
        self.draw(note);
    }

    /// Ends the bar (a newline on a terminal).
    pub fn finish(&self) {
        if self.terminal {
            print_stderr("\n");
        }
    }
}

/// Seconds as `12.3 s` or `2 min 05 s`.
pub fn clock(seconds: f64) -> String {
    if seconds < 60.0 {
        format!("{seconds:.1} s")
    } else {
        let s = seconds.round() as u64;
        format!("{} min {:02} s", s / 60, s % 60)
    }
}
