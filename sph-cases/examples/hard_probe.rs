//! Scratch probe (temporary).
use sph_cases::Scheme;
use sph_cases::hard::*;
fn arg<T: std::str::FromStr>(args: &[String], i: usize, d: T) -> T { args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d) }
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = arg(&args, 2, 15);
    match args[1].as_str() {
        "still" => {
            let case = StillWater { artificial_viscosity: arg(&args, 3, 0.02), density_diffusion: arg(&args, 4, 0.0), end_time_units: arg(&args, 5, 20.0), hydrostatic_density_diffusion: arg(&args, 7, 1) == 1, ..StillWater::default() };
            let mut scheme = Scheme::adami();
            if arg(&args, 6, 0) == 1 { scheme.wall_treatment = sph_core::boundary::WallTreatment::FixedParticles; }
            let run = case.run_single(n, &scheme).unwrap();
            println!("{}", run.summary);
            println!("{:?} steps {} wall {:.1}s ps/s {:.2e}", run.outcome, run.steps, run.wall_seconds, run.particle_steps_per_second);
            for (k, v) in &run.scalars { println!("{k} = {v:.4e}"); }
            let mut rows: Vec<_> = run.profiles.iter().filter(|p| p.observable == "pressure").collect();
            rows.sort_by(|a, b| a.coordinate.partial_cmp(&b.coordinate).unwrap());
            let mut k = 0;
            while k < rows.len() { let y = rows[k].coordinate.unwrap(); let mut s = 0.0; let mut c = 0; let mut r = 0.0; while k < rows.len() && (rows[k].coordinate.unwrap() - y).abs() < 0.02 { s += rows[k].value; r += rows[k].reference.unwrap(); c += 1; k += 1; } println!("y {y:.3} mean p {:.1} ref {:.1} ({} particles) rel {:.4}", s / c as f64, r / c as f64, c, (s - r) / r); }
            for p in run.profiles.iter().filter(|p| p.observable == "kinetic_energy") { println!("t {:.2} KE {:.3e}", p.time, p.value); }
        }
        _ => {}
    }
}
