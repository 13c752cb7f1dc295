//! Cost of timed steps: one untimed warm-up step (h iteration from the scene's guess, buffer
//! allocation), then K steps timed with the wall clock, split by phase ([`gsph::Timings`]), and
//! their CPU time where the platform reports it.
#![allow(dead_code)]

use std::time::Instant;

use gsph::timing::task_times;
use gsph::{DynSimulation, Real};

/// What K timed steps cost.
pub struct Cost {
    pub name: String,
    pub n: usize,
    pub steps: u64,
    pub wall: f64,
    pub warmup: f64,
    pub t_end: f64,
    pub neighbours: (f64, f64),
    /// Force-list searches during the timed steps.
    pub force_builds: u64,
    pub threads: usize,
    /// Wall-clock seconds per phase of the timed steps.
    pub timings: gsph::Timings,
    /// CPU time and run-queue wait of the timed steps (all threads), if known.
    pub cpu: Option<(f64, f64)>,
}

/// Runs one warm-up step and then `steps` timed steps of `sim`.
pub fn timed_steps<T: Real, const D: usize>(
    sim: &mut dyn DynSimulation<T, D>,
    steps: u64,
) -> Result<Cost, String> {
    let n = sim.particles().len();
    let t0 = Instant::now();
    sim.advance(f64::INFINITY).map_err(|e| e.to_string())?;
    let warmup = t0.elapsed().as_secs_f64();
    sim.reset_timings();
    let builds = sim.force_list_builds();
    let before = task_times();
    let start = Instant::now();
    for _ in 0..steps {
        sim.advance(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = match (before, task_times()) {
        (Some(a), Some(b)) => Some((b.0 - a.0, b.1 - a.1)),
        _ => None,
    };
    Ok(Cost {
        name: sim.scheme_name(),
        n,
        steps,
        wall,
        warmup,
        t_end: sim.time(),
        neighbours: sim.neighbour_counts(),
        force_builds: sim.force_list_builds() - builds,
        threads: rayon::current_num_threads(),
        timings: sim.timings(),
        cpu,
    })
}

impl Cost {
    fn particle_steps(&self) -> f64 {
        self.n as f64 * self.steps as f64
    }

    fn phases(&self) -> [(&'static str, f64); 6] {
        let per_ps = 1e6 / self.particle_steps();
        self.timings.phases().map(|(k, v)| (k, v * per_ps))
    }

    /// The JSON fields of the cost (without braces), after the caller's own fields.
    pub fn json_fields(&self) -> String {
        let pps = self.particle_steps() / self.wall;
        let cpu = match self.cpu {
            Some((cpu, wait)) => format!(
                ",\"cpu_s\":{cpu:.6},\"runqueue_wait_s\":{wait:.6},\"cpu_us_per_particle_step\":{:.4}",
                1e6 * cpu / self.particle_steps()
            ),
            None => String::new(),
        };
        let phases = self
            .phases()
            .iter()
            .map(|(k, v)| format!("\"{k}\":{v:.4}"))
            .collect::<Vec<_>>()
            .join(",");
        format!(
            "\"name\":\"{}\",\"threads\":{},\"n\":{},\"steps\":{},\"t_end\":{:e},\"warmup_s\":{:.6},\"wall_s\":{:.6},\"particle_steps_per_s\":{pps:.1},\"us_per_particle_step\":{:.4},\"neighbours_density\":{:.2},\"neighbours_force\":{:.2},\"force_list_builds\":{}{cpu},\"us_per_particle_step_by_phase\":{{{phases}}}",
            self.name,
            self.threads,
            self.n,
            self.steps,
            self.t_end,
            self.warmup,
            self.wall,
            1e6 / pps,
            self.neighbours.0,
            self.neighbours.1,
            self.force_builds
        )
    }

    /// Prints one JSON object, `{head,` the cost's fields `}`, or the title and the cost as
    /// text.
    pub fn emit(&self, json: bool, head: &str, title: &str) {
        if json {
            println!("{{{head},{}}}", self.json_fields());
        } else {
            println!("{title}");
            self.print();
        }
    }

    /// The cost as text, after a first line that names the scheme and the scene.
    fn print(&self) {
        let pps = self.particle_steps() / self.wall;
        println!(
            "{} steps (after 1 warm-up step of {:.3} s) in {:.3} s to t = {:.4e}: {pps:.3e} particle-steps/s, {:.3} µs per particle-step",
            self.steps,
            self.warmup,
            self.wall,
            self.t_end,
            1e6 / pps
        );
        if let Some((cpu, wait)) = self.cpu {
            println!(
                "CPU time {cpu:.3} s ({:.3} µs per particle-step), run-queue wait {wait:.3} s",
                1e6 * cpu / self.particle_steps()
            );
        }
        let text: Vec<String> = self
            .phases()
            .iter()
            .map(|(k, v)| format!("{k} {v:.3}"))
            .collect();
        println!(
            "µs per particle-step by phase (wall clock): {}",
            text.join(", ")
        );
        println!(
            "mean neighbours: density (gather list, with the {} search margin) {:.1}, force {:.1}; force-list searches in the timed steps: {}",
            gsph::density::MARGIN,
            self.neighbours.0,
            self.neighbours.1,
            self.force_builds
        );
    }
}
