//! No allocation in the step loop: once a simulation is warm, a kick-drift-kick step that
//! neither rebuilds the neighbour list nor sorts the particles by cell allocates nothing, with
//! one thread or two: the benches' periodic box (continuity, pressure, Morris) and the
//! still-water tank (Adami walls, artificial viscosity). Counted by dhat's heap profiler in testing
//! mode (one profiler per process: this file holds one test).

#[path = "../benches/common/mod.rs"]
mod common;
#[path = "common/mod.rs"]
mod tank;

use sph_core::integrator::AnyIntegrator;
use sph_core::kernel::WendlandC2;
use sph_core::model::DensityMethod;
use sph_core::simulation::Simulation;
use sph_core::terms::PairTerm;

#[global_allocator]
static ALLOCATOR: dhat::Alloc = dhat::Alloc;

/// What one step did: heap allocations, and whether it rebuilt the list or sorted.
struct StepRecord {
    allocations: u64,
    rebuilt: bool,
    sorted: bool,
}

fn record_steps<T: PairTerm<2>>(
    threads: usize,
    steps: usize,
    scene: impl FnOnce() -> Simulation<2, WendlandC2<2>, T, AnyIntegrator<2>> + Send,
) -> Vec<StepRecord> {
    let pool = common::pool(threads);
    pool.install(|| {
        let mut scene = scene();
        // Warm: the buffers reach their sizes over the first list builds.
        for _ in 0..50 {
            scene.step_until(f64::INFINITY).expect("box stays sane");
        }
        (0..steps)
            .map(|_| {
                let sorted = scene.reorder_interval > 0
                    && scene.steps().is_multiple_of(scene.reorder_interval);
                let builds = scene.model.neighbour_list_builds();
                let before = dhat::HeapStats::get().total_blocks;
                scene.step_until(f64::INFINITY).expect("box stays sane");
                StepRecord {
                    allocations: dhat::HeapStats::get().total_blocks - before,
                    rebuilt: scene.model.neighbour_list_builds() > builds,
                    sorted,
                }
            })
            .collect()
    })
}

#[test]
fn a_warm_step_that_neither_rebuilds_the_list_nor_sorts_allocates_nothing() {
    let _profiler = dhat::Profiler::builder().testing().build();
    for threads in [1, 2] {
        let periodic_box = || {
            common::periodic_box::<2, _>(
                common::per_axis::<2>(4_000),
                common::standard_terms(),
                DensityMethod::Continuity,
            )
        };
        let tank = || tank::still_water_tank(0.5, 24);
        for (scene, records) in [
            ("periodic box", record_steps(threads, 200, periodic_box)),
            ("still-water tank", record_steps(threads, 200, tank)),
        ] {
            let plain: Vec<&StepRecord> =
                records.iter().filter(|r| !r.rebuilt && !r.sorted).collect();
            assert!(
                plain.len() > 100,
                "{scene}: most steps should reuse the list, only {} of 200 did",
                plain.len()
            );
            let allocating = plain.iter().filter(|r| r.allocations > 0).count();
            let total: u64 = plain.iter().map(|r| r.allocations).sum();
            assert_eq!(
                total,
                0,
                "{scene}, {threads} thread(s): {allocating} of {} plain steps allocated \
                 ({total} blocks)",
                plain.len()
            );
        }
    }
}
