//! Time integration: the I02-style single-evaluation step and the [`Simulation`] driver.
//!
//! One step from t^n (one force evaluation):
//! 1. density (and h), gradients, at x^n;
//! 2. Δt = min(C_cfl h/v_sig (the scheme's Courant step), C_f √(h/|a^{n−1}|), Δt_max, t_end − t);
//! 3. forces a^n, (du/dt)^n for that Δt (energy equations written with v^{n+½});
//! 4. v^{n+½} = v^n + ½Δt a^n, v^{n+1} = v^n + Δt a^n, u^{n+1} = u^n + Δt (du/dt)^n,
//!    x^{n+1} = x^n + Δt v^{n+½}, then the boundaries (wrap, reflect).
//!
//! Schemes may ask for kick–drift–kick leapfrog instead ([`Integrator::Kdk`], the default of
//! standard SPH, whose energy equation is written with v^n): v^{n+½} = v^n + ½Δt a^n,
//! u^{n+½} = u^n + ½Δt (du/dt)^n, x^{n+1} = x^n + Δt v^{n+½}; the forces at x^{n+1} are evaluated
//! with the predicted v^{n+½} + ½Δt a^n and u^{n+½} + ½Δt (du/dt)^n; then
//! v^{n+1} = v^{n+½} + ½Δt a^{n+1}, u^{n+1} = u^{n+½} + ½Δt (du/dt)^{n+1}. It is second order in
//! time with one force evaluation per step, like the I02 step.
//!
//! With the I02 step the kinetic energy changes by exactly Δt Σ m a·v^{n+½}, so schemes whose pair terms are
//! antisymmetric and whose energy equation uses v^{n+½} (GSPH, CW03) conserve total energy to
//! round-off. A step that produces a non-finite value or a non-positive energy, or a Δt below
//! `dt_min`, returns an error naming the particle, step and time; the state before that step
//! is kept.

use nalgebra::SVector;
use rayon::prelude::*;

use crate::domain::Domain;
use crate::eos::IdealGas;
use crate::error::{Error, Quantity, Result};
use crate::neighbours::{Neighbours, Reach};
use crate::particles::{Particles, apply};
use crate::real::Real;
use crate::scheme::{Ctx, Derivatives, ForceScheme, Integrator};
use crate::timing::{Timings, timed};

/// Run parameters of the driver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// Force criterion coefficient C_f in Δt ≤ C_f √(h/|a|).
    pub force_factor: f64,
    /// Largest step allowed.
    pub dt_max: f64,
    /// A step below this is a time-step collapse (an error).
    pub dt_min: f64,
    /// Reorder particles by grid cell every this many steps (0: never).
    pub sort_every: u64,
    /// Relative skin s of the force lists (0: rebuilt at every step). With s > 0 they are
    /// searched to (1 + s) times the force reach and kept across steps until a particle has
    /// moved or h has grown too far ([`Neighbours::build_kept`]); every step sees the same
    /// pairs, each particle's in the order of the last build.
    pub skin: f64,
}

impl RunConfig {
    /// Checks the parameters: `force_factor` finite and positive, `0 ≤ dt_min < dt_max`
    /// (`dt_max` may be infinite), `skin` finite and non-negative, none NaN; a violation is an
    /// [`Error::InvalidParameter`] naming the field.
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    pub fn validate(&self) -> Result<()> {
        crate::error::positive("force_factor", self.force_factor)?;
        if !(self.skin >= 0.0 && self.skin.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "skin",
                value: self.skin,
                reason: "must be finite and non-negative",
            });
        }
        if !(self.dt_min >= 0.0 && self.dt_min.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "dt_min",
                value: self.dt_min,
                reason: "must be finite and non-negative",
            });
        }
        if !(self.dt_max > self.dt_min) {
            return Err(Error::InvalidParameter {
                name: "dt_max",
                value: self.dt_max,
                reason: "must exceed dt_min",
            });
        }
        Ok(())
    }
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            force_factor: 0.25,
            dt_max: f64::INFINITY,
            dt_min: 1e-12,
            sort_every: 50,
            skin: 0.0,
        }
    }
}

/// Summary of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    pub dt: f64,
    pub time: f64,
    pub step: u64,
}

/// Everything the next step of a [`Simulation`] reads, taken by [`Simulation::state`] and given
/// back to [`Simulation::resume`] (e.g. through a checkpoint file).
///
/// A step from t^n reads, besides the scheme, box, gas and run parameters:
/// - the particles: x, v, m, u, tag, and h as the start of the smoothing-length iteration (the
///   I02 step recomputes ρ, P, c at x^n; the KDK step's Courant criterion reads the c of its last
///   evaluation, at x^n);
/// - the derivatives a, du/dt of the last force evaluation: the force criterion
///   Δt ≤ C_f √(h/|a^{n−1}|) of the I02 step, the first kick of the KDK step;
/// - whether those derivatives belong to the current positions (`evaluated`: the KDK step then
///   kicks with them instead of evaluating afresh);
/// - the step count, which schedules the reordering by grid cell (every
///   [`RunConfig::sort_every`] steps), and the time, which the end-time clip reads;
/// - `cell_order`, the permutation that reordering applies: the cell order of the last force
///   lists, which the I02 step built at x^{n−1} (not recomputable from the state at t^n; the
///   KDK step built them at x^n).
///
/// Resuming a state at t^n therefore continues bit for bit as the simulation it was taken from
/// would have (with any thread count: every phase of the driver is deterministic across thread
/// counts).
#[derive(Clone, Debug, PartialEq)]
pub struct State<T: Real, const D: usize> {
    /// x, v, m, u, h, tag and ρ, P, c of the last density evaluation.
    pub particles: Particles<T, D>,
    /// dv/dt and du/dt of the last force evaluation (zero before the first).
    pub derivatives: Derivatives<T, D>,
    /// Simulation time.
    pub time: f64,
    /// Number of steps taken.
    pub step: u64,
    /// Whether `derivatives` were evaluated at the current positions and velocities of the
    /// KDK predictor (true after a KDK step, false after an I02 step).
    pub evaluated: bool,
    /// The reordering by grid cell that the next scheduled sort applies (`None` before the first
    /// force-list build): a permutation of `0..particles.len()`.
    pub cell_order: Option<Vec<u32>>,
}

/// A scene in motion: particles, box, equation of state and scheme, stepped to an end time.
///
/// The state is read through accessors ([`Simulation::particles`], [`Simulation::time`], …).
/// It can be changed only through [`Simulation::particles_mut`], which discards the cached force
/// evaluation (a KDK step then evaluates the forces afresh at the edited state) and makes the
/// next evaluation re-validate the particles as [`Simulation::new`] does and start from zero
/// accelerations (the force criterion of an I02 step uses a^{n−1}). A step after an edit is
/// therefore the step a new `Simulation` of the edited particles would take, bit for bit.
pub struct Simulation<T: Real, const D: usize, S: ForceScheme<T, D>> {
    scheme: S,
    domain: Domain<T, D>,
    eos: IdealGas<T>,
    particles: Particles<T, D>,
    /// dv/dt and du/dt of the last force evaluation.
    derivatives: Derivatives<T, D>,
    config: RunConfig,
    time: f64,
    step: u64,
    workspace: S::Workspace,
    nb_density: Neighbours<T, D>,
    nb_force: Neighbours<T, D>,
    saved: Option<Particles<T, D>>,
    /// Whether `derivatives` belong to the current positions (KDK reuses them).
    evaluated: bool,
    /// Whether `particles` have been checked since they were last handed out mutably.
    validated: bool,
    half_v: Vec<SVector<T, D>>,
    half_u: Vec<T>,
    timings: Timings,
    /// The cell order of a resumed state, used by the first sort until lists are built.
    resumed_order: Option<Vec<u32>>,
    /// Force-list searches so far ([`Simulation::force_list_builds`]).
    force_builds: u64,
}

impl<T: Real, const D: usize, S: ForceScheme<T, D>> Simulation<T, D, S> {
    /// Validates the scheme ([`ForceScheme::validate`]), the run parameters
    /// ([`RunConfig::validate`]) and the particles ([`Particles::validate`]: the error names the
    /// quantity and the particle), then checks the particles against the box (wrapping periodic
    /// axes, [`Domain::check`]) and sets up the buffers.
    pub fn new(
        scheme: S,
        domain: Domain<T, D>,
        eos: IdealGas<T>,
        mut particles: Particles<T, D>,
        config: RunConfig,
    ) -> Result<Self> {
        scheme.validate()?;
        config.validate()?;
        admit(&domain, &mut particles)?;
        let n = particles.len();
        Ok(Self {
            scheme,
            domain,
            eos,
            particles,
            derivatives: Derivatives::zeros(n),
            config,
            time: 0.0,
            step: 0,
            workspace: S::Workspace::default(),
            nb_density: Neighbours::new(),
            nb_force: Neighbours::new(),
            saved: None,
            evaluated: false,
            validated: true,
            half_v: Vec::new(),
            half_u: Vec::new(),
            timings: Timings::default(),
            resumed_order: None,
            force_builds: 0,
        })
    }

    /// A simulation continuing `state` (from [`Simulation::state`]) with `scheme`, `domain`,
    /// `eos` and `config`, which must be those of the simulation the state was taken from for
    /// the continuation to be that simulation's, bit for bit.
    ///
    /// Validates the scheme, the run parameters and the particles as [`Simulation::new`] does
    /// (a state outside the box is an [`Error::OutsideDomain`]), and the rest of the state:
    /// derivatives as long as the particles ([`Error::LengthMismatch`] of
    /// [`Quantity::Acceleration`] or [`Quantity::EnergyRate`]) and finite
    /// ([`Error::InvalidParticle`]), a finite non-negative `time` ([`Error::InvalidParameter`]
    /// `time`), and `cell_order` a permutation of the particle indices
    /// ([`Error::InvalidParameter`] `cell_order`). When `evaluated` is set, the force lists are
    /// rebuilt from the saved x and h (those the last KDK evaluation built them from) for the
    /// Courant criterion; the scheme's workspace is refilled by the next evaluation, so a KDK
    /// scheme's [`ForceScheme::time_step`] must read only the particles and the lists (the
    /// built-in schemes do).
    pub fn resume(
        scheme: S,
        domain: Domain<T, D>,
        eos: IdealGas<T>,
        state: State<T, D>,
        config: RunConfig,
    ) -> Result<Self> {
        let State {
            particles,
            derivatives,
            time,
            step,
            evaluated,
            cell_order,
        } = state;
        let mut sim = Self::new(scheme, domain, eos, particles, config)?;
        let n = sim.particles.len();
        let len = |quantity: Quantity, found: usize| {
            if found == n {
                Ok(())
            } else {
                Err(Error::LengthMismatch {
                    quantity,
                    expected: n,
                    found,
                })
            }
        };
        len(Quantity::Acceleration, derivatives.a.len())?;
        len(Quantity::EnergyRate, derivatives.du.len())?;
        for i in 0..n {
            let bad = |quantity: Quantity, value: f64| Error::InvalidParticle {
                index: i,
                quantity,
                value,
            };
            if !finite(&derivatives.a[i]) {
                return Err(bad(
                    Quantity::Acceleration,
                    derivatives.a[i].norm().to_f64(),
                ));
            }
            if !derivatives.du[i].to_f64().is_finite() {
                return Err(bad(Quantity::EnergyRate, derivatives.du[i].to_f64()));
            }
        }
        if !(time.is_finite() && time >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "time",
                value: time,
                reason: "must be finite and non-negative",
            });
        }
        if let Some(order) = &cell_order {
            let mut seen = vec![false; n];
            let ok = order.len() == n
                && order.iter().all(|&k| {
                    let k = k as usize;
                    k < n && !std::mem::replace(&mut seen[k], true)
                });
            if !ok {
                return Err(Error::InvalidParameter {
                    name: "cell_order",
                    value: order.len() as f64,
                    reason: "must be a permutation of the particle indices",
                });
            }
        }
        sim.derivatives = derivatives;
        sim.time = time;
        sim.step = step;
        sim.resumed_order = cell_order;
        if evaluated {
            sim.nb_force.build(
                &sim.domain,
                &sim.particles.x,
                &sim.particles.h,
                sim.scheme.force_reach(),
                Reach::Symmetric,
            )?;
            if sim.scheme.uses_reverse() {
                sim.nb_force.compute_reverse();
            }
            sim.force_builds += 1;
            sim.evaluated = true;
        }
        Ok(sim)
    }

    /// The state the next step reads ([`State`]), for [`Simulation::resume`]. Particles handed
    /// out by [`Simulation::particles_mut`] and not yet re-checked are taken as edited, with the
    /// zero derivatives the next step would start from.
    pub fn state(&self) -> State<T, D> {
        let n = self.particles.len();
        let cell_order = if self.nb_force.len() == n {
            let order = self.nb_force.cell_order();
            (order.len() == n).then_some(order)
        } else {
            self.resumed_order.clone()
        };
        State {
            particles: self.particles.clone(),
            derivatives: if self.validated {
                self.derivatives.clone()
            } else {
                Derivatives::zeros(n)
            },
            time: self.time,
            step: self.step,
            evaluated: self.evaluated,
            cell_order,
        }
    }

    /// The particles: the state x, v, m, u, h, tag and ρ, P, c of the last density evaluation.
    pub fn particles(&self) -> &Particles<T, D> {
        &self.particles
    }

    /// The particles for editing. Discards the cached force evaluation and makes the next
    /// [`advance`](Self::advance), [`evaluate`](Self::evaluate) or [`refresh`](Self::refresh)
    /// validate the particles and check them against the box (an [`crate::Error`] naming the
    /// quantity and the particle, the state left as edited) before using them, and reset the
    /// derivatives to zero.
    pub fn particles_mut(&mut self) -> &mut Particles<T, D> {
        self.evaluated = false;
        self.validated = false;
        &mut self.particles
    }

    /// dv/dt and du/dt of the last force evaluation (zero before the first).
    pub fn derivatives(&self) -> &Derivatives<T, D> {
        &self.derivatives
    }

    /// Simulation time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of steps taken.
    pub fn step(&self) -> u64 {
        self.step
    }

    /// The force scheme.
    pub fn scheme(&self) -> &S {
        &self.scheme
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        &self.domain
    }

    /// The equation of state.
    pub fn eos(&self) -> &IdealGas<T> {
        &self.eos
    }

    /// The run parameters.
    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// The particles, consuming the simulation.
    pub fn into_particles(self) -> Particles<T, D> {
        self.particles
    }

    /// Validates particles handed out by [`Simulation::particles_mut`] since the last check.
    fn revalidate(&mut self) -> Result<()> {
        if !self.validated {
            admit(&self.domain, &mut self.particles)?;
            // The accelerations belong to the state before the edit: the force criterion of the
            // next step starts afresh, as in a new simulation.
            self.derivatives = Derivatives::zeros(self.particles.len());
            self.validated = true;
        }
        Ok(())
    }

    /// The scheme's workspace (gradients etc.) as of the last evaluation.
    pub fn workspace(&self) -> &S::Workspace {
        &self.workspace
    }

    /// Time spent in each phase since the simulation was made or [`Simulation::reset_timings`].
    pub fn timings(&self) -> Timings {
        self.timings
    }

    /// Zeroes the phase timings (e.g. after warm-up steps).
    pub fn reset_timings(&mut self) {
        self.timings = Timings::default();
    }

    /// Mean neighbour counts of the last (density, force) loops.
    pub fn neighbour_counts(&self) -> (f64, f64) {
        (self.nb_density.mean_count(), self.nb_force.mean_count())
    }

    /// Searches of the force lists since the simulation was created: one per evaluation, or
    /// fewer with a skin ([`RunConfig::skin`]).
    pub fn force_list_builds(&self) -> u64 {
        self.force_builds
    }

    /// Density, gradients and force lists at the current positions (no forces).
    fn prepare(&mut self) -> Result<()> {
        // The force lists built below give the cell order from now on.
        self.resumed_order = None;
        let ctx = Ctx {
            domain: &self.domain,
            eos: &self.eos,
            dt: T::zero(),
        };
        let tm = &mut self.timings;
        timed(&mut tm.density, || {
            self.scheme.density(
                &ctx,
                &mut self.particles,
                &mut self.nb_density,
                &mut self.workspace,
            )
        })?;
        if self.scheme.needs_gradients() {
            timed(&mut tm.gradients, || {
                self.scheme
                    .gradients(&ctx, &self.particles, &self.nb_density, &mut self.workspace)
            })?;
        }
        let skin = self.config.skin;
        timed(&mut tm.force_build, || -> Result<()> {
            let (x, h) = (&self.particles.x, &self.particles.h);
            let (reach, reverse) = (self.scheme.force_reach(), self.scheme.uses_reverse());
            if skin > 0.0 {
                let rebuilt =
                    self.nb_force
                        .build_kept(&self.domain, x, h, reach, T::c(skin), reverse)?;
                self.force_builds += u64::from(rebuilt);
                return Ok(());
            }
            self.nb_force
                .build(&self.domain, x, h, reach, Reach::Symmetric)?;
            self.force_builds += 1;
            if reverse {
                self.nb_force.compute_reverse();
            }
            Ok(())
        })
    }

    fn forces(&mut self, dt: T) -> Result<()> {
        let ctx = Ctx {
            domain: &self.domain,
            eos: &self.eos,
            dt,
        };
        timed(&mut self.timings.forces, || {
            self.scheme.forces(
                &ctx,
                &self.particles,
                &self.nb_force,
                &mut self.workspace,
                &mut self.derivatives,
            )
        })
    }

    /// One force evaluation at the current state with Δt = 0 (e.g. the acceleration profile of
    /// Fig. 1); leaves positions and velocities unchanged.
    pub fn evaluate(&mut self) -> Result<()> {
        self.revalidate()?;
        self.prepare()?;
        self.forces(T::zero())?;
        self.evaluated = true;
        Ok(())
    }

    /// Recomputes ρ, P, c (and h) at the current positions, e.g. for output after a run.
    pub fn refresh(&mut self) -> Result<()> {
        self.revalidate()?;
        self.evaluated = false;
        self.prepare()
    }

    /// The time step the next step would take (without the end-time clip).
    fn next_dt(&self) -> (T, usize) {
        let ctx = Ctx {
            domain: &self.domain,
            eos: &self.eos,
            dt: T::zero(),
        };
        let (mut dt, mut limiter) =
            self.scheme
                .time_step(&ctx, &self.particles, &self.nb_force, &self.workspace);
        let (cf, h) = (T::c(self.config.force_factor), &self.particles.h);
        // The force criterion's smallest step and the lowest index that attains it.
        let (d, i) = self
            .derivatives
            .a
            .par_iter()
            .enumerate()
            .map(|(i, a)| {
                let (an, none) = (a.norm(), T::c(f64::INFINITY));
                let d = if an > T::zero() {
                    cf * (h[i] / an).sqrt()
                } else {
                    none
                };
                // A NaN step never limits, as in a loop of `if d < dt`.
                if d < none { (d, i) } else { (none, usize::MAX) }
            })
            .reduce(
                || (T::c(f64::INFINITY), usize::MAX),
                |a, b| {
                    if b.0 < a.0 || (b.0 == a.0 && b.1 < a.1) {
                        b
                    } else {
                        a
                    }
                },
            );
        if d < dt {
            (dt, limiter) = (d, i);
        }
        (dt.min(T::c(self.config.dt_max)), limiter)
    }

    /// Advances one step, at most to `t_end`. On error the state before the step is restored.
    pub fn advance(&mut self, t_end: f64) -> Result<StepInfo> {
        self.revalidate()?;
        let (step, time) = (self.step, self.time);
        let started = std::time::Instant::now();
        let phases_before = self.timings.total();
        if self.config.sort_every > 0 && step > 0 && step % self.config.sort_every == 0 {
            self.sort_by_cell();
        }
        let saved = self.saved.get_or_insert_with(|| self.particles.clone());
        saved.copy_from(&self.particles);
        let result = match self.scheme.integrator() {
            Integrator::I02 => self.try_step(t_end),
            Integrator::Kdk => self.try_step_kdk(t_end),
        };
        let phases = self.timings.total() - phases_before;
        self.timings.update += (started.elapsed().as_secs_f64() - phases).max(0.0);
        match result {
            Ok(dt) => {
                self.step += 1;
                self.time += dt;
                Ok(StepInfo {
                    dt,
                    time: self.time,
                    step: self.step,
                })
            }
            Err(e) => {
                if let Some(s) = &self.saved {
                    self.particles.copy_from(s);
                }
                self.evaluated = false;
                Err(e.at(step, time))
            }
        }
    }

    /// The step to take now: the stable step, clipped to the end time (without leaving a sliver).
    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    fn choose_dt(&mut self, t_end: f64) -> Result<f64> {
        let start = std::time::Instant::now();
        let (dt, limiter) = self.next_dt();
        self.timings.time_step += start.elapsed().as_secs_f64();
        let mut dtf = dt.to_f64();
        if !(dtf >= self.config.dt_min) {
            return Err(Error::TimeStepCollapse {
                index: limiter,
                dt: dtf,
                dt_min: self.config.dt_min,
                when: None,
            });
        }
        let remaining = t_end - self.time;
        if remaining < dtf {
            dtf = remaining.max(0.0);
        } else if remaining < 1.5 * dtf {
            // Avoid a sliver of a last step.
            dtf = 0.5 * remaining;
        }
        Ok(dtf)
    }

    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    fn try_step(&mut self, t_end: f64) -> Result<f64> {
        self.evaluated = false;
        self.prepare()?;
        let dtf = self.choose_dt(t_end)?;
        let dt = T::c(dtf);
        self.forces(dt)?;
        let half = T::c(0.5);
        let domain = self.domain;
        let Particles { x, v, u, .. } = &mut self.particles;
        let Derivatives { a, du } = &self.derivatives;
        x.par_iter_mut()
            .zip(v.par_iter_mut())
            .zip(u.par_iter_mut())
            .enumerate()
            .try_for_each(|(i, ((xi, vi), ui))| -> Result<()> {
                let vh = *vi + a[i] * (half * dt);
                let mut vn = *vi + a[i] * dt;
                let un = *ui + du[i] * dt;
                let mut xn = *xi + vh * dt;
                let bad = |q: Quantity, value: T| Error::Unphysical {
                    index: i,
                    quantity: q,
                    value: value.to_f64(),
                    when: None,
                };
                if !finite(&a[i]) {
                    return Err(bad(Quantity::Acceleration, a[i].norm()));
                }
                if !du[i].to_f64().is_finite() {
                    return Err(bad(Quantity::EnergyRate, du[i]));
                }
                if !(un > T::zero()) {
                    // u ≤ 0 means P ≤ 0 for the ideal gas.
                    return Err(bad(Quantity::InternalEnergy, un));
                }
                domain.enforce(&mut xn, &mut vn);
                *xi = xn;
                *vi = vn;
                *ui = un;
                Ok(())
            })?;
        Ok(dtf)
    }

    #[allow(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "`!(a > b)` is true for NaN, which must fail the check"
    )]
    fn try_step_kdk(&mut self, t_end: f64) -> Result<f64> {
        if !self.evaluated {
            self.prepare()?;
            self.forces(T::zero())?;
            self.evaluated = true;
        }
        let dtf = self.choose_dt(t_end)?;
        let dt = T::c(dtf);
        let half = T::c(0.5) * dt;
        let domain = self.domain;
        let n = self.particles.len();
        self.half_v.resize(n, SVector::zeros());
        self.half_u.resize(n, T::zero());
        {
            let Particles { x, v, u, .. } = &mut self.particles;
            let Derivatives { a, du } = &self.derivatives;
            x.par_iter_mut()
                .zip(v.par_iter_mut())
                .zip(u.par_iter_mut())
                .zip(self.half_v.par_iter_mut())
                .zip(self.half_u.par_iter_mut())
                .enumerate()
                .try_for_each(|(i, ((((xi, vi), ui), hv), hu))| -> Result<()> {
                    let mut vh = *vi + a[i] * half;
                    let uh = *ui + du[i] * half;
                    let mut vp = vh + a[i] * half;
                    let up = uh + du[i] * half;
                    if !(uh > T::zero()) || !(up > T::zero()) {
                        return Err(Error::Unphysical {
                            index: i,
                            quantity: Quantity::InternalEnergy,
                            value: uh.min(up).to_f64(),
                            when: None,
                        });
                    }
                    let mut xn = *xi + vh * dt;
                    let mut xp = xn;
                    domain.enforce(&mut xn, &mut vh);
                    domain.enforce(&mut xp, &mut vp);
                    *xi = xn;
                    *hv = vh;
                    *hu = uh;
                    *vi = vp;
                    *ui = up;
                    Ok(())
                })?;
        }
        self.evaluated = false;
        self.prepare()?;
        self.forces(dt)?;
        let Particles { v, u, .. } = &mut self.particles;
        let Derivatives { a, du } = &self.derivatives;
        v.par_iter_mut()
            .zip(u.par_iter_mut())
            .enumerate()
            .try_for_each(|(i, (vi, ui))| -> Result<()> {
                let bad = |q: Quantity, value: f64| Error::Unphysical {
                    index: i,
                    quantity: q,
                    value,
                    when: None,
                };
                if !finite(&a[i]) {
                    return Err(bad(Quantity::Acceleration, a[i].norm().to_f64()));
                }
                let un = self.half_u[i] + du[i] * half;
                if !(un > T::zero()) {
                    return Err(bad(Quantity::InternalEnergy, un.to_f64()));
                }
                *vi = self.half_v[i] + a[i] * half;
                *ui = un;
                Ok(())
            })?;
        self.evaluated = true;
        Ok(dtf)
    }

    /// Runs to `t_end`, calling `on_step` after every step (and once before the first); a
    /// callback returning `false` stops the run early. Densities are refreshed at the end so
    /// that ρ, P, h describe the final positions.
    pub fn run_until<F>(&mut self, t_end: f64, mut on_step: F) -> Result<u64>
    where
        F: FnMut(&Self) -> bool,
    {
        let start = self.step;
        if !on_step(self) {
            return Ok(0);
        }
        while self.time < t_end * (1.0 - 1e-12) {
            self.advance(t_end)?;
            if !on_step(self) {
                break;
            }
        }
        self.refresh().map_err(|e| e.at(self.step, self.time))?;
        Ok(self.step - start)
    }

    /// Reorders particles by grid cell of the last force-list build (cache locality).
    pub fn sort_by_cell(&mut self) {
        let order = if self.nb_force.len() == self.particles.len() {
            self.nb_force.cell_order()
        } else if let Some(order) = self.resumed_order.take() {
            order
        } else {
            return;
        };
        if order.len() != self.particles.len() {
            return;
        }
        self.particles.permute(&order);
        apply(&mut self.derivatives.a, &order);
        apply(&mut self.derivatives.du, &order);
        // The lists refer to the old order: a KDK step re-evaluates before using them.
        self.evaluated = false;
    }
}

/// Validates `particles` and checks them against `domain`, then wraps periodic axes (and
/// reflects at mirror walls) with [`Domain::enforce`]; on error `particles` are unchanged.
fn admit<T: Real, const D: usize>(
    domain: &Domain<T, D>,
    particles: &mut Particles<T, D>,
) -> Result<()> {
    particles.validate()?;
    domain.check(particles)?;
    for i in 0..particles.len() {
        let (mut x, mut v) = (particles.x[i], particles.v[i]);
        domain.enforce(&mut x, &mut v);
        particles.x[i] = x;
        particles.v[i] = v;
    }
    Ok(())
}

fn finite<T: Real, const D: usize>(v: &SVector<T, D>) -> bool {
    v.iter().all(|c| c.to_f64().is_finite())
}

/// A [`Simulation`] with its scheme type erased: what a driver reads and does between steps.
///
/// [`SchemeSpec::simulation`](crate::select::SchemeSpec::simulation) builds one from a spec
/// named at run time. Each call goes through a vtable once per step or query; the loops inside a
/// step are those of the concrete [`Simulation`], statically dispatched. A caller that runs many
/// specs through this trait compiles the library's schemes once per (T, D), where a
/// [`SchemeVisitor`](crate::select::SchemeVisitor) compiles them once per visitor.
pub trait DynSimulation<T: Real, const D: usize>: Send {
    /// [`Simulation::advance`].
    fn advance(&mut self, t_end: f64) -> Result<StepInfo>;
    /// [`Simulation::run_until`], with the callback given the simulation as a trait object.
    fn run_until(
        &mut self,
        t_end: f64,
        on_step: &mut dyn FnMut(&dyn DynSimulation<T, D>) -> bool,
    ) -> Result<u64>;
    /// [`Simulation::evaluate`].
    fn evaluate(&mut self) -> Result<()>;
    /// [`Simulation::refresh`].
    fn refresh(&mut self) -> Result<()>;
    /// [`Simulation::particles`].
    fn particles(&self) -> &Particles<T, D>;
    /// [`Simulation::particles_mut`].
    fn particles_mut(&mut self) -> &mut Particles<T, D>;
    /// [`Simulation::state`], for [`crate::select::SchemeSpec::resume`] or
    /// [`Simulation::resume`].
    fn state(&self) -> State<T, D>;
    /// [`Simulation::derivatives`].
    fn derivatives(&self) -> &Derivatives<T, D>;
    /// [`Simulation::time`].
    fn time(&self) -> f64;
    /// [`Simulation::step`].
    fn step(&self) -> u64;
    /// [`Simulation::domain`].
    fn domain(&self) -> &Domain<T, D>;
    /// [`Simulation::eos`].
    fn eos(&self) -> &IdealGas<T>;
    /// [`Simulation::config`].
    fn config(&self) -> &RunConfig;
    /// [`Simulation::timings`].
    fn timings(&self) -> Timings;
    /// [`Simulation::reset_timings`].
    fn reset_timings(&mut self);
    /// [`Simulation::neighbour_counts`].
    fn neighbour_counts(&self) -> (f64, f64);
    /// [`Simulation::force_list_builds`].
    fn force_list_builds(&self) -> u64;
    /// [`ForceScheme::name`] of the scheme.
    fn scheme_name(&self) -> String;
    /// [`ForceScheme::eta`] of the scheme.
    fn eta(&self) -> f64;
}

impl<T: Real, const D: usize, S: ForceScheme<T, D>> DynSimulation<T, D> for Simulation<T, D, S> {
    fn advance(&mut self, t_end: f64) -> Result<StepInfo> {
        Simulation::advance(self, t_end)
    }
    fn run_until(
        &mut self,
        t_end: f64,
        on_step: &mut dyn FnMut(&dyn DynSimulation<T, D>) -> bool,
    ) -> Result<u64> {
        Simulation::run_until(self, t_end, |s| on_step(s))
    }
    fn evaluate(&mut self) -> Result<()> {
        Simulation::evaluate(self)
    }
    fn refresh(&mut self) -> Result<()> {
        Simulation::refresh(self)
    }
    fn particles(&self) -> &Particles<T, D> {
        Simulation::particles(self)
    }
    fn particles_mut(&mut self) -> &mut Particles<T, D> {
        Simulation::particles_mut(self)
    }
    fn state(&self) -> State<T, D> {
        Simulation::state(self)
    }
    fn derivatives(&self) -> &Derivatives<T, D> {
        Simulation::derivatives(self)
    }
    fn time(&self) -> f64 {
        Simulation::time(self)
    }
    fn step(&self) -> u64 {
        Simulation::step(self)
    }
    fn domain(&self) -> &Domain<T, D> {
        Simulation::domain(self)
    }
    fn eos(&self) -> &IdealGas<T> {
        Simulation::eos(self)
    }
    fn config(&self) -> &RunConfig {
        Simulation::config(self)
    }
    fn timings(&self) -> Timings {
        Simulation::timings(self)
    }
    fn reset_timings(&mut self) {
        Simulation::reset_timings(self)
    }
    fn neighbour_counts(&self) -> (f64, f64) {
        Simulation::neighbour_counts(self)
    }
    fn force_list_builds(&self) -> u64 {
        Simulation::force_list_builds(self)
    }
    fn scheme_name(&self) -> String {
        self.scheme.name()
    }
    fn eta(&self) -> f64 {
        self.scheme.eta()
    }
}
