//! The MRF-132DG constitutive law of the paper (eqs. 8-11) and the coil
//! field model.
//!
//! Units (docs/REFERENCE.md section 2): B in tesla, H in kA/m, tau0 in Pa; any
//! other unit gives nonsense.

/// Eq. 9: H(B) = 0.6168 B^3 + 278.718 B^2 + 14.29 B + 6.98 [kA/m], B in T.
pub fn field_strength_ka_per_m(flux_density_t: f64) -> f64 {
    let b = flux_density_t;
    0.6168 * b.powi(3) + 278.718 * b * b + 14.29 * b + 6.98
}

/// Eq. 10 as printed: tau0(H) = -0.745 H^2 + 382.868 H - 1623.59 [Pa], H in kA/m.
pub fn yield_stress_fit_pa(field_strength_ka_per_m: f64) -> f64 {
    let h = field_strength_ka_per_m;
    -0.745 * h * h + 382.868 * h - 1623.59
}

/// Where the quadratic of eq. 10 peaks: dtau0/dH = 0 at H = 382.868 / 1.49.
pub const FIT_PEAK_KA_PER_M: f64 = 382.868 / (2.0 * 0.745);

/// How the zero-field value of eq. 10 is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ZeroField {
    /// The default: the fit minus its value at B = 0, so B = 0 is the
    /// Newtonian fluid (tau0 = 0, 198, 524 Pa at 0, 25, 50 mT). Read
    /// literally, eq. 10 gives a yield stress of about 1012 Pa with no field.
    #[default]
    Newtonian,
    /// Eq. 10 as printed (clamped at zero from below).
    Literal,
}

/// Yield stress tau0 [Pa] at flux density `flux_density_t` [T]. The fit is
/// kept inside its valid range: H is clamped to the peak of the quadratic
/// (about 257 kA/m, B near 0.92 T), where the printed fit turns down, and the
/// stress is never negative.
pub fn yield_stress_pa(flux_density_t: f64, zero_field: ZeroField) -> f64 {
    let h = field_strength_ka_per_m(flux_density_t.abs()).min(FIT_PEAK_KA_PER_M);
    let tau = yield_stress_fit_pa(h);
    let offset = match zero_field {
        ZeroField::Newtonian => yield_stress_fit_pa(field_strength_ka_per_m(0.0)),
        ZeroField::Literal => 0.0,
    };
    (tau - offset).max(0.0)
}

/// Eq. 11, the apparent (Bingham) viscosity eta = eta0 + tau0 / shear rate
/// [Pa s]. The shear rate is floored at `min_shear_rate_per_s` so that a
/// resting film does not give an infinite viscosity.
pub fn apparent_viscosity_pa_s(
    eta0_pa_s: f64,
    yield_stress_pa: f64,
    shear_rate_per_s: f64,
    min_shear_rate_per_s: f64,
) -> f64 {
    eta0_pa_s + yield_stress_pa / shear_rate_per_s.abs().max(min_shear_rate_per_s)
}

/// The coil field model: coil current [A] -> flux density in the loaded
/// region [T]. The paper's COMSOL model gives 0, 25 and 50 mT for 0, 1 and
/// 2 A (section "The performance evaluation of MRF bearing-rotor system"): a
/// linear, unsaturated magnetic circuit of 25 mT/A, replaceable by a user's
/// own mapping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoilField {
    pub tesla_per_ampere: f64,
}

impl Default for CoilField {
    fn default() -> Self {
        Self {
            tesla_per_ampere: 0.025,
        }
    }
}

impl CoilField {
    pub fn flux_density_t(&self, coil_current_a: f64) -> f64 {
        self.tesla_per_ampere * coil_current_a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/REFERENCE.md section 2: tau0 = 0, 198, 524 Pa at 0, 25, 50 mT with the
    /// zero-field offset removed; 1012 Pa at B = 0 read literally; the fit
    /// peaks at 47.6 kPa near H = 257 kA/m.
    #[test]
    fn yield_stress_matches_reference() {
        assert_eq!(yield_stress_pa(0.0, ZeroField::Newtonian), 0.0);
        assert!((yield_stress_pa(0.025, ZeroField::Newtonian) - 198.0).abs() < 1.0);
        assert!((yield_stress_pa(0.050, ZeroField::Newtonian) - 524.0).abs() < 1.0);
        assert!((yield_stress_pa(0.0, ZeroField::Literal) - 1012.0).abs() < 1.0);
        assert!((FIT_PEAK_KA_PER_M - 257.0).abs() < 0.5);
        assert!((yield_stress_fit_pa(FIT_PEAK_KA_PER_M) - 47_600.0).abs() < 100.0);
        // Beyond the peak the stress stays at the peak instead of falling.
        assert_eq!(
            yield_stress_pa(2.0, ZeroField::Literal),
            yield_stress_pa(1.0, ZeroField::Literal)
        );
        // The paper's coil: 0, 1, 2 A -> 0, 25, 50 mT.
        let coil = CoilField::default();
        assert_eq!(
            [0.0, 1.0, 2.0].map(|i| coil.flux_density_t(i)),
            [0.0, 0.025, 0.05]
        );
    }

    #[test]
    fn viscosity_is_newtonian_without_field_and_finite_at_rest() {
        assert_eq!(apparent_viscosity_pa_s(0.11, 0.0, 100.0, 1.0), 0.11);
        assert_eq!(apparent_viscosity_pa_s(0.11, 198.0, 0.0, 10.0), 0.11 + 19.8);
    }
}
