//! The Torricelli drainage law as an `ode_solvers` system, so Dopri5 and RK4 can integrate it.

use ode_solvers::{System, Vector1};

/// dy/dt = −k √max(y, 0) with k = Cd S √(2g); the clamp keeps the right-hand side real once
/// an integrator steps the head just below zero at the drain time.
pub(crate) struct DrainageOde {
    /// k = Cd S √(2g), in √m/s.
    pub(crate) rate_constant: f64,
}

impl System<f64, Vector1<f64>> for DrainageOde {
    fn system(&self, _time: f64, head: &Vector1<f64>, rate: &mut Vector1<f64>) {
        rate[0] = -self.rate_constant * head[0].max(0.0).sqrt();
    }
}
