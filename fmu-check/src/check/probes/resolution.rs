//! The resolution of an Initialization-Mode difference of a state
//! derivative: an FMU that solves its initial equilibrium iteratively (our
//! nonlinear plant's film pressures, to `grid.tolerance`) leaves a residual
//! in the state derivatives that drifts with the knowns, while the exact
//! equilibrium's partial is 0. Such a drift is judged against the scale of
//! the partials by the same known in Continuous-Time Mode (the largest of
//! the state derivatives': what a unit of the known does to the dynamics):
//! a mismatch below `RESOLUTION` of that scale is the solve's tolerance
//! showing, reported as a note with the numbers, not a violation.

use super::*;

/// The fraction of the Continuous-Time partial below which an
/// Initialization-Mode mismatch is the equilibrium solve's residual (the
/// probe's step is 1e-4 of the known: a solve accurate to 1e-9 of the
/// scale makes differences of 1e-5 of it; docs/check.md gives the figures).
pub(super) const RESOLUTION: f64 = 1e-5;

impl Probe<'_> {
    /// The largest |d der(x_k) / d input| over the state derivatives, by the
    /// FMU's own directional derivatives in Continuous-Time Mode (Model
    /// Exchange, at the initial state), if `unknown` is a state derivative
    /// and the FMU provides directional derivatives there.
    fn continuous_time_scale(
        &self,
        unknown: &ImportedVariable,
        input: &ImportedVariable,
    ) -> Result<Option<f64>> {
        let md = self.description();
        let is_derivative = md
            .derivatives
            .iter()
            .any(|d| md.variables[d.variable].value_reference == unknown.value_reference);
        let provides = md
            .model_exchange
            .as_ref()
            .and_then(|a| a.get("providesDirectionalDerivative"))
            .is_some_and(|v| v == "true");
        if !is_derivative || !provides {
            return Ok(None);
        }
        let mut s = self.model_exchange_initialized("resolution")?;
        s.settle_events()?;
        s.enter_continuous_time_mode()?;
        let mut scale = None::<f64>;
        for d in &md.derivatives {
            let vr = md.variables[d.variable].value_reference;
            if let Some(partial) = self.directional(&mut s, vr, input.value_reference) {
                scale = Some(scale.unwrap_or(0.0).max(partial.abs()));
            }
        }
        Ok(scale)
    }

    /// The note for an Initialization-Mode mismatch of `unknown` by `input`
    /// (the FMU's `d`, the difference `fd`) below the resolution of the
    /// Continuous-Time partial, or None (then it is a violation).
    pub(super) fn below_resolution(
        &self,
        unknown: &ImportedVariable,
        input: &ImportedVariable,
        d: f64,
        fd: f64,
    ) -> Result<Option<Finding>> {
        let Some(scale) = self.continuous_time_scale(unknown, input)? else {
            return Ok(None);
        };
        if (d - fd).abs() > RESOLUTION * scale.abs() {
            return Ok(None);
        }
        Ok(Some(self.finding(
            Severity::Info,
            "initial-partial-below-resolution",
            "FMI 2.0 2.1.9: fmi2GetDirectionalDerivative (against the Continuous-Time partial's scale)",
            format!(
                "d {}/d {} in Initialization Mode: the FMU says {d}, a central difference {fd}: {:.1e} of \
                 the largest state-derivative partial by {} in Continuous-Time Mode ({scale:e}), below \
                 the {RESOLUTION:e} that an iteratively solved equilibrium's residual drifts by; not a \
                 violation",
                unknown.name,
                input.name,
                ((d - fd) / scale).abs(),
                input.name
            ),
            false,
        )))
    }
}
