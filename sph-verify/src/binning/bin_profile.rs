//! Equal-width binning of (coordinate, value) samples.

use super::Bin;

/// Means of `values` in `bins` equal bins of [lower, upper): a sample with coordinate c goes
/// to bin ⌊(c − lower)/width⌋ (the last bin also takes c = upper, as LAMMPS `bound` does);
/// samples outside the range, or non-finite coordinates, are skipped. Extra elements of the
/// longer slice are ignored; no bins are returned when `bins` is 0 or upper ≤ lower.
pub fn bin_profile(
    coordinates: &[f64],
    values: &[f64],
    lower: f64,
    upper: f64,
    bins: usize,
) -> Vec<Bin> {
    if bins == 0 || upper.is_nan() || lower.is_nan() || upper <= lower {
        return Vec::new();
    }
    let width = (upper - lower) / bins as f64;
    let mut sums = vec![0.0; bins];
    let mut counts = vec![0_usize; bins];
    for (&coordinate, &value) in coordinates.iter().zip(values) {
        if !(coordinate >= lower && coordinate <= upper) {
            continue;
        }
        let index = (((coordinate - lower) / width) as usize).min(bins - 1);
        sums[index] += value;
        counts[index] += 1;
    }
    (0..bins)
        .map(|index| Bin {
            centre: lower + (index as f64 + 0.5) * width,
            mean: if counts[index] == 0 {
                f64::NAN
            } else {
                sums[index] / counts[index] as f64
            },
            count: counts[index],
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binning_averages_the_samples_in_each_bin() {
        let coordinates = [0.1, 0.2, 0.6, 0.9, 1.0, 1.5, -0.1];
        let values = [1.0, 3.0, 10.0, 5.0, 7.0, 100.0, 100.0];
        let bins = bin_profile(&coordinates, &values, 0.0, 1.0, 2);
        assert_eq!(bins.len(), 2);
        assert_eq!(
            (bins[0].centre, bins[0].mean, bins[0].count),
            (0.25, 2.0, 2)
        );
        // 0.6, 0.9 and the upper edge 1.0 land in the last bin; 1.5 and −0.1 are outside.
        assert_eq!((bins[1].centre, bins[1].count), (0.75, 3));
        assert!((bins[1].mean - 22.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn empty_bins_have_nan_mean_and_zero_count() {
        let bins = bin_profile(&[0.1], &[1.0], 0.0, 1.0, 4);
        assert_eq!(bins[3].count, 0);
        assert!(bins[3].mean.is_nan());
        assert!(bin_profile(&[0.1], &[1.0], 1.0, 0.0, 4).is_empty());
    }
}
