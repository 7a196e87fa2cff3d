//! The bearing-rotor plant as an FMI 2.0 Co-Simulation FMU.
//!
//! Model: the paper's identified transfer functions, coil current -> G1(s)
//! (eq. 19) -> film force -> G2(s) (eq. 20) -> rotor Y displacement,
//! integrated exactly over every communication step (zero-order hold on the
//! current, matrix exponential of the series system).

use fmi2_export::model_description::{
    units, Capabilities, DefaultExperiment, ModelDescription, Variability, Variable,
};
use fmi2_export::{Model, Values};
use mrf_models::{paper, IdentifiedPlant};

/// Value references: the contract other tools script against.
pub mod vr {
    pub const COIL_CURRENT: u32 = 0;
    pub const ROTOR_Y: u32 = 1;
    pub const FILM_FORCE: u32 = 2;
    /// First value reference of each coefficient block; coefficient of s^k
    /// is at base + k.
    pub const G1_NUM: u32 = 10;
    pub const G1_DEN: u32 = 20;
    pub const G2_NUM: u32 = 30;
    pub const G2_DEN: u32 = 40;
}

/// Highest power of s a coefficient parameter exists for.
pub const MAX_DEGREE: usize = 8;

struct Polynomial {
    prefix: &'static str,
    base: u32,
    defaults: &'static [f64],
    what: &'static str,
}

const POLYNOMIALS: [Polynomial; 4] = [
    Polynomial {
        prefix: "G1.num",
        base: vr::G1_NUM,
        defaults: &paper::G1_NUM,
        what: "numerator of G1 (coil current [A] -> film force [N]), eq. 19",
    },
    Polynomial {
        prefix: "G1.den",
        base: vr::G1_DEN,
        defaults: &paper::G1_DEN,
        what: "denominator of G1, eq. 19",
    },
    Polynomial {
        prefix: "G2.num",
        base: vr::G2_NUM,
        defaults: &paper::G2_NUM,
        what: "numerator of G2 (film force [N] -> rotor y [um]), eq. 20",
    },
    Polynomial {
        prefix: "G2.den",
        base: vr::G2_DEN,
        defaults: &paper::G2_DEN,
        what: "denominator of G2, eq. 20",
    },
];

fn coefficients(values: &Values, p: &Polynomial) -> Vec<f64> {
    (0..=MAX_DEGREE)
        .map(|k| values.real(p.base + k as u32))
        .collect()
}

const DOCUMENTATION: &str = "\
<h2>Model</h2>
<p>The active journal bearing lubricated with magnetorheological fluid of
<em>Research on control strategy of an active magnetorheological fluid bearing based on improved gray wolf optimization approach</em>,
as the transfer functions the paper identified from its COMSOL model:
coil current &rarr; G1(s) (eq. 19) &rarr; film force &rarr; G2(s) (eq. 20) &rarr; rotor Y displacement.</p>
<pre>G1(s) = (1265 s + 43.54) / (s^2 + 1.615 s + 0.05389)            [N/A]
G2(s) = (36.73 s + 1.815) / (4.1 s^4 + 3646 s^3 + 818200 s^2 + 5442 s + 58.55)   [um/N]</pre>
<p>All signals are deviations from the operating point at which the model was identified; the plant starts at rest.
Each communication step is integrated exactly for a coil current held constant over the step (matrix exponential of the
6-state series system, cached per step size), so any step size gives the exact sampled response.
<code>rotor_y</code> and <code>film_force</code> have no direct feedthrough from <code>coil_current</code>.</p>
<p>Another identified model can be loaded through the parameters <code>G1.num.sK</code>, <code>G1.den.sK</code>,
<code>G2.num.sK</code>, <code>G2.den.sK</code>: the coefficient of s^K, K = 0..8. A polynomial's degree is that of its
highest non-zero coefficient. Both transfer functions must be strictly proper (numerator degree below denominator degree)
and have a non-zero denominator; this is checked at fmi2ExitInitializationMode. Unstable denominators are accepted:
an open-loop unstable plant is a legitimate control problem.</p>";

fn build_plant(values: &Values) -> Result<IdentifiedPlant, String> {
    let [g1n, g1d, g2n, g2d] = POLYNOMIALS.each_ref().map(|p| coefficients(values, p));
    IdentifiedPlant::from_coefficients(&g1n, &g1d, &g2n, &g2d)
        .map_err(|e| format!("{e} (parameters G1.num.s*, G1.den.s*, G2.num.s*, G2.den.s*)"))
}

pub struct PlantFmu {
    plant: Option<IdentifiedPlant>,
    /// d coil_current / dt [A/s] over the next step (fmi2SetRealInputDerivatives).
    current_rate: f64,
}

impl PlantFmu {
    fn write_outputs(&self, values: &mut Values) {
        let (y, f) = self
            .plant
            .as_ref()
            .map_or((0.0, 0.0), |p| (p.rotor_y_um(), p.film_force_n()));
        values.set_real(vr::ROTOR_Y, y);
        values.set_real(vr::FILM_FORCE, f);
    }
}

impl Model for PlantFmu {
    fn description() -> ModelDescription {
        let mut variables = vec![
            Variable::real_input(vr::COIL_CURRENT, "coil_current", "A", 0.0, "Coil current, deviation from the operating point"),
            Variable::real_output(vr::ROTOR_Y, "rotor_y", "um", "Rotor Y displacement at the bearing, deviation from the operating point (G2 G1 coil_current)"),
            Variable::real_output(vr::FILM_FORCE, "film_force", "N", "Hydrodynamic film force, deviation from the operating point (G1 coil_current)"),
        ];
        for p in &POLYNOMIALS {
            for k in 0..=MAX_DEGREE {
                let start = p.defaults.get(k).copied().unwrap_or(0.0);
                variables.push(Variable::real_parameter(
                    p.base + k as u32,
                    &format!("{}.s{k}", p.prefix),
                    "coefficient",
                    start,
                    Variability::Fixed,
                    &format!("Coefficient of s^{k} in the {}", p.what),
                ));
            }
        }
        ModelDescription {
            model_name: "MRF bearing plant (identified model, eqs. 19-20)".into(),
            model_identifier: "MrfBearingPlant".into(),
            description: "Active MRF journal bearing and rotor: coil current -> film force -> rotor Y displacement".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            units: vec![units::AMPERE, units::NEWTON, units::MICROMETRE, units::SECOND, units::COEFFICIENT],
            variables,
            default_experiment: DefaultExperiment { start_time_s: 0.0, stop_time_s: 5.0, step_size_s: 1e-4 },
            capabilities: Capabilities {
                can_handle_variable_communication_step_size: true,
                can_interpolate_inputs: true,
                max_output_derivative_order: 1,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                provides_directional_derivative: true,
            },
            documentation_html: DOCUMENTATION.into(),
        }
    }

    fn new(_values: &Values) -> Self {
        Self {
            plant: None,
            current_rate: 0.0,
        }
    }

    fn initialize(&mut self, values: &mut Values, _start_time_s: f64) -> Result<(), String> {
        self.plant = Some(build_plant(values)?);
        self.write_outputs(values);
        Ok(())
    }

    /// The current rate, then the plant's state vector once initialized.
    fn save_state(&self) -> Vec<f64> {
        let mut v = vec![self.current_rate];
        if let Some(p) = &self.plant {
            v.extend_from_slice(p.state());
        }
        v
    }

    fn restore_state(values: &Values, saved: &[f64]) -> Result<Self, String> {
        let (&current_rate, state) = saved.split_first().ok_or("an empty plant memory")?;
        if !current_rate.is_finite() {
            return Err(format!("current rate {current_rate} is not finite"));
        }
        if state.is_empty() {
            return Ok(Self {
                plant: None,
                current_rate,
            });
        }
        let mut plant = build_plant(values)?;
        plant.set_state(state).map_err(|e| e.to_string())?;
        Ok(Self {
            plant: Some(plant),
            current_rate,
        })
    }

    /// No direct feedthrough: every output-input partial is zero.
    fn partial_derivative(&self, _values: &Values, _output: u32, _input: u32) -> f64 {
        0.0
    }

    /// First derivatives: the rotor velocity and the rate of the film force.
    fn output_derivative(&self, values: &Values, output: u32, order: u32) -> Result<f64, String> {
        let u = values.real(vr::COIL_CURRENT);
        match (&self.plant, order, output) {
            (None, _, _) => Ok(0.0),
            (Some(p), 1, vr::ROTOR_Y) => Ok(p.rotor_y_rate(u)),
            (Some(p), 1, vr::FILM_FORCE) => Ok(p.film_force_rate(u)),
            _ => Err(format!(
                "no derivative of order {order} for value reference {output}"
            )),
        }
    }

    /// The coil current moves linearly over the next step at this rate
    /// (first-order hold, integrated exactly); it applies to one step.
    fn set_input_derivative(&mut self, _input: u32, _order: u32, value: f64) -> Result<(), String> {
        self.current_rate = value;
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) {
        // No direct feedthrough: outputs depend on the state only.
        self.write_outputs(values);
    }

    fn do_step(&mut self, values: &mut Values, _time_s: f64, step_s: f64) -> Result<(), String> {
        let current = values.real(vr::COIL_CURRENT);
        let plant = self.plant.as_mut().ok_or("the plant was not initialized")?;
        plant
            .try_step_ramp(current, self.current_rate, step_s)
            .map_err(|e| e.to_string())?;
        self.current_rate = 0.0;
        if !(plant.rotor_y_um().is_finite() && plant.film_force_n().is_finite()) {
            return Err("the plant state overflowed (is the closed loop unstable?)".into());
        }
        self.write_outputs(values);
        Ok(())
    }
}

fmi2_export::export_fmu!(PlantFmu);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_valid_and_defaults_are_the_paper() {
        let md = PlantFmu::description();
        md.validate().unwrap();
        let g2_s4 = md.variable_by_name("G2.den.s4").unwrap();
        assert_eq!(g2_s4.value_reference, vr::G2_DEN + 4);
        assert_eq!(
            g2_s4.kind,
            fmi2_export::model_description::Kind::Real {
                unit: "coefficient",
                start: Some(4.1),
                min: None,
                max: None
            }
        );
        let y = md.variable_by_name("rotor_y").unwrap();
        assert!(y.depends_on.is_empty(), "rotor_y has no direct feedthrough");
    }

    #[test]
    fn initialize_refuses_improper_model_and_names_parameters() {
        let md = PlantFmu::description();
        let mut values = Values::from_description(&md);
        values.set_real(vr::G1_NUM + 2, 1.0); // numerator degree 2 = denominator degree
        let mut m = PlantFmu::new(&values);
        let err = m.initialize(&mut values, 0.0).unwrap_err();
        assert!(
            err.contains("G1") && err.contains("strictly proper"),
            "{err}"
        );
        let mut values = Values::from_description(&md);
        for k in 0..=MAX_DEGREE as u32 {
            values.set_real(vr::G2_DEN + k, 0.0);
        }
        let err = PlantFmu::new(&values)
            .initialize(&mut values, 0.0)
            .unwrap_err();
        assert!(err.contains("leading coefficient is zero"), "{err}");
    }
}
