//! Water left behind by a draining tank: the fluid that sits above the pool it belongs to, and
//! the film on its side walls.
//!
//! A particle is off the pool when it lies more than two spacings above the pool's local
//! surface, taken per column two spacings wide as the column's fluid volume over its width.
//! The local surface follows a pool whose free surface slopes down to the hole (the draw-down
//! is a fixed fraction of the depth, so in spacings it grows with the resolution, and one
//! mean level for the whole tank would count the upstream surface particles of a fine run);
//! a film on a side wall or a drop holds little volume for its height, so it stands above its
//! column's level: a film one particle thick shows from five rows above the pool, a lone drop
//! from 2.5 spacings.

/// Particles at `points` (x, y; fluid inside the tank, 0 ≤ x < `width`) that stand more than
/// two spacings above their column's level, each particle holding `spacing`² of area.
pub fn off_the_pool(points: &[(f64, f64)], width: f64, spacing: f64) -> usize {
    let columns = ((width / (2.0 * spacing)).floor() as usize).max(1);
    let column_width = width / columns as f64;
    let column = |x: f64| ((x / column_width).floor().max(0.0) as usize).min(columns - 1);
    let mut counts = vec![0_usize; columns];
    for &(x, _) in points {
        counts[column(x)] += 1;
    }
    points
        .iter()
        .filter(|&&(x, y)| {
            let level = counts[column(x)] as f64 * spacing * spacing / column_width;
            y > level + 2.0 * spacing
        })
        .count()
}

/// The pool's level away from its walls and its hole: the fluid volume over the middle half
/// of the tank's width divided by that width (each particle holding `spacing`²).
pub fn middle_level(points: &[(f64, f64)], width: f64, spacing: f64) -> f64 {
    let middle = points
        .iter()
        .filter(|&&(x, _)| (0.25 * width..0.75 * width).contains(&x))
        .count();
    middle as f64 * spacing * spacing / (0.5 * width)
}

/// The water on the side walls above the pool: particles within four spacings of either
/// wall's face (x = 0, x = `width`) standing more than two spacings above `level`, and on the
/// right wall above the hole (`hole_height`) by two spacings too (below it the stream leaves).
pub fn wall_film(
    points: &[(f64, f64)],
    width: f64,
    spacing: f64,
    hole_height: f64,
    level: f64,
) -> usize {
    let band = 4.0 * spacing;
    points
        .iter()
        .filter(|&&(x, y)| {
            y > level + 2.0 * spacing
                && (x < band || (x > width - band && y > hole_height + 2.0 * spacing))
        })
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    const WIDTH: f64 = 1.0;

    /// Particles on a square lattice of `spacing` under the surface y = `surface(x)`.
    fn pool(spacing: f64, surface: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
        let columns = (WIDTH / spacing).round() as usize;
        let mut points = Vec::new();
        for i in 0..columns {
            let x = (i as f64 + 0.5) * spacing;
            let rows = (surface(x) / spacing).round() as usize;
            points.extend((0..rows).map(|j| (x, (j as f64 + 0.5) * spacing)));
        }
        points
    }

    #[test]
    fn a_level_pool_and_one_sloping_to_the_hole_leave_nothing_off_the_pool() {
        for spacing in [1.0 / 84.0, 1.0 / 168.0, 1.0 / 336.0] {
            assert_eq!(off_the_pool(&pool(spacing, |_| 0.07), WIDTH, spacing), 0);
            // A draw-down to half the depth at the hole (x = 1): 23.5 spacings deep at the
            // finest, falling by 12.
            let sloping = pool(spacing, |x| 0.07 * (1.0 - 0.5 * x * x));
            assert_eq!(off_the_pool(&sloping, WIDTH, spacing), 0, "Δx = {spacing}");
            // One mean level for the whole tank would count its upstream surface (3.9
            // spacings above the mean at the finest).
            let mean_level = sloping.len() as f64 * spacing * spacing / WIDTH;
            let above_mean = sloping
                .iter()
                .filter(|&&(_, y)| y > mean_level + 2.0 * spacing)
                .count();
            assert_eq!(above_mean > 0, spacing < 1.0 / 200.0, "Δx = {spacing}");
        }
    }

    #[test]
    fn the_wall_film_counts_what_stands_on_either_wall_above_the_level_and_the_hole() {
        let spacing = 1.0 / 168.0;
        let mut points = pool(spacing, |_| 0.05);
        let level = middle_level(&points, WIDTH, spacing);
        assert!((level - 0.05).abs() < spacing, "{level}");
        let film = |x: f64, rows: std::ops::Range<usize>| {
            rows.map(move |j| (x, (j as f64 + 0.5) * spacing))
        };
        // Two particles thick on the left wall from 0.1 to 0.2 (17 rows each), one thick on
        // the right from 0.3 to 0.4, and a drop mid-tank (not on a wall).
        points.extend(film(0.5 * spacing, 17..34));
        points.extend(film(1.5 * spacing, 17..34));
        points.extend(film(WIDTH - 0.5 * spacing, 50..67));
        points.push((0.5, 0.1));
        assert_eq!(wall_film(&points, WIDTH, spacing, 0.02, level), 3 * 17);
        // A hole reaching above the film on the right: that column is the stream, not film.
        assert_eq!(wall_film(&points, WIDTH, spacing, 0.5, level), 2 * 17);
    }

    #[test]
    fn a_film_on_a_side_wall_and_a_drop_stand_off_the_pool() {
        let spacing = 1.0 / 168.0;
        let mut points = pool(spacing, |_| 0.05);
        let level = 0.05;
        // A film one particle thick up the left wall, 20 rows above the pool.
        points.extend((0..20).map(|j| (0.5 * spacing, level + (j as f64 + 0.5) * spacing)));
        // A drop in the middle of the tank, three spacings above the surface.
        points.push((0.5, level + 3.0 * spacing));
        let off = off_the_pool(&points, WIDTH, spacing);
        // The film's rows above its column's level + 2Δx (the column's 20 extra particles
        // raise it by 10 rows: 20 − 10 − 2 = 8, give or take the rounding), and the drop.
        assert!((8..=10).contains(&(off - 1)), "{off}");
    }
}
