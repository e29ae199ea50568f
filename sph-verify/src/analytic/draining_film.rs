//! A liquid film draining down a vertical wall under gravity (Jeffreys 1930, "The draining of
//! a vertical plate", Proc. Camb. Phil. Soc. 26, 204).
//!
//! In the lubrication limit the film of thickness h carries the flux q = g h³/(3ν) down the
//! wall, and h_t + q_z = 0 (z down the wall) becomes h_t + (g h²/ν) h_z = 0. A wall wetted at
//! t = 0 from z = 0 down, its film starting thick, drains to the similarity solution
//! h = √(ν z/(g t)): every thickness travels down at g h²/ν from the top edge. A pool whose level
//! falls from z = 0 leaves the same film behind it (the film the level leaves, √(ν U/g) for a
//! level falling at U, is the similarity solution at the level's depth U t), so a draining
//! tank's side walls keep this film above its pool: it thins but never vanishes in finite time
//! on a no-slip wall without surface tension.

/// Jeffreys's draining film on a vertical no-slip wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrainingFilm {
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
}

impl DrainingFilm {
    /// Film thickness h = √(ν z/(g t)) at depth `depth` below the wetting line, `time` after
    /// the drainage began (0 for t ≤ 0 or z ≤ 0), m.
    pub fn thickness(&self, depth: f64, time: f64) -> f64 {
        if depth <= 0.0 || time <= 0.0 {
            return 0.0;
        }
        (self.kinematic_viscosity * depth / (self.gravity * time)).sqrt()
    }

    /// The film's cross-section from the wetting line down to `depth`:
    /// ∫₀^Z h dz = (2/3) √(ν/(g t)) Z^{3/2}, m² (volume per unit width of the wall).
    pub fn cross_section(&self, depth: f64, time: f64) -> f64 {
        if depth <= 0.0 || time <= 0.0 {
            return 0.0;
        }
        2.0 / 3.0 * (self.kinematic_viscosity / (self.gravity * time)).sqrt() * depth.powf(1.5)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Water at the paper's tank's scale.
    const FILM: DrainingFilm = DrainingFilm {
        kinematic_viscosity: 1e-6,
        gravity: 9.81,
    };

    #[test]
    fn thickness_satisfies_the_lubrication_equation_of_a_draining_film() {
        // h_t + (g h²/ν) h_z = 0, by central differences at points over the film.
        for (depth, time) in [(1e-4, 0.1), (5e-4, 0.3), (9e-4, 0.6)] {
            let (dz, dt) = (1e-9, 1e-7);
            let h = FILM.thickness(depth, time);
            let h_t =
                (FILM.thickness(depth, time + dt) - FILM.thickness(depth, time - dt)) / (2.0 * dt);
            let h_z =
                (FILM.thickness(depth + dz, time) - FILM.thickness(depth - dz, time)) / (2.0 * dz);
            let speed = FILM.gravity * h * h / FILM.kinematic_viscosity;
            let residual = h_t + speed * h_z;
            assert!(
                residual.abs() < 1e-6 * h_t.abs(),
                "z = {depth}, t = {time}: residual {residual:e} against h_t = {h_t:e}"
            );
        }
    }

    #[test]
    fn cross_section_is_the_integral_of_the_thickness_and_conserves_the_flux() {
        let (depth, time) = (8e-4, 0.4);
        // Midpoint quadrature of the thickness.
        let cells = 200_000;
        let dz = depth / f64::from(cells);
        let sum: f64 = (0..cells)
            .map(|k| FILM.thickness((f64::from(k) + 0.5) * dz, time) * dz)
            .sum();
        let exact = FILM.cross_section(depth, time);
        assert!((sum - exact).abs() < 1e-6 * exact, "{sum} vs {exact}");
        // What leaves the section through its lower end, q = g h³/(3ν), is the section's loss.
        let dt = 1e-6;
        let loss = (FILM.cross_section(depth, time - dt) - FILM.cross_section(depth, time + dt))
            / (2.0 * dt);
        let h = FILM.thickness(depth, time);
        let flux = FILM.gravity * h.powi(3) / (3.0 * FILM.kinematic_viscosity);
        assert!((loss - flux).abs() < 1e-6 * flux, "{loss} vs {flux}");
    }

    #[test]
    fn nothing_before_the_drainage_begins_or_above_the_wetting_line() {
        assert_eq!(FILM.thickness(1e-4, 0.0), 0.0);
        assert_eq!(FILM.thickness(-1e-4, 0.3), 0.0);
        assert_eq!(FILM.cross_section(0.0, 0.3), 0.0);
    }
}
