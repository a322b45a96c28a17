//! Run lengths of the full demo and of `--quick`.

/// What each stage runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Config {
    /// `--quick`.
    pub quick: bool,
    /// Highest wave number of the modal rig.
    pub max_wave_number: u32,
    /// Spin of the rotating modal run and the dispersion figure, Hz.
    pub spin_hz: f64,
    /// Length of the full model's rotating impulse response, s.
    pub modal_duration: f64,
    /// Deflection step of the static sweep, m.
    pub static_step: f64,
    /// Largest load of the static sweep, N.
    pub static_max_load: f64,
    /// Envelopment preloads, N.
    pub preloads: Vec<f64>,
    /// Cleat speeds, km/h (must hold 30 and 45 for the checks at those speeds).
    pub speeds_kmh: Vec<f64>,
    /// Reduced-model sizes of the compare stage.
    pub sizes: Vec<(usize, usize)>,
    /// Length of the wcet run, s.
    pub wcet_seconds: f64,
}

/// The reduced model's default size, used in the figures.
pub const DEFAULT_SIZE: (usize, usize) =
    (ringtire::reduced::DEFAULT_N, ringtire::reduced::DEFAULT_M);

impl Config {
    /// The full demo: every speed from 20 to 60 km/h in 5 km/h steps, the paper's five
    /// preloads, every supported reduced size, 3 s of wcet.
    #[must_use]
    pub fn full() -> Self {
        Self {
            quick: false,
            max_wave_number: 8,
            spin_hz: 5.0,
            modal_duration: 2.0,
            static_step: 2e-3,
            static_max_load: 10_000.0,
            preloads: crate::rigs::compare::PRELOADS.to_vec(),
            speeds_kmh: (0..9).map(|i| 20.0 + 5.0 * f64::from(i)).collect(),
            sizes: crate::reduced_host::SIZES.to_vec(),
            wcet_seconds: 3.0,
        }
    }

    /// `--quick`: every stage and figure, with fewer speeds, preloads and sizes and shorter
    /// runs.
    #[must_use]
    pub fn quick() -> Self {
        Self {
            quick: true,
            max_wave_number: 8,
            spin_hz: 5.0,
            modal_duration: 1.0,
            static_step: 4e-3,
            static_max_load: 8_000.0,
            preloads: vec![2670.0, 6230.0, 9790.0],
            speeds_kmh: vec![20.0, 30.0, 45.0, 60.0],
            sizes: vec![(12, 24), DEFAULT_SIZE],
            wcet_seconds: 0.3,
        }
    }
}
