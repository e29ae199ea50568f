//! Same input, same output: 1 and 2 threads give bitwise identical particles.

mod common;

fn run_with_threads(threads: usize) -> sph_core::Particles<2> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut tank = common::still_water_tank(0.5, 24);
        for _ in 0..100 {
            tank.step_until(f64::INFINITY).unwrap();
        }
        tank.particles
    })
}

#[test]
fn one_and_two_threads_give_bitwise_identical_particles_after_one_hundred_steps() {
    let one = run_with_threads(1);
    let two = run_with_threads(2);
    assert_eq!(one.len(), two.len());
    for k in 0..one.len() {
        assert_eq!(one.id[k], two.id[k]);
        for axis in 0..2 {
            assert_eq!(
                one.position[k][axis].to_bits(),
                two.position[k][axis].to_bits()
            );
            assert_eq!(
                one.velocity[k][axis].to_bits(),
                two.velocity[k][axis].to_bits()
            );
        }
        assert_eq!(one.density[k].to_bits(), two.density[k].to_bits());
    }
}
