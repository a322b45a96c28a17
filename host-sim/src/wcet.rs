//! `ringtire wcet`: worst-case step time of the reduced model on 2 cores, as a HIL rig runs it.
//!
//! One thread per core (pinned with `core_affinity`), each stepping its share of the tires
//! every period. Each period's work starts on an absolute deadline (busy wait on the monotonic
//! clock); every step of every tire is timed with `Instant` (nanosecond resolution) into an HDR
//! histogram per core, with the start jitter and the overruns (a period's work that did not end
//! by the next deadline). Where the process may, the threads run SCHED_FIFO and the memory is
//! locked (`mlockall`); otherwise that is reported and the run goes on. `--load` adds a
//! memory-streaming load thread on each core; `--cold` evicts the caches between periods.

use crate::error::{Error, Result};
use crate::plot::{self, Chart, Series, Style};
use crate::reduced_host::params_from_tire;
use crate::tire_file::TireFile;
use hdrhistogram::Histogram;
use ringtire::reduced::{
    Coefficients, DEFAULT_M, DEFAULT_N, Input, RoadProfile, SampledRoad, Spin, State, step,
};
use serde_json::{Value, json};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// One tire of the rig: coefficients, state and its position along the road.
pub struct Tire<const N: usize = DEFAULT_N, const M: usize = DEFAULT_M> {
    coefficients: Arc<Coefficients<f64, N, M>>,
    state: State<f64, N, M>,
    x: f64,
    first: bool,
}

/// A road with the 10 mm semicircular cleat every `period` metres.
pub struct PeriodicCleat {
    cleat: SampledRoad<'static, f64>,
    period: f64,
    span: (f64, f64),
}

impl PeriodicCleat {
    /// A cleat of radius 10 mm every `period` (m), from a leaked height table (built once).
    ///
    /// # Errors
    /// A non-positive period.
    pub fn new(period: f64) -> Result<Self> {
        if !(period.is_finite() && period > 0.05) {
            return Err(Error::Model(format!(
                "cleat period {period} m must be > 0.05 m"
            )));
        }
        let heights: Vec<f64> = (0..=80)
            .map(|i| {
                let x = f64::from(i) * 0.000_25 - 0.01;
                (0.0001 - x * x).max(0.0).sqrt()
            })
            .collect();
        let heights: &'static [f64] = Box::leak(heights.into_boxed_slice());
        let cleat = SampledRoad::new(1.0 - 0.01, 0.000_25, heights)
            .ok_or_else(|| Error::Model("cleat profile is not a valid sampled road".into()))?;
        Ok(Self {
            cleat,
            period,
            span: (0.99, 1.01),
        })
    }

    fn local(&self, x: f64) -> f64 {
        x - self.period * (x / self.period).floor()
    }
}

impl RoadProfile<f64> for PeriodicCleat {
    fn height(&self, x: f64) -> f64 {
        self.cleat.height(self.local(x))
    }
    fn flat_over(&self, x0: f64, x1: f64) -> bool {
        let (a, b) = (self.local(x0), self.local(x0) + (x1 - x0));
        b < self.span.0 || a > self.span.1
    }
    fn max_height(&self) -> f64 {
        0.01
    }
    fn stands_still(&self) -> bool {
        true
    }
}

/// Results of one core. An overrun skips the deadlines that passed meanwhile, so the start
/// jitter is measured against the deadline each period actually ran on.
#[derive(Clone, Debug)]
pub struct CoreResult {
    /// Core index.
    pub core: usize,
    /// Tires on this core.
    pub tires: usize,
    /// Step times, ns.
    pub steps: Histogram<u64>,
    /// Start jitter, ns.
    pub jitter: Histogram<u64>,
    /// Periods whose work did not end by the next deadline.
    pub overruns: u64,
    /// Periods run.
    pub periods: u64,
    /// Whether the thread was pinned to its core.
    pub pinned: bool,
    /// Whether SCHED_FIFO was granted.
    pub fifo: bool,
}

const SPEED: f64 = 30.0 / 3.6;

/// Builds `n` tires of the default size on the tire file's coefficients at `rate_hz`.
///
/// # Errors
/// Setup errors of the tire file or the coefficients.
pub fn tires(tire: &TireFile, rate_hz: f64, n: usize) -> Result<Vec<Tire>> {
    tires_sized::<DEFAULT_N, DEFAULT_M>(tire, rate_hz, n)
}

/// As [`tires`], of size `(N, M)`.
///
/// # Errors
/// Setup errors of the tire file or the coefficients.
pub fn tires_sized<const N: usize, const M: usize>(
    tire: &TireFile,
    rate_hz: f64,
    n: usize,
) -> Result<Vec<Tire<N, M>>> {
    let p = params_from_tire(tire)?;
    let c = Arc::new(
        Coefficients::<f64, N, M>::new(&p, rate_hz).map_err(|e| Error::option("--rate-hz", e))?,
    );
    Ok((0..n)
        .map(|i| Tire {
            coefficients: Arc::clone(&c),
            state: State::rest(),
            x: 0.7 * i as f64,
            first: true,
        })
        .collect())
}

/// The timed loop of one core: `periods` periods of `period` from `start`, every step of every
/// tire timed. Allocates nothing (the histograms are sized beforehand and do not grow).
/// `evict`, when given, is written through after each period (cold caches); deadlines then
/// restart after the eviction and overruns are not counted.
pub fn timed_loop<const N: usize, const M: usize>(
    tires: &mut [Tire<N, M>],
    road: &PeriodicCleat,
    period: Duration,
    periods: u64,
    steps: &mut Histogram<u64>,
    jitter: &mut Histogram<u64>,
    mut evict: Option<&mut [u64]>,
) -> u64 {
    let mut overruns = 0;
    let mut next = Instant::now() + period;
    let dt = period.as_secs_f64();
    for _ in 0..periods {
        while Instant::now() < next {
            std::hint::spin_loop();
        }
        let begin = Instant::now();
        let _ = jitter.record(
            u64::try_from((begin - next).as_nanos())
                .unwrap_or(u64::MAX)
                .max(1),
        );
        for t in tires.iter_mut() {
            let spin = if t.first {
                Spin::Speed(SPEED / 0.371)
            } else {
                Spin::Torque(0.0)
            };
            t.first = false;
            let input = Input {
                spindle_position: [t.x, 0.392 - 0.0145],
                spindle_velocity: [SPEED, 0.0],
                spin,
                friction: 1.0,
                road,
            };
            let t0 = Instant::now();
            let out = step(&t.coefficients, &mut t.state, &input);
            let t1 = Instant::now();
            std::hint::black_box(out);
            let _ = steps.record(
                u64::try_from((t1 - t0).as_nanos())
                    .unwrap_or(u64::MAX)
                    .max(1),
            );
            t.x += SPEED * dt;
        }
        let end = Instant::now();
        next += period;
        if let Some(buf) = evict.as_deref_mut() {
            for (i, v) in buf.iter_mut().enumerate().step_by(8) {
                *v = v.wrapping_add(i as u64);
            }
            next = Instant::now() + period;
        } else if end > next {
            // Overrun: the deadlines that have passed are missed, not run late.
            overruns += 1;
            while next < end {
                next += period;
            }
        }
    }
    overruns
}

fn histogram() -> Result<Histogram<u64>> {
    Histogram::new_with_bounds(1, 60_000_000_000, 3)
        .map_err(|e| Error::Model(format!("histogram: {e}")))
}

fn try_fifo() -> bool {
    use thread_priority::{
        RealtimeThreadSchedulePolicy, ThreadPriority, ThreadSchedulePolicy,
        set_thread_priority_and_policy, thread_native_id,
    };
    set_thread_priority_and_policy(
        thread_native_id(),
        ThreadPriority::Max,
        ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo),
    )
    .is_ok()
}

/// Options of a run.
#[derive(Clone, Copy, Debug)]
pub struct WcetOptions {
    /// Tires, split over the 2 cores.
    pub tires: usize,
    /// Rate, Hz.
    pub rate_hz: f64,
    /// Periods per core.
    pub periods: u64,
    /// Background memory load on both cores.
    pub load: bool,
    /// Evict the caches between periods.
    pub cold: bool,
    /// Ring modes N and contact elements M: a supported size (`reduced_host::SIZES`).
    pub size: (usize, usize),
}

/// Runs the rig: returns the per-core results and whether mlockall succeeded.
///
/// # Errors
/// Setup errors, an unsupported size.
pub fn run_rig(tire: &TireFile, o: WcetOptions) -> Result<(Vec<CoreResult>, bool)> {
    crate::reduced_host::with_size!(o.size, run_rig_sized(tire, o))
}

fn run_rig_sized<const N: usize, const M: usize>(
    tire: &TireFile,
    o: WcetOptions,
) -> Result<(Vec<CoreResult>, bool)> {
    use std::sync::Barrier;
    let cores = core_affinity::get_core_ids().unwrap_or_default();
    let all = tires_sized::<N, M>(tire, o.rate_hz, o.tires)?;
    let period = Duration::from_secs_f64(1.0 / o.rate_hz);
    let stop = Arc::new(AtomicBool::new(false));
    let threads = 2 + if o.load { 2 } else { 0 };
    // Every thread allocates what it needs, then waits; the memory is locked (MCL_CURRENT,
    // so that a small lock limit cannot make later allocations fail); then all start.
    let ready = Arc::new(Barrier::new(threads + 1));
    let go = Arc::new(Barrier::new(threads + 1));
    let spawn_err = |e: std::io::Error| Error::Model(format!("cannot start a rig thread: {e}"));
    let mut loads = Vec::new();
    if o.load {
        for k in 0..2 {
            let core = cores.get(k).copied();
            let (stop, ready, go) = (Arc::clone(&stop), Arc::clone(&ready), Arc::clone(&go));
            loads.push(
                std::thread::Builder::new()
                    .name(format!("load-{k}"))
                    .stack_size(1 << 18)
                    .spawn(move || {
                        if let Some(c) = core {
                            core_affinity::set_for_current(c);
                        }
                        let mut buf = vec![0u64; 8 << 20]; // 64 MiB of memory traffic
                        ready.wait();
                        go.wait();
                        let mut i = 0usize;
                        while !stop.load(Ordering::Relaxed) {
                            for v in buf.iter_mut().step_by(8) {
                                *v = v.wrapping_mul(3).wrapping_add(i as u64);
                            }
                            i += 1;
                        }
                        std::hint::black_box(&buf);
                    })
                    .map_err(spawn_err)?,
            );
        }
    }
    let mut split: Vec<Vec<Tire<N, M>>> = vec![Vec::new(), Vec::new()];
    for (i, t) in all.into_iter().enumerate() {
        split[i % 2].push(t);
    }
    let road = Arc::new(PeriodicCleat::new(3.0)?);
    let mut handles = Vec::new();
    for (k, mut mine) in split.into_iter().enumerate() {
        let core = cores.get(k).copied();
        let (road, ready, go) = (Arc::clone(&road), Arc::clone(&ready), Arc::clone(&go));
        let (periods, cold) = (o.periods, o.cold);
        handles.push(
            std::thread::Builder::new()
                .name(format!("rt-{k}"))
                .stack_size(1 << 18)
                .spawn(move || -> Result<CoreResult> {
                    let pinned = core.is_some_and(core_affinity::set_for_current);
                    let hist = (histogram(), histogram());
                    let mut evict_buf = if cold {
                        vec![0u64; 1 << 20]
                    } else {
                        Vec::new()
                    };
                    ready.wait();
                    go.wait();
                    let (mut steps, mut jitter) = (hist.0?, hist.1?);
                    let fifo = try_fifo();
                    let evict = if cold {
                        Some(evict_buf.as_mut_slice())
                    } else {
                        None
                    };
                    let overruns = timed_loop(
                        &mut mine,
                        &road,
                        period,
                        periods,
                        &mut steps,
                        &mut jitter,
                        evict,
                    );
                    Ok(CoreResult {
                        core: k,
                        tires: mine.len(),
                        steps,
                        jitter,
                        overruns,
                        periods,
                        pinned,
                        fifo,
                    })
                })
                .map_err(spawn_err)?,
        );
    }
    ready.wait();
    let locked = nix::sys::mman::mlockall(nix::sys::mman::MlockAllFlags::MCL_CURRENT).is_ok();
    go.wait();
    let mut results = Vec::new();
    for h in handles {
        results.push(
            h.join()
                .map_err(|_| Error::Model("a rig thread panicked".into()))??,
        );
    }
    stop.store(true, Ordering::Relaxed);
    for l in loads {
        let _ = l.join();
    }
    let _ = nix::sys::mman::munlockall();
    Ok((results, locked))
}

fn us(ns: u64) -> f64 {
    ns as f64 / 1000.0
}

/// The summary of one core as JSON.
#[must_use]
pub fn core_json(r: &CoreResult) -> Value {
    let q = |h: &Histogram<u64>, p: f64| us(h.value_at_quantile(p));
    json!({
        "core": r.core, "tires": r.tires, "periods": r.periods, "pinned": r.pinned, "sched_fifo": r.fifo,
        "steps": r.steps.len(),
        "step_us": {"min": us(r.steps.min()), "median": q(&r.steps, 0.5), "p99": q(&r.steps, 0.99), "p99_9": q(&r.steps, 0.999), "p99_99": q(&r.steps, 0.9999), "max": us(r.steps.max())},
        "overruns": r.overruns,
        "jitter_us": {"median": q(&r.jitter, 0.5), "p99": q(&r.jitter, 0.99), "p99_99": q(&r.jitter, 0.9999), "max": us(r.jitter.max())},
    })
}

/// Runs `ringtire wcet`.
///
/// # Errors
/// Setup errors, bad options, a write error.
pub fn run(args: &crate::cli::WcetArgs) -> Result<()> {
    let out = crate::output::Out { json: args.json };
    if !(args.rate_hz.is_finite() && (1_000.0..=50_000.0).contains(&args.rate_hz)) {
        return Err(Error::option("--rate-hz", "must be in 1000..=50000"));
    }
    if args.tires == 0 || args.tires > 64 {
        return Err(Error::option("--tires", "must be in 1..=64"));
    }
    let periods = match args.steps {
        Some(n) if n > 0 => n,
        Some(_) => return Err(Error::option("--steps", "must be > 0")),
        None => (args.seconds.max(0.1) * args.rate_hz) as u64,
    };
    let tire = TireFile::load_or_default(args.tire.as_deref())?;
    out.human(&format!(
        "wcet: {} tires of {} (reduced model f64, N = {}, M = {}) at {} Hz on 2 cores, {periods} periods ({:.1} s), 30 km/h over a 10 mm cleat every 3 m{}{}",
        args.tires,
        tire.name,
        args.modes,
        args.elements,
        args.rate_hz,
        periods as f64 / args.rate_hz,
        if args.load { ", with a memory load on both cores" } else { "" },
        if args.cold { ", caches evicted between periods" } else { "" },
    ));
    let (results, locked) = run_rig(
        &tire,
        WcetOptions {
            tires: args.tires,
            rate_hz: args.rate_hz,
            periods,
            load: args.load,
            cold: args.cold,
            size: (args.modes, args.elements),
        },
    )?;
    let mut t = crate::output::Table::new(&[
        "core",
        "tires",
        "min",
        "median",
        "p99",
        "p99.9",
        "p99.99",
        "max (us)",
        "overruns",
        "jitter p99 / max (us)",
        "pinned",
        "SCHED_FIFO",
    ]);
    for r in &results {
        let q = |p: f64| format!("{:.2}", us(r.steps.value_at_quantile(p)));
        t.row(vec![
            r.core.to_string(),
            r.tires.to_string(),
            format!("{:.2}", us(r.steps.min())),
            q(0.5),
            q(0.99),
            q(0.999),
            q(0.9999),
            format!("{:.2}", us(r.steps.max())),
            if args.cold {
                "n/a (cold)".into()
            } else {
                format!("{} of {}", r.overruns, r.periods)
            },
            format!(
                "{:.1} / {:.1}",
                us(r.jitter.value_at_quantile(0.99)),
                us(r.jitter.max())
            ),
            if r.pinned { "yes" } else { "no" }.into(),
            if r.fifo { "yes" } else { "no (not permitted)" }.into(),
        ]);
    }
    out.human(&t.render());
    out.human(&format!(
        "mlockall: {}. Step times are machine-dependent; the instruction count per step (callgrind, README) is the deterministic figure.",
        if locked { "memory locked" } else { "not permitted, memory not locked" }
    ));
    out.json(&json!({
        "tire": tire.name, "tires": args.tires, "n": args.modes, "m": args.elements, "rate_hz": args.rate_hz, "periods": periods, "load": args.load, "cold": args.cold,
        "mlockall": locked, "cores": results.iter().map(core_json).collect::<Vec<_>>(),
    }));
    if let Some(path) = &args.plot {
        // HDR percentile plot: x in "nines" (1 = p90, 2 = p99, ...), y in log10(us).
        let series = results
            .iter()
            .map(|r| {
                let pts = (0..=70)
                    .map(|k| {
                        let nines = f64::from(k) / 10.0;
                        let q = 1.0 - 10f64.powf(-nines);
                        (nines, us(r.steps.value_at_quantile(q)).max(1e-3).log10())
                    })
                    .collect();
                Series::new(
                    format!("core {} ({} tires)", r.core, r.tires),
                    pts,
                    Style::Line,
                )
            })
            .collect();
        plot::line_chart(
            path,
            &Chart {
                title: format!(
                    "Step-time percentiles (HDR), reduced model, {} tires at {} Hz on 2 cores",
                    args.tires, args.rate_hz
                ),
                x_label: "percentile, in nines (1: p90, 2: p99, 3: p99.9, 4: p99.99)".into(),
                y_label: "step time, log10(us)".into(),
                series,
            },
        )?;
    }
    Ok(())
}
