//! Checkpoints of a scene run (`checkpoint.json` in the run folder): the scene text, the
//! particle state, the state the integrator's cached rates were evaluated at, and what was
//! measured so far, so `sph resume DIR` continues to the same result as an uninterrupted run.
//! Floats are written in shortest round-trip form and read back exactly. A checkpoint carries
//! a digest of its own text and the token of the run that wrote it: an edited or foreign
//! checkpoint is refused, not taken as it is.

use serde::{Deserialize, Serialize};
use sph_core::ParticleKind;

use crate::run_summary::CheckSummary;
use crate::usage_error::UsageError;

/// The checkpoint format tag.
pub const CHECKPOINT_FORMAT: &str = "sph-checkpoint/2";
/// File name of the checkpoint in a run folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// Particle arrays (vectors as rows of D numbers).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StoredParticles {
    /// Positions, m.
    pub position: Vec<Vec<f64>>,
    /// Velocities, m/s.
    pub velocity: Vec<Vec<f64>>,
    /// Densities.
    pub density: Vec<f64>,
    /// Specific internal energies.
    pub energy: Vec<f64>,
    /// Masses.
    pub mass: Vec<f64>,
    /// Kinds.
    pub kind: Vec<ParticleKind>,
    /// Stable ids.
    pub id: Vec<u32>,
}

/// The state at which the integrator's cached rates were evaluated (kick-drift-kick: the
/// half-kicked velocity; LAMMPS: the extrapolated velocity and half-step density).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateState {
    /// Velocities, m/s.
    pub velocity: Vec<Vec<f64>>,
    /// Densities.
    pub density: Vec<f64>,
    /// Specific internal energies.
    pub energy: Vec<f64>,
}

/// Everything needed to continue a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Always [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// The scene file path as given.
    pub target: String,
    /// Resolution.
    pub resolution: usize,
    /// The scheme preset laid on the scene (`--scheme`), `None` for its own scheme.
    #[serde(default)]
    pub scheme_key: Option<String>,
    /// `--set` overrides as (key, value).
    pub overrides: Vec<(String, String)>,
    /// `--vary` values as (key, value).
    #[serde(default)]
    pub variant: Vec<(String, String)>,
    /// The scene file's text when the run started.
    pub scene_text: String,
    /// Extra snapshot times of the run, s.
    pub snapshots: Vec<f64>,
    /// Checkpoint interval, s.
    pub checkpoint_every: Option<f64>,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Particle-steps so far.
    pub particle_steps: f64,
    /// Wall seconds of the time loop so far.
    pub wall_seconds: f64,
    /// Fluid removed by sinks so far.
    pub removed: usize,
    /// Next checkpoint time, s.
    pub next_checkpoint: Option<f64>,
    /// The particles.
    pub particles: StoredParticles,
    /// The state of the cached rates (none: they are recomputed, not bitwise the same).
    pub rate_state: Option<RateState>,
    /// The positions the model's neighbour list was built at, in the stored particle order:
    /// the resumed run rebuilds the same list, so its rounding is the uninterrupted run's
    /// (absent in older checkpoints: the list is rebuilt at the stored positions, and the
    /// run continues with results equal to rounding).
    #[serde(default)]
    pub neighbour_reference: Option<Vec<Vec<f64>>>,
    /// profiles.csv so far.
    pub profiles_csv: String,
    /// Checks so far.
    pub checks: Vec<CheckSummary>,
    /// timeseries.csv so far (empty without a series).
    #[serde(default)]
    pub timeseries_csv: String,
    /// Drainage heads so far.
    pub heads: Vec<f64>,
    /// Drainage particle count conserved so far.
    pub conserved: bool,
    /// The token of the run that wrote it (the run folder's summary carries the same).
    pub run_id: String,
    /// FNV-1a 64 of the checkpoint's JSON written with an empty digest, in hex.
    pub digest: String,
}

/// FNV-1a, 64 bits: a digest that tells an edited or truncated checkpoint from the one the
/// run wrote (not a defence against forgery).
fn fnv1a(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &byte in bytes {
        hash ^= u64::from(byte);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}

impl Checkpoint {
    /// The checkpoint as JSON, with its digest.
    pub fn to_json(&self) -> serde_json::Result<String> {
        let mut stamped = self.clone();
        stamped.digest = String::new();
        stamped.digest = fnv1a(serde_json::to_string(&stamped)?.as_bytes());
        Ok(serde_json::to_string(&stamped)? + "\n")
    }

    /// Reads a checkpoint written by [`Checkpoint::to_json`]: a file that does not parse, has
    /// another format or does not match its digest is a usage error naming the file.
    pub fn from_json(text: &str, path: &std::path::Path) -> Result<Self, UsageError> {
        let refuse = |what: String| {
            UsageError::new(
                "checkpoint",
                path.display(),
                "a checkpoint.json as `sph run --checkpoint-every` or a stop wrote it",
                format!("{what}; rerun from the start (`sph run … --force`) or restore the file"),
            )
        };
        let checkpoint: Checkpoint = serde_json::from_str(text)
            .map_err(|error| refuse(format!("it does not parse ({error})")))?;
        if checkpoint.format != CHECKPOINT_FORMAT {
            return Err(refuse(format!(
                "its format is `{}`, this tool reads `{CHECKPOINT_FORMAT}`",
                checkpoint.format
            )));
        }
        let mut unstamped = checkpoint.clone();
        unstamped.digest = String::new();
        let digest = serde_json::to_string(&unstamped)
            .map(|json| fnv1a(json.as_bytes()))
            .unwrap_or_default();
        if digest != checkpoint.digest {
            return Err(refuse(
                "it was changed after it was written (its digest does not match)".to_string(),
            ));
        }
        Ok(checkpoint)
    }
}
