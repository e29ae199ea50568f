//! Prints the channel errors per scheme and resolution (exploration aid).
use sph_cases::{ChannelFlow, Scheme};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let case = if args.get(1).map(|s| s.as_str()) == Some("couette") {
        ChannelFlow::couette()
    } else {
        ChannelFlow::poiseuille()
    };
    let scheme = match args.get(2).map(|s| s.as_str()) {
        Some("lammps") => Scheme::lammps(),
        Some("growing") => Scheme::adami_growing(),
        Some("wendland") => Scheme {
            name: "w".into(),
            kernel: sph_core::kernel::KernelChoice::WendlandC2,
            smoothing_ratio: sph_cases::scheme::SmoothingRatio::Fixed(1.3),
            ..Scheme::adami()
        },
        Some("wendland-growing") => Scheme {
            name: "wg".into(),
            kernel: sph_core::kernel::KernelChoice::WendlandC2,
            smoothing_ratio: sph_cases::scheme::SmoothingRatio::Growing {
                base: 1.3,
                reference_resolution: 10,
                exponent: 1.0 / 3.0,
            },
            ..Scheme::adami()
        },
        _ => Scheme::adami(),
    };
    let resolutions: Vec<usize> = args
        .get(3)
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![10, 20]);
    for n in resolutions {
        let run = if std::env::var("D3").is_ok() {
            case.run::<3>(n, &scheme).unwrap()
        } else {
            case.run::<2>(n, &scheme).unwrap()
        };
        println!("{}", run.summary);
        let errors: Vec<String> = run
            .checks
            .iter()
            .map(|c| format!("{:.4}:{:.3e}", c.time, c.error.relative_l2))
            .collect();
        println!(
            "N={n} {:?} steps {} wall {:.2}s {:.2e} ps/s  {}",
            run.outcome,
            run.steps,
            run.wall_seconds,
            run.particle_steps_per_second,
            errors.join(" ")
        );
    }
}
