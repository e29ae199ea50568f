//! Time-step control: dt = min(C_cfl h/(c0 + |v|max), C_visc h²/ν, C_f √(h/|a|max)), reporting
//! which limit set it; or a fixed step.

/// How the step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeStepControl {
    /// The same step every time, s.
    Fixed(f64),
    /// The smallest of the acoustic, viscous and force limits.
    Adaptive(TimeStepFactors),
}

/// The factors of the three limits (Morris et al. 1997; Monaghan 1992).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeStepFactors {
    /// C_cfl in dt ≤ C_cfl h/(c0 + |v|max).
    pub acoustic: f64,
    /// C_visc in dt ≤ C_visc h²/ν.
    pub viscous: f64,
    /// C_f in dt ≤ C_f √(h/|a|max).
    pub force: f64,
}

impl Default for TimeStepFactors {
    /// Morris et al. (1997): 0.25, 0.125, 0.25.
    fn default() -> Self {
        Self {
            acoustic: 0.25,
            viscous: 0.125,
            force: 0.25,
        }
    }
}

impl TimeStepFactors {
    /// All three factors multiplied by `scale` (for stability sweeps).
    pub fn scaled(self, scale: f64) -> Self {
        Self {
            acoustic: self.acoustic * scale,
            viscous: self.viscous * scale,
            force: self.force * scale,
        }
    }
}

/// Which criterion set the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeStepLimit {
    /// A fixed step.
    Fixed,
    /// Acoustic (CFL) limit.
    Acoustic,
    /// Viscous / diffusive limit.
    Viscous,
    /// Force (acceleration) limit.
    Force,
    /// Shortened to land on an output time.
    OutputTime,
}

/// What the limits need to know about the current state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStepInputs {
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Largest sound speed, m/s.
    pub sound_speed: f64,
    /// Largest particle speed, m/s.
    pub max_speed: f64,
    /// Largest diffusivity (ν, thermal), m²/s.
    pub diffusivity: f64,
    /// Largest acceleration magnitude, m/s².
    pub max_acceleration: f64,
}

/// The adaptive step and the limit that set it.
pub fn adaptive_step(inputs: TimeStepInputs, factors: TimeStepFactors) -> (f64, TimeStepLimit) {
    let h = inputs.smoothing_length;
    let mut best = (f64::INFINITY, TimeStepLimit::Acoustic);
    let signal = inputs.sound_speed + inputs.max_speed;
    if signal > 0.0 {
        best = (factors.acoustic * h / signal, TimeStepLimit::Acoustic);
    }
    if inputs.diffusivity > 0.0 {
        let viscous = factors.viscous * h * h / inputs.diffusivity;
        if viscous < best.0 {
            best = (viscous, TimeStepLimit::Viscous);
        }
    }
    if inputs.max_acceleration > 0.0 {
        let force = factors.force * (h / inputs.max_acceleration).sqrt();
        if force < best.0 {
            best = (force, TimeStepLimit::Force);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smallest_limit_sets_the_step_and_is_named() {
        let inputs = TimeStepInputs {
            smoothing_length: 1e-3,
            sound_speed: 10.0,
            max_speed: 0.0,
            diffusivity: 1e-6,
            max_acceleration: 9.81,
        };
        let (dt, limit) = adaptive_step(inputs, TimeStepFactors::default());
        assert_eq!(limit, TimeStepLimit::Acoustic);
        assert!((dt - 0.25 * 1e-3 / 10.0).abs() < 1e-18);
        let viscous = TimeStepInputs {
            diffusivity: 1.0,
            ..inputs
        };
        assert_eq!(
            adaptive_step(viscous, TimeStepFactors::default()).1,
            TimeStepLimit::Viscous
        );
        let forced = TimeStepInputs {
            max_acceleration: 1e9,
            ..inputs
        };
        assert_eq!(
            adaptive_step(forced, TimeStepFactors::default()).1,
            TimeStepLimit::Force
        );
    }
}
