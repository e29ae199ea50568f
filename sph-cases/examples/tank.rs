//! Runs the tank drainage and prints its scalars (exploration aid).
use sph_cases::{Scheme, TankDrainage};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(21);
    let scheme = if args.get(2).map(|s| s.as_str()) == Some("lammps") {
        Scheme {
            integrator: sph_core::integrator::IntegratorChoice::LammpsVerlet,
            ..Scheme::lammps()
        }
    } else {
        Scheme::adami()
    };
    let mut case = TankDrainage::default();
    if let Some(t) = args.get(3) {
        case.end_time = t.parse().unwrap();
    }
    let run = case.run(n, &scheme).unwrap();
    println!("{}", run.summary);
    println!(
        "{:?} steps {} wall {:.1}s {:.2e} ps/s",
        run.outcome, run.steps, run.wall_seconds, run.particle_steps_per_second
    );
    for (k, v) in &run.scalars {
        println!("  {k} = {v:.4}");
    }
    for row in run
        .profiles
        .iter()
        .filter(|r| r.observable == "head")
        .step_by(10)
    {
        println!(
            "  t {:.3} head {:.3e} torricelli {:.3e}",
            row.time,
            row.value,
            row.reference.unwrap()
        );
    }
}
