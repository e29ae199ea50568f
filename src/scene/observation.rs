//! What a scene records while it runs: a velocity profile across an axis (of all the fluid or
//! of a region) against an analytic series (channels) or tabulated data, the velocity field
//! and kinetic energy against an analytic flow (a vortex), or the drainage head against
//! Torricelli with a fitted discharge coefficient (tank): rows of `profiles.csv` and checks.

use sph_cases::ProfileRow;
use sph_core::equation_of_state::EquationOfState;
use sph_core::{ParticleKind, Particles};
use sph_verify::ProfileReference;
use sph_verify::analytic::{
    CouetteStartup, DrainingFilm, PeriodicHotLayer, PoiseuilleStartup, Torricelli,
};
use sph_verify::binning::bin_profile;
use sph_verify::norms::ErrorNorms;
use sph_verify::wall_slip::{
    Parabola, bulk_ratio, integrate, layering_amplitudes, number_density, slip_lengths,
};

use super::analytic_flow::AnalyticField;
use super::length::{Length, LengthScale};
use super::reference_table::ReferenceTable;
use super::scene_build::equation_of_state;
use super::scene_file::{
    BoundSpec, DrainageOutput, ErrorNorm, FieldOutput, OutputSpec, ProfileOutput, ProfileQuantity,
    ReferenceSpec, SceneFile,
};
use crate::named_scalars::NamedScalars;
use crate::run_summary::{CheckSummary, GateResult};

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];

/// Kinetic energy of the fluid, Σ ½ m |v|², J (per unit depth in 2D).
pub fn fluid_kinetic_energy<const D: usize>(particles: &Particles<D>) -> f64 {
    (0..particles.len())
        .filter(|&k| particles.kind[k] == ParticleKind::Fluid)
        .map(|k| 0.5 * particles.mass[k] * particles.velocity[k].norm_squared())
        .sum()
}

/// The analytic reference a scene names (`None` for a table, which is read from its file).
pub fn reference(spec: &ReferenceSpec) -> Option<Box<dyn ProfileReference + Send + Sync>> {
    Some(match *spec {
        ReferenceSpec::CouetteStartup {
            width,
            lid_speed,
            kinematic_viscosity,
        } => Box::new(CouetteStartup {
            width,
            lid_speed,
            kinematic_viscosity,
        }),
        ReferenceSpec::PoiseuilleStartup {
            width,
            body_force,
            kinematic_viscosity,
        } => Box::new(PoiseuilleStartup {
            width,
            body_force,
            kinematic_viscosity,
        }),
        ReferenceSpec::PeriodicHotLayer {
            length,
            lower,
            upper,
            cold_temperature,
            hot_temperature,
            diffusivity,
        } => Box::new(PeriodicHotLayer {
            length,
            lower,
            upper,
            cold_temperature,
            hot_temperature,
            diffusivity,
        }),
        ReferenceSpec::Table { .. } => return None,
    })
}

/// The scene's outputs with only the bounds that apply at `resolution`, and a remark for each
/// bound dropped (it starts at a finer resolution).
pub fn bounds_at(output: &OutputSpec, resolution: usize) -> (OutputSpec, Vec<String>) {
    let mut output = output.clone();
    let mut remarks = Vec::new();
    let mut keep = |key: String, bound: &mut Option<BoundSpec>| {
        if let Some(from) = bound.as_ref().and_then(|bound| bound.from_resolution)
            && resolution < from
        {
            remarks.push(format!(
                "{key}: applies from resolution {from}; at {resolution} the error is reported, \
                 not gated"
            ));
            *bound = None;
        }
    };
    if let Some(profile) = &mut output.profile {
        keep("output.profile.bound".into(), &mut profile.bound);
    }
    if let Some(field) = &mut output.field {
        for (name, bound) in std::mem::take(&mut field.bounds) {
            let mut bound = Some(bound);
            keep(format!("output.field.bounds.{name}"), &mut bound);
            if let Some(bound) = bound {
                field.bounds.insert(name, bound);
            }
        }
    }
    for (key, front) in [
        ("output.front", &mut output.front),
        ("output.column", &mut output.column),
    ] {
        for (index, data) in front.iter_mut().flat_map(|f| f.data.iter_mut()).enumerate() {
            keep(format!("{key}.data[{index}].bound"), &mut data.bound);
            keep(
                format!("{key}.data[{index}].speed_bound"),
                &mut data.speed_bound,
            );
        }
    }
    if let Some(pressure) = &mut output.wall_pressure {
        keep("output.wall_pressure.bound".into(), &mut pressure.bound);
    }
    (output, remarks)
}

/// The gate of a scene's bound on these norms at `time`, if it applies then.
fn gate(bound: Option<&BoundSpec>, norms: &ErrorNorms, time: f64) -> Option<GateResult> {
    let bound = bound?;
    (bound.times.is_empty() || bound.times.contains(&time)).then(|| {
        let value = match bound.norm {
            ErrorNorm::RelativeL2 => norms.relative_l2,
            ErrorNorm::RelativeLinf => norms.relative_linf,
            ErrorNorm::L2 => norms.l2,
            ErrorNorm::Linf => norms.linf,
            ErrorNorm::L1 => norms.l1,
        };
        GateResult {
            norm: bound.norm.name().to_string(),
            at_most: bound.at_most,
            value,
            passed: value <= bound.at_most,
        }
    })
}

/// The value of largest magnitude, with its sign (0 for none).
pub(super) fn signed_largest(values: impl Iterator<Item = f64>) -> f64 {
    values.fold(0.0, |largest, value| {
        if value.abs() > largest.abs() {
            value
        } else {
            largest
        }
    })
}

/// A check of `name` at `time` with its norms and the gate of `bound`.
pub(super) fn check_summary(
    name: &str,
    time: f64,
    norms: &ErrorNorms,
    bound: Option<&BoundSpec>,
) -> CheckSummary {
    CheckSummary {
        name: name.to_string(),
        time,
        relative_l2: norms.relative_l2,
        relative_linf: norms.relative_linf,
        l2: norms.l2,
        linf: norms.linf,
        l1: norms.l1,
        gate: gate(bound, norms, time),
    }
}

/// Records the fluid's state against an analytic flow at the field's times: a vortex's
/// velocity and kinetic energy, a shock tube's density, velocity and pressure.
pub struct FieldObserver {
    spec: FieldOutput,
    flow: AnalyticField,
    initial_energy: f64,
    equation_of_state: EquationOfState,
    region: Option<(Vec<f64>, Vec<f64>)>,
    spacing: f64,
}

impl FieldObserver {
    /// The observer of `spec` in `scene` at `scale`; `initial_energy` is the fluid's kinetic
    /// energy at t = 0, J (per unit length or area in 2D or 1D).
    pub fn new(
        spec: &FieldOutput,
        scene: &SceneFile,
        scale: LengthScale,
        initial_energy: f64,
    ) -> Self {
        let at = |values: &[Length]| values.iter().map(|v| v.at(scale)).collect::<Vec<f64>>();
        Self {
            spec: spec.clone(),
            flow: AnalyticField::new(&spec.reference, scene),
            initial_energy,
            equation_of_state: equation_of_state(scene),
            region: spec
                .region
                .as_ref()
                .map(|region| (at(&region.lower), at(&region.upper))),
            spacing: scale.spacing,
        }
    }

    /// Whether `time` is one of its sample times.
    pub fn samples_at(&self, time: f64) -> bool {
        self.spec.times.contains(&time)
    }

    /// The fluid particles inside the region (all without one).
    fn compared<'a, const D: usize>(
        &'a self,
        particles: &'a Particles<D>,
    ) -> impl Iterator<Item = usize> + 'a {
        (0..particles.len()).filter(move |&i| {
            particles.kind[i] == ParticleKind::Fluid
                && self.region.as_ref().is_none_or(|(lower, upper)| {
                    particles.position[i]
                        .iter()
                        .zip(lower.iter().zip(upper))
                        .all(|(x, (low, high))| (*low..=*high).contains(x))
                })
        })
    }

    fn check(&self, name: &str, time: f64, norms: &ErrorNorms) -> CheckSummary {
        check_summary(name, time, norms, self.spec.bounds.get(name))
    }

    /// Records at `time` the flow's checks and rows.
    pub fn record<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
    ) {
        match self.flow {
            AnalyticField::TaylorGreen(_) => self.record_vortex(particles, time, rows, checks),
            AnalyticField::ShockTube(_) => self.record_gas(particles, time, rows, checks),
            AnalyticField::Hydrostatic { .. } => {
                self.record_hydrostatic(particles, time, rows, checks)
            }
        }
    }

    /// The scalars of the run's checks: a shock tube's L1 errors at its last sample,
    /// `<check>_l1`.
    pub fn finish(&self, checks: &[CheckSummary], scalars: &mut NamedScalars) {
        if !matches!(self.flow, AnalyticField::ShockTube(_)) {
            return;
        }
        for name in AnalyticField::check_names(&self.spec.reference) {
            if let Some(check) = checks.iter().rev().find(|check| check.name == *name) {
                scalars.push(format!("{name}_l1"), check.l1);
            }
        }
    }

    /// A vortex: the kinetic-energy ratio row and the checks `velocity` (every component of
    /// every compared particle against the flow at its position) and `kinetic_energy_ratio`.
    fn record_vortex<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
    ) {
        let (mut values, mut references) = (Vec::new(), Vec::new());
        for i in self.compared(particles) {
            values.extend(particles.velocity[i].iter().copied());
            references.extend(self.flow.velocity(particles.position[i].as_slice(), time));
        }
        let ratio = fluid_kinetic_energy(particles) / self.initial_energy;
        let exact = self.flow.kinetic_energy_ratio(time);
        rows.push(ProfileRow {
            observable: "kinetic_energy_ratio".into(),
            time,
            coordinate: None,
            value: ratio,
            reference: Some(exact),
        });
        if let Ok(norms) = ErrorNorms::compute(&values, &references) {
            checks.push(self.check("velocity", time, &norms));
        }
        if let Ok(norms) = ErrorNorms::compute(&[ratio], &[exact]) {
            checks.push(self.check("kinetic_energy_ratio", time, &norms));
        }
    }

    /// Water at rest: the check `pressure` (each compared particle's equation-of-state
    /// pressure against the column's at its height) and the pressure binned along y at Δx as
    /// rows (the exact value at each bin's centre).
    fn record_hydrostatic<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
    ) {
        let (mut heights, mut values, mut references) = (Vec::new(), Vec::new(), Vec::new());
        for i in self.compared(particles) {
            let position = particles.position[i].as_slice();
            heights.push(position[1]);
            values.push(
                self.equation_of_state
                    .pressure(particles.density[i], particles.energy[i]),
            );
            references.push(self.flow.pressure(0.0, position, time));
        }
        if let Ok(norms) = ErrorNorms::compute(&values, &references) {
            checks.push(self.check("pressure", time, &norms));
        }
        let (Some(lower), Some(upper)) = (
            heights.iter().copied().reduce(f64::min),
            heights.iter().copied().reduce(f64::max),
        ) else {
            return;
        };
        let (lower, upper) = (lower - 0.5 * self.spacing, upper + 0.5 * self.spacing);
        let exact = |position: &[f64]| self.flow.pressure(0.0, position, time);
        let bins = Bins::<D>::along(1, lower, upper, self.spacing);
        bins.push_rows("pressure", time, (&heights, &values), &exact, rows);
    }

    /// A gas along x: the checks `density`, `velocity_x` and `pressure` over the compared
    /// particles, and the three binned along x at Δx as rows (the exact value at each bin's
    /// centre).
    fn record_gas<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
    ) {
        let names = AnalyticField::check_names(&self.spec.reference);
        let mut coordinates = Vec::new();
        let mut fields: [(Vec<f64>, Vec<f64>); 3] = Default::default();
        let exact = |x: &[f64]| self.flow.gas_state(x, time).unwrap_or([f64::NAN; 3]);
        for i in self.compared(particles) {
            let position = particles.position[i].as_slice();
            let density = particles.density[i];
            let values = [
                density,
                particles.velocity[i][0],
                self.equation_of_state
                    .pressure(density, particles.energy[i]),
            ];
            coordinates.push(position[0]);
            for (field, (value, reference)) in fields
                .iter_mut()
                .zip(values.into_iter().zip(exact(position)))
            {
                field.0.push(value);
                field.1.push(reference);
            }
        }
        for (name, (values, references)) in names.iter().zip(&fields) {
            if let Ok(norms) = ErrorNorms::compute(values, references) {
                checks.push(self.check(name, time, &norms));
            }
        }
        // Bins across the region along x (where it is bounded), else across the particles.
        let bound = |index: usize, extreme: Option<f64>| {
            self.region
                .as_ref()
                .map(|region| if index == 0 { region.0[0] } else { region.1[0] })
                .filter(|x| x.is_finite())
                .or(extreme)
        };
        let (Some(lower), Some(upper)) = (
            bound(0, coordinates.iter().copied().reduce(f64::min)),
            bound(1, coordinates.iter().copied().reduce(f64::max)),
        ) else {
            return;
        };
        let bins = Bins::<D>::along(0, lower, upper, self.spacing);
        for (k, (name, (values, _))) in names.iter().zip(&fields).enumerate() {
            let reference = |position: &[f64]| exact(position)[k];
            bins.push_rows(name, time, (&coordinates, values), &reference, rows);
        }
    }
}

/// Bins of about Δx between `lower` and `upper` along one axis, for a field's rows.
struct Bins<const D: usize> {
    axis: usize,
    lower: f64,
    upper: f64,
    count: usize,
}

impl<const D: usize> Bins<D> {
    fn along(axis: usize, lower: f64, upper: f64, spacing: f64) -> Self {
        let count = (((upper - lower) / spacing).round() as usize).max(1);
        Self {
            axis,
            lower,
            upper,
            count,
        }
    }

    /// One row `name` per non-empty bin of `values` at `coordinates`: the bin's mean, and
    /// `exact` at its centre (the other coordinates zero).
    fn push_rows(
        &self,
        name: &str,
        time: f64,
        (coordinates, values): (&[f64], &[f64]),
        exact: &dyn Fn(&[f64]) -> f64,
        rows: &mut Vec<ProfileRow>,
    ) {
        let mut position = vec![0.0; D];
        for bin in bin_profile(coordinates, values, self.lower, self.upper, self.count) {
            if bin.count > 0 {
                position[self.axis] = bin.centre;
                rows.push(ProfileRow {
                    observable: name.to_string(),
                    time,
                    coordinate: Some(bin.centre),
                    value: bin.mean,
                    reference: Some(exact(&position)),
                });
            }
        }
    }
}

/// Records a velocity profile at its times.
pub struct ProfileObserver {
    spec: ProfileOutput,
    heat_capacity: f64,
    reference: Option<Box<dyn ProfileReference + Send + Sync>>,
    table: Option<ReferenceTable>,
    bins: Option<(f64, f64, usize)>,
    region: Option<(Vec<f64>, Vec<f64>)>,
    /// The channel's walls and the spacing, for the wall analysis.
    walls: Option<(f64, f64, f64)>,
}

/// The wall analysis's scalars at each sample, by the names `profiles.csv` and the scalars
/// give them.
const WALL_MEASURES: [&str; 7] = [
    "slip_length_lower_over_spacing",
    "slip_length_upper_over_spacing",
    "layering_lower",
    "layering_upper",
    "density_layering_lower",
    "density_layering_upper",
    "flow_rate_over_reference",
];

impl ProfileObserver {
    /// The observer of `spec` at `scale`; bins are Δx wide; `table` is the spec's tabulated
    /// reference, read; `heat_capacity` c_v turns energy into temperature.
    pub fn new(
        spec: &ProfileOutput,
        scale: LengthScale,
        table: Option<ReferenceTable>,
        heat_capacity: f64,
    ) -> Self {
        let bins = spec.bins.as_ref().map(|[lower, upper]: &[Length; 2]| {
            let (lower, upper) = (lower.at(scale), upper.at(scale));
            (
                lower,
                upper,
                ((upper - lower) / scale.spacing).round().max(1.0) as usize,
            )
        });
        let region = spec.region.as_ref().map(|region| {
            let at = |values: &[Length]| values.iter().map(|v| v.at(scale)).collect::<Vec<f64>>();
            (at(&region.lower), at(&region.upper))
        });
        let walls = spec
            .walls
            .as_ref()
            .map(|[lower, upper]| (lower.at(scale), upper.at(scale), scale.spacing));
        Self {
            spec: spec.clone(),
            heat_capacity,
            reference: spec.reference.as_ref().and_then(reference),
            table,
            bins,
            region,
            walls,
        }
    }

    /// Whether a position is inside the profile's region (everywhere without one).
    fn in_region(&self, position: &[f64]) -> bool {
        self.region.as_ref().is_none_or(|(lower, upper)| {
            position
                .iter()
                .zip(lower.iter().zip(upper))
                .all(|(x, (low, high))| (*low..=*high).contains(x))
        })
    }

    /// The reference at a coordinate and time, if there is one there.
    fn exact(&self, coordinate: f64, time: f64) -> Option<f64> {
        match (&self.reference, &self.table) {
            (Some(reference), _) => Some(reference.value(coordinate, time)),
            (None, Some(table)) => table.value(coordinate),
            (None, None) => None,
        }
    }

    /// Whether `time` is one of its sample times.
    pub fn samples_at(&self, time: f64) -> bool {
        self.spec.times.contains(&time)
    }

    /// Records the profile at `time`: per fluid particle (in the region) velocity and density
    /// rows, the check against the reference, and the binned profile. A table is compared at
    /// its points from the binned profile; points it could not compare are said in `remarks`.
    pub fn record<const D: usize>(
        &self,
        particles: &Particles<D>,
        time: f64,
        reference_density: f64,
        rows: &mut Vec<ProfileRow>,
        checks: &mut Vec<CheckSummary>,
        remarks: &mut Vec<String>,
    ) {
        let name = match self.spec.quantity {
            ProfileQuantity::Velocity => {
                format!("velocity_{}", AXIS_NAMES[self.spec.component.min(2)])
            }
            ProfileQuantity::Temperature => "temperature".to_string(),
        };
        let mut coordinates = Vec::new();
        let mut values = Vec::new();
        let mut densities = Vec::new();
        let mut references = Vec::new();
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid
                || !self.in_region(particles.position[i].as_slice())
            {
                continue;
            }
            let coordinate = particles.position[i][self.spec.axis];
            let value = match self.spec.quantity {
                ProfileQuantity::Velocity => particles.velocity[i][self.spec.component],
                ProfileQuantity::Temperature => particles.energy[i] / self.heat_capacity,
            };
            let exact = self.exact(coordinate, time);
            coordinates.push(coordinate);
            values.push(value);
            densities.push(particles.density[i]);
            if let Some(exact) = exact {
                references.push(exact);
            }
            rows.push(ProfileRow {
                observable: name.clone(),
                time,
                coordinate: Some(coordinate),
                value,
                reference: exact,
            });
            rows.push(ProfileRow {
                observable: "density".into(),
                time,
                coordinate: Some(coordinate),
                value: particles.density[i],
                reference: Some(reference_density),
            });
        }
        let mut check = |norms: ErrorNorms| {
            checks.push(check_summary(&name, time, &norms, self.spec.bound.as_ref()));
        };
        if self.reference.is_some()
            && let Ok(norms) = ErrorNorms::compute(&values, &references)
        {
            check(norms);
        }
        let Some((lower, upper, count)) = self.bins else {
            return;
        };
        let (mut centres, mut means) = (Vec::new(), Vec::new());
        let binned = bin_profile(&coordinates, &values, lower, upper, count);
        if let Some(walls) = self.walls {
            let density = bin_profile(&coordinates, &densities, lower, upper, count);
            self.record_walls(
                walls,
                (&coordinates, &values),
                (&binned, &density),
                time,
                rows,
            );
        }
        for bin in binned {
            if bin.count > 0 {
                rows.push(ProfileRow {
                    observable: format!("{name}_binned"),
                    time,
                    coordinate: Some(bin.centre),
                    value: bin.mean,
                    reference: self.exact(bin.centre, time),
                });
                centres.push(bin.centre);
                means.push(bin.mean);
            }
        }
        if let Some(table) = &self.table {
            let (pairs, outside) = table.compare(&centres, &means);
            let (profile, reference): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
            if outside > 0 {
                let remark = format!(
                    "{name}: {outside} of the {} points of {} lie outside the binned \
                     profile's centres (the walls' values) and are not compared",
                    table.coordinates.len(),
                    table.path.display()
                );
                if !remarks.contains(&remark) {
                    remarks.push(remark);
                }
            }
            if let Ok(norms) = ErrorNorms::compute(&profile, &reference) {
                check(norms);
            }
        }
    }
}

impl ProfileObserver {
    /// The wall analysis at `time` (rows of `profiles.csv`): per bin the number density and
    /// the mean SPH density, each over the bulk's, and the slip lengths, layering (of the
    /// number and of the SPH density) and flow rate of [`WALL_MEASURES`] (NaN where the fit
    /// has no crossing or there is no reference).
    fn record_walls(
        &self,
        (lower, upper, spacing): (f64, f64, f64),
        (coordinates, values): (&[f64], &[f64]),
        (bins, density_bins): (&[sph_verify::binning::Bin], &[sph_verify::binning::Bin]),
        time: f64,
        rows: &mut Vec<ProfileRow>,
    ) {
        let density = number_density(bins, lower, upper);
        let mass_density = bulk_ratio(density_bins, lower, upper);
        for ((bin, &ratio), &mass_ratio) in bins.iter().zip(&density).zip(&mass_density) {
            rows.push(ProfileRow {
                observable: "number_density".into(),
                time,
                coordinate: Some(bin.centre),
                value: ratio,
                reference: Some(1.0),
            });
            rows.push(ProfileRow {
                observable: "density_over_bulk".into(),
                time,
                coordinate: Some(bin.centre),
                value: mass_ratio,
                reference: Some(1.0),
            });
        }
        let (slip_lower, slip_upper) = Parabola::fit(coordinates, values)
            .ok()
            .and_then(|fit| slip_lengths(&fit, lower, upper, spacing))
            .unwrap_or((f64::NAN, f64::NAN));
        let (layering_lower, layering_upper) = layering_amplitudes(&density, 3);
        let (density_lower, density_upper) = layering_amplitudes(&mass_density, 3);
        // The flow rate of the bins (each a mean over its width) against the reference's,
        // integrated between the walls.
        let width = self
            .bins
            .map_or(f64::NAN, |(low, high, count)| (high - low) / count as f64);
        let flow: f64 = bins
            .iter()
            .filter(|bin| bin.count > 0)
            .map(|bin| bin.mean * width)
            .sum();
        let reference_flow = self.reference.as_ref().map_or(f64::NAN, |reference| {
            integrate(|y| reference.value(y, time), lower, upper, 200)
        });
        for (name, value) in WALL_MEASURES.iter().zip([
            slip_lower,
            slip_upper,
            layering_lower,
            layering_upper,
            density_lower,
            density_upper,
            flow / reference_flow,
        ]) {
            rows.push(ProfileRow {
                observable: name.to_string(),
                time,
                coordinate: None,
                value,
                reference: None,
            });
        }
    }

    /// The wall analysis's values at the last sample as the run's scalars.
    pub fn finish(&self, rows: &[ProfileRow], scalars: &mut NamedScalars) {
        if self.walls.is_none() {
            return;
        }
        for name in WALL_MEASURES {
            if let Some(row) = rows.iter().rev().find(|row| row.observable == name) {
                scalars.push(name, row.value);
            }
        }
    }
}

/// Records a tank's head at every sample interval.
#[derive(Debug, Clone)]
pub struct DrainageObserver {
    /// The output spec.
    pub spec: DrainageOutput,
    /// Particle spacing, m.
    pub spacing: f64,
    /// Sample times, s.
    pub times: Vec<f64>,
    /// Heads recorded so far, m.
    pub heads: Vec<f64>,
    /// Whether fluid left + fluid removed equalled the start at every step so far.
    pub conserved: bool,
    /// Fluid particles at the start.
    pub initial_fluid: usize,
    /// The fluid's kinematic viscosity (for the walls' draining film), m²/s.
    pub kinematic_viscosity: f64,
}

impl DrainageObserver {
    /// The observer of `spec`, recording up to `end_time`.
    pub fn new(
        spec: &DrainageOutput,
        spacing: f64,
        end_time: f64,
        initial_fluid: usize,
        kinematic_viscosity: f64,
    ) -> Self {
        let samples = (end_time / spec.sample_interval).round() as usize;
        Self {
            spec: spec.clone(),
            spacing,
            times: (1..=samples)
                .map(|k| k as f64 * spec.sample_interval)
                .collect(),
            heads: Vec::new(),
            conserved: true,
            initial_fluid,
            kinematic_viscosity,
        }
    }

    /// The fluid particles inside the tank (x below its width).
    fn in_tank<'a, const D: usize>(
        &self,
        particles: &'a Particles<D>,
    ) -> impl Iterator<Item = usize> + 'a {
        let width = self.spec.tank_width;
        (0..particles.len()).filter(move |&k| {
            particles.kind[k] == ParticleKind::Fluid && particles.position[k][0] < width
        })
    }

    /// Whether `time` is a sample time.
    pub fn samples_at(&self, time: f64) -> bool {
        self.times.contains(&time)
    }

    /// After every step: the particle count is conserved.
    pub fn after_step<const D: usize>(&mut self, particles: &Particles<D>, removed: usize) {
        self.conserved &= particles.fluid_count() + removed == self.initial_fluid;
    }

    /// Records the head (volume height minus half the hole) at a sample time.
    pub fn record<const D: usize>(&mut self, particles: &Particles<D>) {
        let width = self.spec.tank_width;
        let volume_height =
            self.in_tank(particles).count() as f64 * self.spacing * self.spacing / width;
        self.heads.push(volume_height - 0.5 * self.spec.hole_height);
    }

    fn torricelli(&self, discharge_coefficient: f64) -> Torricelli {
        Torricelli {
            initial_head: self.spec.water_height - 0.5 * self.spec.hole_height,
            area_ratio: self.spec.hole_height / self.spec.tank_width,
            gravity: self.spec.gravity,
            discharge_coefficient,
        }
    }

    /// The discharge coefficient over the upper, middle and lower third of the fitted heads
    /// (from the initial head down to the fit's end, two hole heights): a drain whose
    /// coefficient changes as the head falls (at a jet Reynolds number of 6–14 it does) leaves
    /// a residual against the one-coefficient law that no refinement removes, and these show
    /// by how much it changes. Rows `discharge_coefficient_local` (coordinate: the band's mean
    /// head, time: its mean time) and scalars `discharge_coefficient_{upper,middle,lower}_third`.
    fn local_discharge(
        &self,
        recorded_times: &[f64],
        rows: &mut Vec<ProfileRow>,
        scalars: &mut NamedScalars,
    ) {
        let fit_until = 2.0 * self.spec.hole_height;
        let fitted = self
            .heads
            .iter()
            .take_while(|&&head| head >= fit_until)
            .count();
        let (times, heads) = (&recorded_times[..fitted], &self.heads[..fitted]);
        let top = self.spec.water_height - 0.5 * self.spec.hole_height;
        let third = (top - fit_until) / 3.0;
        let law = self.torricelli(1.0);
        for (k, name) in ["lower", "middle", "upper"].into_iter().enumerate().rev() {
            let lower = fit_until + k as f64 * third;
            // The top band takes whatever lies above the initial head (a first sample's
            // compression); the others end where the next begins.
            let upper = if k == 2 { f64::INFINITY } else { lower + third };
            let Some(band) = law.local_discharge_coefficient(times, heads, lower, upper) else {
                continue;
            };
            rows.push(ProfileRow {
                observable: "discharge_coefficient_local".into(),
                time: band.mean_time,
                coordinate: Some(band.mean_head),
                value: band.discharge_coefficient,
                reference: None,
            });
            scalars.push(
                format!("discharge_coefficient_{name}_third"),
                band.discharge_coefficient,
            );
        }
    }

    /// The fit, the head rows against the closed form, Dopri5 and RK4, and the scalars.
    pub fn finish<const D: usize>(
        &self,
        particles: &Particles<D>,
        removed: usize,
        rows: &mut Vec<ProfileRow>,
        scalars: &mut NamedScalars,
    ) {
        let recorded_times = &self.times[..self.heads.len()];
        scalars.push("particle_count_conserved", usize::from(self.conserved));
        scalars.push("removed_particles", removed);
        let initial_head = self.spec.water_height - 0.5 * self.spec.hole_height;
        let fit = self.torricelli(1.0).fit_discharge_coefficient(
            recorded_times,
            &self.heads,
            2.0 * self.spec.hole_height,
        );
        if let Ok(fit) = fit {
            scalars.push("discharge_coefficient", fit.discharge_coefficient);
            scalars.push(
                "fit_rms_residual_over_initial_head",
                fit.rms_residual / initial_head,
            );
            scalars.push(
                "fit_max_residual_over_initial_head",
                fit.max_residual / initial_head,
            );
            let torricelli = self.torricelli(fit.discharge_coefficient);
            let dopri5 = torricelli.dopri5(recorded_times).unwrap_or_default();
            let rk4 = torricelli
                .rk4(recorded_times, self.spec.sample_interval / 10.0)
                .unwrap_or_default();
            for (k, (&time, &head)) in recorded_times.iter().zip(&self.heads).enumerate() {
                let exact = torricelli.closed_form(time);
                rows.push(ProfileRow {
                    observable: "head".into(),
                    time,
                    coordinate: None,
                    value: head,
                    reference: Some(exact),
                });
                if let (Some(d), Some(r)) = (dopri5.get(k), rk4.get(k)) {
                    rows.push(ProfileRow {
                        observable: "head_dopri5".into(),
                        time,
                        coordinate: None,
                        value: *d,
                        reference: Some(exact),
                    });
                    rows.push(ProfileRow {
                        observable: "head_rk4".into(),
                        time,
                        coordinate: None,
                        value: *r,
                        reference: Some(exact),
                    });
                }
            }
        }
        self.local_discharge(recorded_times, rows, scalars);
        let width = self.spec.tank_width;
        let spacing = self.spacing;
        let in_tank: Vec<(f64, f64)> = self
            .in_tank(particles)
            .map(|k| (particles.position[k][0], particles.position[k][1]))
            .collect();
        let stuck = super::pool::off_the_pool(&in_tank, width, spacing);
        // The film Jeffreys's drainage leaves on each side wall from the initial water line
        // down to where the count starts (two spacings above the middle's level), in
        // particles of spacing² each, against the particles found there.
        let level = super::pool::middle_level(&in_tank, width, spacing);
        let film = super::pool::wall_film(&in_tank, width, spacing, self.spec.hole_height, level);
        let jeffreys = DrainingFilm {
            kinematic_viscosity: self.kinematic_viscosity,
            gravity: self.spec.gravity,
        };
        let depth = self.spec.water_height - level - 2.0 * spacing;
        let end_time = recorded_times.last().copied().unwrap_or(0.0);
        scalars.push("wall_film_particles", film);
        scalars.push(
            "wall_film_jeffreys_particles",
            2.0 * jeffreys.cross_section(depth, end_time) / (spacing * spacing),
        );
        scalars.push("stuck_particles", stuck);
        // Fluid sunk into the floor or the left wall by more than half a spacing.
        let penetrated = (0..particles.len())
            .filter(|&k| {
                let position = &particles.position[k];
                particles.kind[k] == ParticleKind::Fluid
                    && position[0] < width - spacing
                    && (position[1] < -0.5 * spacing || position[0] < -0.5 * spacing)
            })
            .count();
        scalars.push("penetrated_particles", penetrated);
        scalars.push("remaining_in_tank", in_tank.len());
    }
}
