//! CPU time: this process's (every thread, user + system), from the `cpu-time` crate,
//! and the whole machine's busy share, from `/proc/stat` (Linux).
//!
//! On a CPU adapter (lavapipe) the kernels run on this process's threads, so its CPU
//! time is the work a frame took, whatever else the machine was doing; the machine's
//! busy time minus this process's says how much other processes disturbed a timing.

use std::time::{Duration, Instant};

use cpu_time::ProcessTime;

/// CPU time this process (every thread) has used so far; `None` where the platform
/// does not say.
pub fn process() -> Option<Duration> {
    ProcessTime::try_now().ok().map(|t| t.as_duration())
}

/// The CPU time the machine spent busy and in all, in clock ticks since boot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MachineTicks {
    /// Ticks of every CPU not idle (user … steal; not idle, not iowait).
    pub busy: u64,
    /// Ticks of every CPU in all.
    pub total: u64,
    /// CPUs (the `cpuN` lines).
    pub cpus: usize,
}

/// The machine's CPU ticks from `/proc/stat` (Linux only).
pub fn machine() -> Option<MachineTicks> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    machine_from(&stat)
}

/// Parse `/proc/stat`: the `cpu` line's user, nice, system, idle, iowait, irq,
/// softirq, steal (guest time is already counted in user), and the `cpuN` lines.
fn machine_from(stat: &str) -> Option<MachineTicks> {
    let fields: Vec<u64> = stat
        .lines()
        .next()?
        .split_whitespace()
        .skip(1)
        .take(8)
        .filter_map(|f| f.parse().ok())
        .collect();
    let total: u64 = fields.iter().sum();
    // idle and iowait are not busy.
    let idle = fields.get(3).copied().unwrap_or(0) + fields.get(4).copied().unwrap_or(0);
    let cpus = stat
        .lines()
        .filter(|l| l.starts_with("cpu") && l[3..].starts_with(|c: char| c.is_ascii_digit()))
        .count();
    Some(MachineTicks {
        busy: total - idle,
        total,
        cpus,
    })
}

/// A reading of the machine's ticks, this process's CPU time and the wall clock
/// together.
#[derive(Clone, Copy, Debug)]
pub struct Snapshot {
    machine: MachineTicks,
    process: Duration,
    wall: Instant,
}

impl Snapshot {
    /// Read all three now; `None` where the machine's or the process's is unknown.
    pub fn now() -> Option<Snapshot> {
        Some(Snapshot {
            machine: machine()?,
            process: process()?,
            wall: Instant::now(),
        })
    }

    /// Share of the machine's CPU time that other processes used between `self` and
    /// `later` (one core of two busy elsewhere is 0.5): the busy share of the ticks
    /// less this process's CPU time over wall time × CPUs, which needs no tick rate.
    /// `None` over an interval without ticks.
    pub fn others_share(&self, later: &Snapshot) -> Option<f64> {
        let wall = later.wall.duration_since(self.wall).as_secs_f64();
        let own = later.process.saturating_sub(self.process).as_secs_f64();
        others_share(&self.machine, &later.machine, own, wall)
    }
}

/// [`Snapshot::others_share`] from its parts: the ticks at both ends, this process's
/// CPU seconds and the wall seconds in between.
fn others_share(a: &MachineTicks, b: &MachineTicks, own_s: f64, wall_s: f64) -> Option<f64> {
    let total = b.total.checked_sub(a.total).filter(|&t| t > 0)?;
    let busy = b.busy.saturating_sub(a.busy) as f64 / total as f64;
    let own = if wall_s > 0.0 && b.cpus > 0 {
        own_s / (wall_s * b.cpus as f64)
    } else {
        0.0
    };
    Some((busy - own).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proc_stat_line() {
        let m = machine_from("cpu  10 2 30 400 5 6 7 8 9 10\ncpu0 1 2 3\ncpu1 4 5 6\nintr 1\n")
            .unwrap();
        assert_eq!(m.total, 10 + 2 + 30 + 400 + 5 + 6 + 7 + 8);
        assert_eq!(m.busy, m.total - 405);
        assert_eq!(m.cpus, 2);
    }

    #[test]
    fn others_share_takes_this_process_out() {
        let a = MachineTicks {
            busy: 0,
            total: 0,
            cpus: 2,
        };
        // Half the ticks busy; this process used 0.5 s of 2 CPUs over 1 s: a quarter.
        let b = MachineTicks {
            busy: 100,
            total: 200,
            cpus: 2,
        };
        assert_eq!(others_share(&a, &b, 0.5, 1.0), Some(0.25));
        assert_eq!(others_share(&a, &a, 0.0, 1.0), None);
    }

    #[test]
    fn process_time_advances() {
        let a = process().expect("process CPU time");
        let mut x = 0u64;
        for i in 0..2_000_000u64 {
            x = std::hint::black_box(x.wrapping_mul(31).wrapping_add(i));
        }
        assert!(process().unwrap() >= a, "{x}");
    }
}
