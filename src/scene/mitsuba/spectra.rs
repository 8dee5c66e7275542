//! Spectra given as wavelength:value lists, turned into linear sRGB as Mitsuba 3's RGB variants
//! turn them: the piecewise-linear spectrum against the CIE 1931 colour-matching functions
//! (weighted by the D65 illuminant for reflectances) at 1000 points over 360–830 nm, then
//! XYZ to sRGB; a reflectance clamped to [0, 1], light and indices of refraction to non-negative values.

use glam::Vec3;

const FIRST_NM: f64 = 360.0;
const LAST_NM: f64 = 830.0;
const STEP_NM: f64 = 5.0;
const INTEGRATION_POINTS: usize = 1000;
/// 1 / ∫ ȳ(λ) dλ over the table, Mitsuba's normalisation for every spectrum.
const Y_NORMALIZATION: f64 = 0.009367658735689113;

/// How a spectrum is read: Mitsuba reads one inside an emitter as light, and a conductor's
/// η and k unbounded too; any other as a reflectance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpectrumKind {
    /// Under D65, clamped to [0, 1].
    Reflectance,
    /// Light or an index of refraction: no illuminant, clamped at 0 only.
    Unbounded,
}

/// x̄, ȳ, z̄ (CIE 1931, 2°) and the D65 illuminant (scaled to about 1 at 560 nm), every 5 nm
/// from 360 to 830 nm, linearly interpolated between.
const TABLE: [[f32; 4]; 95] = [
    [0.0001299, 3.917e-06, 0.0006061, 0.47110626],
    [0.0002321, 6.965e-06, 0.001086, 0.49863625],
    [0.0004149, 1.239e-05, 0.001946, 0.52616626],
    [0.0007416, 2.202e-05, 0.003486, 0.51549125],
    [0.001368, 3.9e-05, 0.006450001, 0.5048162],
    [0.002236, 6.4e-05, 0.01054999, 0.5284158],
    [0.004243, 0.00012, 0.02005001, 0.55201644],
    [0.00765, 0.000217, 0.03621, 0.69397265],
    [0.01431, 0.000396, 0.06785001, 0.8359299],
    [0.02319, 0.00064, 0.1102, 0.880027],
    [0.04351, 0.00121, 0.2074, 0.92412513],
    [0.07763, 0.00218, 0.3713, 0.9339526],
    [0.13438, 0.004, 0.6456, 0.9437802],
    [0.21477, 0.0073, 1.0390501, 0.9096904],
    [0.2839, 0.0116, 1.3856, 0.8756016],
    [0.3285, 0.01684, 1.62296, 0.9674353],
    [0.34828, 0.023, 1.74706, 1.05927],
    [0.34806, 0.0298, 1.7826, 1.1205949],
    [0.3362, 0.038, 1.77211, 1.1819298],
    [0.3187, 0.048, 1.7441, 1.1859906],
    [0.2908, 0.06, 1.6692, 1.1900512],
    [0.2511, 0.0739, 1.5281, 1.1751418],
    [0.19536, 0.09098, 1.28764, 1.1602424],
    [0.1421, 0.1126, 1.0419, 1.1656061],
    [0.09564, 0.13902, 0.8129501, 1.17097],
    [0.05795001, 0.1693, 0.6162, 1.1350498],
    [0.03201, 0.20802, 0.46518, 1.0991297],
    [0.0147, 0.2586, 0.3533, 1.1018672],
    [0.0049, 0.323, 0.272, 1.1046146],
    [0.0024, 0.4073, 0.2123, 1.0967761],
    [0.0093, 0.503, 0.1582, 1.0889375],
    [0.0291, 0.6082, 0.1117, 1.073725],
    [0.06327, 0.71, 0.07824999, 1.0585124],
    [0.1096, 0.7932, 0.05725001, 1.0731492],
    [0.1655, 0.862, 0.04216, 1.0877961],
    [0.2257499, 0.9148501, 0.02984, 1.0712098],
    [0.2904, 0.954, 0.0203, 1.0546235],
    [0.3597, 0.9803, 0.0134, 1.0528052],
    [0.4334499, 0.9949501, 0.008749999, 1.0509971],
    [0.5120501, 1.0, 0.005749999, 1.0305623],
    [0.5945, 0.995, 0.0039, 1.0101273],
    [0.6784, 0.9786, 0.002749999, 0.99161273],
    [0.7621, 0.952, 0.0021, 0.9730981],
    [0.8425, 0.9154, 0.0018, 0.9703394],
    [0.9163, 0.87, 0.001650001, 0.9675808],
    [0.9786, 0.8163, 0.0014, 0.9317092],
    [1.0263, 0.757, 0.0011, 0.89583755],
    [1.0567, 0.6949, 0.001, 0.9025074],
    [1.0622, 0.631, 0.0008, 0.9091773],
    [1.0456, 0.5668, 0.0006, 0.9071206],
    [1.0026, 0.503, 0.00034, 0.905065],
    [0.9384, 0.4412, 0.00024, 0.8954668],
    [0.8544499, 0.381, 0.00019, 0.88586855],
    [0.7514, 0.321, 1e-04, 0.86359423],
    [0.6424, 0.265, 4.999999e-05, 0.84132093],
    [0.5419, 0.217, 3e-05, 0.8433947],
    [0.4479, 0.175, 2e-05, 0.8454686],
    [0.3608, 0.1382, 1e-05, 0.82692057],
    [0.2835, 0.107, 0.0, 0.8083726],
    [0.2187, 0.0816, 0.0, 0.8093211],
    [0.1649, 0.061, 0.0, 0.8102696],
    [0.1212, 0.04458, 0.0, 0.8206901],
    [0.0874, 0.032, 0.0, 0.8311106],
    [0.0636, 0.0232, 0.0, 0.8109403],
    [0.04677, 0.017, 0.0, 0.7907702],
    [0.0329, 0.01192, 0.0, 0.7475215],
    [0.0227, 0.00821, 0.0, 0.70427394],
    [0.01584, 0.005723, 0.0, 0.71380854],
    [0.01135916, 0.004102, 0.0, 0.72334313],
    [0.008110916, 0.002929, 0.0, 0.7371808],
    [0.005790346, 0.002091, 0.0, 0.7510196],
    [0.004109457, 0.001484, 0.0, 0.68664926],
    [0.002899327, 0.001047, 0.0, 0.62227887],
    [0.00204919, 0.00074, 0.0, 0.6641062],
    [0.001439971, 0.00052, 0.0, 0.7059336],
    [0.0009999493, 0.0003611, 0.0, 0.7322039],
    [0.0006900786, 0.0002492, 0.0, 0.7584743],
    [0.0004760213, 0.0001719, 0.0, 0.70042026],
    [0.0003323011, 0.00012, 0.0, 0.6423673],
    [0.0002348261, 8.48e-05, 0.0, 0.5556246],
    [0.0001661505, 6e-05, 0.0, 0.46888295],
    [0.000117413, 4.24e-05, 0.0, 0.5718513],
    [8.307527e-05, 3e-05, 0.0, 0.6748196],
    [5.870652e-05, 2.12e-05, 0.0, 0.65753335],
    [4.150994e-05, 1.499e-05, 0.0, 0.64024705],
    [2.935326e-05, 1.06e-05, 0.0, 0.64489967],
    [2.067383e-05, 7.4657e-06, 0.0, 0.6495523],
    [1.455977e-05, 5.2578e-06, 0.0, 0.6250456],
    [1.025398e-05, 3.7029e-06, 0.0, 0.6005399],
    [7.221456e-06, 2.6078e-06, 0.0, 0.5626955],
    [5.085868e-06, 1.8366e-06, 0.0, 0.5248521],
    [3.581652e-06, 1.2934e-06, 0.0, 0.5525376],
    [2.522525e-06, 9.1093e-07, 0.0, 0.58022326],
    [1.776509e-06, 6.4153e-07, 0.0, 0.59472764],
    [1.251141e-06, 4.5181e-07, 0.0, 0.6092331],
];

/// Linear sRGB of the spectrum through (`wavelengths`, `values`), zero outside their range;
/// the wavelengths must increase. `None` where the colour overflows f32.
pub fn spectrum_to_rgb(wavelengths: &[f64], values: &[f64], kind: SpectrumKind) -> Option<Vec3> {
    let mut xyz = [0.0f64; 3];
    for point in 0..INTEGRATION_POINTS {
        let wavelength = FIRST_NM + point as f64 / (INTEGRATION_POINTS - 1) as f64 * (LAST_NM - FIRST_NM);
        let Some(value) = interpolate(wavelengths, values, wavelength) else { continue };
        let [x, y, z, d65] = table_at(wavelength);
        let weight = value * if kind == SpectrumKind::Reflectance { d65 } else { 1.0 };
        for (sum, matching) in xyz.iter_mut().zip([x, y, z]) {
            *sum += matching * weight;
        }
    }
    let scale = (LAST_NM - FIRST_NM) / INTEGRATION_POINTS as f64 * Y_NORMALIZATION;
    let rgb = xyz_to_linear_srgb(xyz.map(|c| c * scale));
    rgb.is_finite().then(|| match kind {
        SpectrumKind::Reflectance => rgb.clamp(Vec3::ZERO, Vec3::ONE),
        SpectrumKind::Unbounded => rgb.max(Vec3::ZERO),
    })
}

/// The spectrum at `wavelength`, linear between the given points; `None` outside them.
fn interpolate(wavelengths: &[f64], values: &[f64], wavelength: f64) -> Option<f64> {
    let (first, last) = (*wavelengths.first()?, *wavelengths.last()?);
    if !(first..=last).contains(&wavelength) {
        return None;
    }
    let above = wavelengths.partition_point(|&w| w <= wavelength).clamp(1, wavelengths.len() - 1);
    let (w0, w1, v0, v1) = (wavelengths[above - 1], wavelengths[above], values[above - 1], values[above]);
    Some(if w1 > w0 { v0 + (v1 - v0) * (wavelength - w0) / (w1 - w0) } else { v0 })
}

/// The table's four functions at `wavelength`, in 360–830 nm.
fn table_at(wavelength: f64) -> [f64; 4] {
    let position = ((wavelength - FIRST_NM) / STEP_NM).clamp(0.0, (TABLE.len() - 1) as f64);
    let below = (position as usize).min(TABLE.len() - 2);
    let t = position - below as f64;
    let (a, b) = (TABLE[below], TABLE[below + 1]);
    std::array::from_fn(|k| a[k] as f64 + (b[k] as f64 - a[k] as f64) * t)
}

/// CIE XYZ to linear sRGB (D65 white), as Mitsuba converts.
fn xyz_to_linear_srgb([x, y, z]: [f64; 3]) -> Vec3 {
    Vec3::new(
        (3.240479 * x - 1.537150 * y - 0.498535 * z) as f32,
        (-0.969256 * x + 1.875991 * y + 0.041556 * z) as f32,
        (0.055648 * x - 0.204043 * y + 1.057311 * z) as f32,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A spectrum's points, how it is read, and Mitsuba's sRGB of it.
    type Case = (&'static [f64], &'static [f64], SpectrumKind, [f32; 3]);

    /// Mitsuba 3.9.1's `mi.spectrum_list_to_srgb(wavelengths, values, bounded, d65)` for these
    /// spectra, read as a reflectance (d65) and as an emission.
    #[test]
    fn spectra_become_mitsubas_rgb() {
        let cases: [Case; 5] = [
            (&[400.0, 700.0], &[0.5, 0.5], SpectrumKind::Reflectance, [0.497671, 0.499878, 0.497455]),
            (&[400.0, 700.0], &[0.5, 0.5], SpectrumKind::Unbounded, [0.599847, 0.47476, 0.451722]),
            (&[360.0, 830.0], &[1.0, 1.0], SpectrumKind::Reflectance, [0.998985, 0.998874, 0.998802]),
            (
                &[400.0, 500.0, 600.0, 700.0],
                &[0.0, 8.0, 15.6, 18.4],
                SpectrumKind::Unbounded,
                [20.7108, 10.8546, 2.77115],
            ),
            (&[550.0, 560.0], &[1.0, 1.0], SpectrumKind::Reflectance, [0.0124793, 0.137198, 0.0]),
        ];
        for (wavelengths, values, kind, mitsuba) in cases {
            let rgb = spectrum_to_rgb(wavelengths, values, kind).unwrap();
            let expected = Vec3::from_array(mitsuba);
            assert!(
                (rgb - expected).abs().max_element() <= 2e-6 * expected.max_element().max(1.0),
                "{values:?} {kind:?}: {rgb}"
            );
        }
        assert_eq!(
            spectrum_to_rgb(&[400.0, 700.0], &[1e308, 1e308], SpectrumKind::Unbounded),
            None,
            "overflows"
        );
    }
}
