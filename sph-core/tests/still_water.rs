//! End-to-end smoke test: a still-water column held by walls under gravity stays at rest.

mod common;

#[test]
fn still_water_column_stays_at_rest_for_three_hundred_steps() {
    let height = 0.5;
    let mut tank = common::still_water_tank(height, 20);
    let reference_speed = (common::GRAVITY * height).sqrt();
    for _ in 0..300 {
        tank.step_until(f64::INFINITY)
            .expect("no blow-up, no wall crossing");
    }
    let speed = common::max_fluid_speed(&tank.particles);
    assert!(tank.time() > 0.05, "simulated {} s", tank.time());
    assert!(
        speed <= 0.02 * reference_speed,
        "max spurious speed {speed:.3e} m/s = {:.2e} √(gH)",
        speed / reference_speed
    );
}
