//! The bearing-rotor plant as an FMU (FMI 2.0 and 3.0, Co-Simulation and
//! Model Exchange from one binary), with three
//! models chosen by the fixed parameter `model`:
//!
//! * `transfer_function` (default): the paper's identified transfer
//!   functions, coil current -> G1(s) (eq. 19) -> film force -> G2(s)
//!   (eq. 20) -> rotor Y displacement, integrated exactly over every
//!   communication step;
//! * `linearized`: the rigid rotor on two MRF bearings with the stiffness,
//!   damping and field coefficients at the static equilibrium (eq. 18);
//! * `nonlinear`: the same rotor with both films re-solved (finite-length
//!   Reynolds, Swift-Stieber cavitation) during the step.

mod physics;
mod plant_model;
mod transfer_function;

use fmi2_export::calls::Interface;
use fmi2_export::model_description::{
    units, Capabilities, DefaultExperiment, DisplayUnit, EnumItem, ModelDescription, Unit,
    Variability, Variable,
};
use fmi2_export::{Model, Values};
use mrf_bearing::coefficients::Bearing;
use mrf_bearing::mrf::CoilField;
use mrf_bearing::rotor::{Rotor, RotorSystem, STANDARD_GRAVITY};
use mrf_models::paper;
use plant_model::{LinearForm, PlantMemory, PlantModel, SavedModel};

/// Value references: the contract other tools script against.
pub mod vr {
    pub const COIL_CURRENT: u32 = 0;
    pub const ROTOR_Y: u32 = 1;
    pub const FILM_FORCE: u32 = 2;
    pub const EXTERNAL_LOAD: u32 = 3;
    pub const X1: u32 = 4;
    pub const Y1: u32 = 5;
    pub const X2: u32 = 6;
    pub const Y2: u32 = 7;
    pub const ECCENTRICITY_RATIO: u32 = 8;
    pub const MIN_FILM_THICKNESS: u32 = 9;
    /// First value reference of each coefficient block; coefficient of s^k
    /// is at base + k.
    pub const G1_NUM: u32 = 10;
    pub const G1_DEN: u32 = 20;
    pub const G2_NUM: u32 = 30;
    pub const G2_DEN: u32 = 40;
    pub const FLUX_DENSITY: u32 = 50;
    /// d rotor_y / dt [um/s]: the measurement's rate for a continuous PID
    /// (no direct feedthrough from the coil current).
    pub const ROTOR_Y_RATE: u32 = 80;
    /// The event indicator (Model Exchange): CONTACT_ECCENTRICITY - eccentricity_ratio.
    pub const CONTACT_MARGIN: u32 = 81;
    /// The independent variable (FMI 3.0 requires it).
    pub const TIME: u32 = 99;
    /// Model Exchange: continuous state k (0-based) is `STATE + k`, its
    /// derivative `STATE_DERIVATIVE + k`.
    pub const STATE: u32 = 100;
    pub const STATE_DERIVATIVE: u32 = 120;
    /// The parameters', declared with them in [`PlantParameters`](crate::PlantParameters).
    pub use crate::parameter_vr::*;
}

fmi2_export::parameters! {
    /// The plant's physical and numerical parameters, read once when a model
    /// is built. Defaults are the physics library's Table 1 and Table 2.
    pub struct PlantParameters, value references in mod parameter_vr {
        /// Which plant model runs: transfer_function, linearized or nonlinear
        enumeration model: MODEL = 51, "model", start MODEL_TRANSFER_FUNCTION, Fixed, items("PlantModel", &MODEL_ITEMS);
        /// Cavitation model of the films (physics models)
        enumeration cavitation: CAVITATION = 52, "cavitation", start 1, Fixed, items("Cavitation", &CAVITATION_ITEMS);
        /// Film grid nodes around the circumference (physics models)
        integer grid_n_theta: GRID_N_THETA = 53, "grid.n_theta", start RotorSystem::paper().options.n_theta as i32, Fixed, range(8, 1440);
        /// Film grid nodes along the bearing, ends included (physics models)
        integer grid_n_z: GRID_N_Z = 54, "grid.n_z", start RotorSystem::paper().options.n_z as i32, Fixed, range(3, 401);
        /// Relative PSOR convergence tolerance of the film pressure
        real grid_tolerance: GRID_TOLERANCE = 55, "grid.tolerance", unit "1", start RotorSystem::paper().options.tolerance, Fixed, range(1e-14, 1e-2);
        /// Largest internal integration step of the nonlinear model
        real max_internal_step_s: NONLINEAR_MAX_STEP = 56, "nonlinear.max_internal_step", unit "s", start 1e-4, Fixed, range(1e-7, 1e-2);
        /// Journal diameter D (Table 1: 60 mm)
        real bearing_diameter_m: BEARING_DIAMETER = 60, "bearing.diameter", unit "m", start Bearing::TABLE1.diameter_m, Fixed, range(1e-4, 10.0);
        /// Bearing length L (Table 1: 60 mm)
        real bearing_length_m: BEARING_LENGTH = 61, "bearing.length", unit "m", start Bearing::TABLE1.length_m, Fixed, range(1e-4, 10.0);
        /// Radial clearance C (Table 1: 0.1 mm)
        real radial_clearance_m: RADIAL_CLEARANCE = 62, "bearing.radial_clearance", unit "m", start Bearing::TABLE1.radial_clearance_m, Fixed, range(1e-7, 1e-2);
        /// MRF viscosity without field eta0 (Table 1: MRF-132DG, 0.11 Pa s)
        real viscosity_pa_s: VISCOSITY = 63, "fluid.viscosity", unit "Pa.s", start Bearing::TABLE1.viscosity_pa_s, Fixed, range(1e-6, 1e3);
        /// Keep the zero-field yield stress of eq. 10 as printed (about 1 kPa at B = 0) instead of removing it
        boolean zero_field_literal: ZERO_FIELD_LITERAL = 64, "fluid.zero_field_literal", start false, Fixed;
        /// First-order response time of the fluid's yield stress to the field (0: instantaneous; MRFs: a few ms)
        real fluid_response_time_s: FLUID_RESPONSE_TIME = 65, "fluid.response_time", unit "s", start 0.0, Fixed, range(0.0, 100.0);
        /// Flux density in the loaded half per coil ampere (the paper: 25 mT/A)
        real tesla_per_ampere: COIL_FLUX_PER_CURRENT = 66, "coil.flux_per_current", unit "T/A", start CoilField::default().tesla_per_ampere, Fixed, range(0.0, 10.0);
        /// Electrical time constant L/R of the coil (0: the current sets the field at once)
        real coil_time_constant_s: COIL_TIME_CONSTANT = 67, "coil.time_constant", unit "s", start 0.0, Fixed, range(0.0, 100.0);
        /// Shaft speed (Figure 10: 200 rpm)
        real speed_rpm: SPEED = 68, "speed", unit "rpm", start RotorSystem::paper().speed_rpm, Fixed, range(1e-3, 1e5);
        /// Shaft length (Table 2: 0.9 m)
        real shaft_length_m: SHAFT_LENGTH = 70, "rotor.shaft_length", unit "m", start Rotor::TABLE2.shaft_length_m, Fixed, range(1e-3, 100.0);
        /// Shaft diameter (assumed equal to the journal diameter)
        real shaft_diameter_m: SHAFT_DIAMETER = 71, "rotor.shaft_diameter", unit "m", start Rotor::TABLE2.shaft_diameter_m, Fixed, range(1e-4, 10.0);
        /// Disk diameter (Table 2: 0.5 m)
        real disk_diameter_m: DISK_DIAMETER = 72, "rotor.disk_diameter", unit "m", start Rotor::TABLE2.disk_diameter_m, Fixed, range(1e-4, 100.0);
        /// Disk thickness (Table 2: 0.05 m)
        real disk_thickness_m: DISK_THICKNESS = 73, "rotor.disk_thickness", unit "m", start Rotor::TABLE2.disk_thickness_m, Fixed, range(1e-4, 100.0);
        /// Density of shaft and disk (Table 2: 7800 kg/m3)
        real density_kg_per_m3: DENSITY = 74, "rotor.density", unit "kg/m3", start Rotor::TABLE2.density_kg_per_m3, Fixed, range(1.0, 1e5);
        /// Distance between the bearing centres (assumed: bearings at the shaft ends, 0.84 m)
        real bearing_span_m: BEARING_SPAN = 75, "rotor.bearing_span", unit "m", start Rotor::TABLE2.bearing_span_m, Fixed, range(1e-3, 100.0);
        /// Mass unbalance of the disk m_u e (nonlinear model)
        real unbalance_kg_m: UNBALANCE = 76, "rotor.unbalance", unit "kg.m", start 0.0, Fixed, range(0.0, 1e3);
        /// Gravitational acceleration, acting along -y
        real gravity_m_per_s2: GRAVITY = 77, "gravity", unit "m/s2", start STANDARD_GRAVITY, Fixed, range(0.0, 1e3);
    }
}

/// Items of the `model` enumeration.
pub const MODEL_TRANSFER_FUNCTION: i32 = 1;
pub const MODEL_LINEARIZED: i32 = 2;
pub const MODEL_NONLINEAR: i32 = 3;

static MODEL_ITEMS: [EnumItem; 3] = [
    EnumItem {
        name: "transfer_function",
        value: MODEL_TRANSFER_FUNCTION,
        description: "The paper's identified G1 G2 (eqs. 19-20); signals are deviations",
    },
    EnumItem {
        name: "linearized",
        value: MODEL_LINEARIZED,
        description:
            "Rigid rotor on two MRF bearings, coefficients at the static equilibrium (eq. 18)",
    },
    EnumItem {
        name: "nonlinear",
        value: MODEL_NONLINEAR,
        description: "Rigid rotor on two MRF bearings, films re-solved during the step",
    },
];

static CAVITATION_ITEMS: [EnumItem; 2] = [
    EnumItem {
        name: "reynolds",
        value: 1,
        description: "Swift-Stieber: p >= 0 with flow continuity (projected SOR)",
    },
    EnumItem {
        name: "half_sommerfeld",
        value: 2,
        description: "Solve, then clip negative pressures",
    },
];

const METRE: Unit = Unit::new("m", 0, 1, 0, 0, 1.0).displayed_as(&[DisplayUnit {
    name: "mm",
    factor: 1e3,
}]);
const MILLITESLA: Unit = Unit::new("mT", 1, 0, -2, -1, 1e-3).displayed_as(&[DisplayUnit {
    name: "T",
    factor: 1e-3,
}]);
const TESLA_PER_AMPERE: Unit = Unit::new("T/A", 1, 0, -2, -2, 1.0);
const PASCAL_SECOND: Unit = Unit::new("Pa.s", 1, -1, -1, 0, 1.0);
const RPM: Unit = Unit::new("rpm", 0, 0, -1, 0, std::f64::consts::PI / 30.0);
const KG_PER_M3: Unit = Unit::new("kg/m3", 1, -3, 0, 0, 1.0);
const KG_M: Unit = Unit::new("kg.m", 1, 1, 0, 0, 1.0);
const M_PER_S2: Unit = Unit::new("m/s2", 0, 1, -2, 0, 1.0);

/// Highest power of s a coefficient parameter exists for.
pub const MAX_DEGREE: usize = 8;

/// The continuous states of Model Exchange: as many as the largest model has
/// (transfer_function: deg G1 + deg G2 <= 16; linearized: 8 + 2 lags). A
/// model with fewer leaves the rest at 0 with derivative 0.
pub const MAX_STATES: usize = 2 * MAX_DEGREE;

/// The event indicator: a journal whose eccentricity ratio reaches this
/// touches its bearing (the film solver's own limit is 0.995).
pub const CONTACT_ECCENTRICITY: f64 = 0.99;

const PER_SECOND: Unit = Unit::new("1/s", 0, 0, -1, 0, 1.0);
const UM_PER_S: Unit = Unit::new("um/s", 0, 1, -1, 0, 1e-6);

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

/// What the static equilibrium of the physics models, and so the initial
/// journal positions, eccentricity and film thickness, depend on (the union
/// over the models: in transfer_function they are 0). Declared once, here;
/// the lags, the unbalance, the span (the disk is centred) and the internal
/// step do not move the equilibrium.
const EQUILIBRIUM_KNOWNS: &[u32] = &[
    vr::COIL_CURRENT,
    vr::EXTERNAL_LOAD,
    vr::MODEL,
    vr::CAVITATION,
    vr::GRID_N_THETA,
    vr::GRID_N_Z,
    vr::GRID_TOLERANCE,
    vr::BEARING_DIAMETER,
    vr::BEARING_LENGTH,
    vr::RADIAL_CLEARANCE,
    vr::VISCOSITY,
    vr::ZERO_FIELD_LITERAL,
    vr::COIL_FLUX_PER_CURRENT,
    vr::SPEED,
    vr::SHAFT_LENGTH,
    vr::SHAFT_DIAMETER,
    vr::DISK_DIAMETER,
    vr::DISK_THICKNESS,
    vr::DENSITY,
    vr::GRAVITY,
];

/// d der(state[k]) / d input at initialization: transfer_function's inputs
/// are deviations and its states start at 0, so der(z) = b_current i there;
/// the physics models are built about the inputs as they are, so their
/// derivatives stay 0 when an input moves.
fn initial_derivative_partial(p: &dyn PlantModel, k: usize, input: u32) -> f64 {
    if input != vr::COIL_CURRENT || p.model() != MODEL_TRANSFER_FUNCTION {
        return 0.0;
    }
    match p.linear_form() {
        Ok(form) if k < form.b_current.len() => form.b_current[k] / form.scales()[k],
        _ => 0.0,
    }
}

/// What the state derivatives at initialization depend on: the states start
/// at 0 (deviations from the operating point the models are built about),
/// so transfer_function's derivative is B coil_current / scale (its inputs
/// are deviations; the scales come from G1 and G2), the linearized model's
/// is 0, and the nonlinear model's is the residual of its equilibrium's
/// Newton solve (of order 1e-4 of a scaled state per second), which
/// depends on what the equilibrium does, plus the unbalance's force.
fn initial_derivative_knowns() -> Vec<u32> {
    let mut knowns = vec![vr::COIL_CURRENT, vr::MODEL];
    for p in &POLYNOMIALS {
        knowns.extend((0..=MAX_DEGREE as u32).map(|k| p.base + k));
    }
    knowns.extend(
        EQUILIBRIUM_KNOWNS
            .iter()
            .filter(|k| !knowns.contains(k))
            .collect::<Vec<_>>(),
    );
    // The disk's unbalance pushes at t = 0 already; the span sets the
    // angles' inertia the residual moments act on.
    knowns.extend([vr::UNBALANCE, vr::BEARING_SPAN]);
    knowns
}

fn coefficients(values: &Values, p: &Polynomial) -> Vec<f64> {
    (0..=MAX_DEGREE)
        .map(|k| values.real(p.base + k as u32))
        .collect()
}

const DOCUMENTATION: &str = "\
<h2>Models</h2>
<p>The active journal bearing lubricated with magnetorheological fluid of
<em>Research on control strategy of an active magnetorheological fluid bearing based on improved gray wolf optimization approach</em>.
The fixed parameter <code>model</code> selects one of three models.</p>
<h3>transfer_function (default)</h3>
<p>The transfer functions the paper identified from its COMSOL model:
coil current &rarr; G1(s) (eq. 19) &rarr; film force &rarr; G2(s) (eq. 20) &rarr; rotor Y displacement.</p>
<pre>G1(s) = (1265 s + 43.54) / (s^2 + 1.615 s + 0.05389)            [N/A]
G2(s) = (36.73 s + 1.815) / (4.1 s^4 + 3646 s^3 + 818200 s^2 + 5442 s + 58.55)   [um/N]</pre>
<p>All signals are deviations from the operating point at which the model was identified; the plant starts at rest.
Each communication step is integrated exactly for a coil current held constant over the step (matrix exponential of the
6-state series system, cached per step size), so any step size gives the exact sampled response.
A change of <code>external_load</code> from its value at initialization enters G2 as a downward force:
rotor_y = G2 (G1 coil_current - (external_load - external_load_0)).
The identified model has one displacement and no film: <code>x1 = x2 = 0</code>, <code>y1 = y2 = rotor_y</code> (deviations),
<code>eccentricity_ratio</code> and <code>min_film_thickness</code> read 0 (not modelled), <code>flux_density</code> is
<code>coil.flux_per_current</code> times the coil current.</p>
<p>Another identified model can be loaded through the parameters <code>G1.num.sK</code>, <code>G1.den.sK</code>,
<code>G2.num.sK</code>, <code>G2.den.sK</code>: the coefficient of s^K, K = 0..8. A polynomial's degree is that of its
highest non-zero coefficient. Both transfer functions must be strictly proper (numerator degree below denominator degree)
and have a non-zero denominator; this is checked at fmi2ExitInitializationMode. Unstable denominators are accepted:
an open-loop unstable plant is a legitimate control problem.</p>
<h3>linearized and nonlinear</h3>
<p>The rigid rotor of Table 2 (shaft, centred disk, steel) on two identical MRF journal bearings of Table 1 (eqs. 12-18).
Frame: x horizontal, y vertical up, z along the shaft towards the drive end, the shaft turning counter-clockwise seen from
the drive end; bearing 1 at z = -span/2, bearing 2 at +span/2. Gravity and <code>external_load</code> (downwards, at the disk)
load the rotor; each bearing carries half of (m g + W). The coil current sets the flux density in the loaded (lower)
half of both films (<code>coil.flux_per_current</code>, the paper's 25 mT/A), through the coil's first-order lag
(<code>coil.time_constant</code>) and the fluid's (<code>fluid.response_time</code>); 0 removes a lag. The MRF-132DG law
(eqs. 9-11) turns the field into a yield stress and a Bingham viscosity eta0 + tau0 / (U/h); by default the
zero-field yield stress of eq. 10 is removed so that no field is the Newtonian film (<code>fluid.zero_field_literal</code>
keeps eq. 10 as printed).</p>
<p><code>linearized</code>: at fmi2ExitInitializationMode the static equilibrium for the inputs' values at that moment is
solved (Newton on the finite-length Reynolds film), and the stiffness and damping coefficients K = -dF/dq,
C = -dF/dq_dot and the field sensitivity dF/dB are taken there by central differences; the linear system
(eq. 18 plus the lags) is integrated exactly over each step for a held (or, with fmi2SetRealInputDerivatives, ramping)
current and load. The yield stress depends on |B|, so at 0 A the field sensitivity is the one-sided one of a
positive current: the linear model then pushes the rotor down for a negative current, which the film cannot do
(the nonlinear model lifts it for either sign). Linearize about a bias current to control both ways.</p>
<p><code>nonlinear</code>: the rotor starts at rest in the same equilibrium; within each communication step the films are
re-solved at every internal step of at most <code>nonlinear.max_internal_step</code> (the two-stage Rosenbrock method ROS2,
second order and L-stable, with the film-force derivatives as Jacobian, refreshed as the journals move; PSOR warm-started from the last film). A disk
unbalance (<code>rotor.unbalance</code>, rotating with the shaft from phase 0 at t = 0) excites a 1x orbit.
A journal reaching eccentricity ratio 0.995 is an error: the rotor touches the bearing.</p>
<p>Outputs of the physics models: <code>x1 y1 x2 y2</code> are the journal centres in their bearings [um] (absolute,
y up); <code>rotor_y</code> is the change of the rotor centre's height since initialization [um] and
<code>film_force</code> the change of the total vertical film force [N], so that they mean what they mean in
<code>transfer_function</code>; <code>eccentricity_ratio</code> and <code>min_film_thickness</code> are those of the
more eccentric journal; <code>flux_density</code> is the field acting in the films [mT].
Cost on the default 60 x 11 grid: initialization about 10 ms (equilibrium and coefficients), about 0.1 ms per internal step of the nonlinear model.</p>
<h3>Dependencies (ModelStructure)</h3>
<p><code>model</code> is a fixed parameter, so the model description holds for every model: it declares the union.
Between steps <code>flux_density</code> follows <code>coil_current</code> at once in transfer_function and linearized
(without lags), and so does <code>film_force</code> in linearized (the field's force at a held position); the nonlinear
model's outputs hold the values of the last step. No other output has direct feedthrough. In Initialization Mode
the outputs are computed from the inputs and parameters as they are (the operating point is built when an output is
read and reused at fmi2ExitInitializationMode): rotor_y and film_force are 0 by definition; the journal positions,
eccentricity and film thickness are those of the static equilibrium (physics models) and depend on the current, the
load, the model, the grid and every parameter of the bearing, fluid, coil, speed and rotor mass.
fmi2GetDirectionalDerivative gives these partials with respect to the inputs: between steps the direct gains above,
in Initialization Mode the static sensitivity of the equilibrium (x = -A^-1 b of the linear rotor).</p>";

pub struct PlantFmu {
    /// The model `model` selects, once built (in Initialization Mode or at its exit).
    plant: Option<Box<dyn PlantModel>>,
    /// Coil current [A] and external load [N] at initialization: the
    /// operating point the models are built about (kept in FMU states).
    operating_point: (f64, f64),
    /// d coil_current / dt [A/s] over the next step (fmi2SetRealInputDerivatives).
    current_rate: f64,
    /// d external_load / dt [N/s] over the next step.
    load_rate: f64,
    interface: Interface,
    /// Model Exchange: the built model's equations and state scales.
    exchange: Option<Exchange>,
    /// The declared states beyond the selected model's: derivative 0, kept
    /// as the solver sets them (a solver's Jacobian perturbs them too).
    unused_states: [f64; MAX_STATES],
    /// Model Exchange: the time of the last derivative evaluation (the
    /// nonlinear model's unbalance turns with it).
    time_s: f64,
    /// Model Exchange: the model's states as the solver last set them.
    states_set: Option<Vec<f64>>,
}

/// A model under Model Exchange: state[k] = z_k / scales[k].
struct Exchange {
    /// The linear models' equations (exact partials); None: nonlinear
    /// (derivatives from the model, partials by differences).
    form: Option<LinearForm>,
    scales: Vec<f64>,
}

impl PlantFmu {
    fn write_outputs(&self, values: &mut Values, current_a: f64) {
        if let Some(p) = &self.plant {
            p.write_outputs(values, current_a);
        }
    }

    /// The equations of the model just built, for Model Exchange.
    /// Co-Simulation builds them only when a state is read.
    fn prepare_exchange(&mut self) {
        self.exchange = None;
        if self.interface == Interface::ModelExchange {
            if let Some(p) = self.plant.as_mut() {
                p.prepare_for_model_exchange();
            }
            self.build_exchange();
        }
    }

    fn build_exchange(&mut self) {
        if let Some(p) = &self.plant {
            self.exchange = Some(Exchange {
                form: p.linear_form().ok(),
                scales: p.me_scales(),
            });
        }
    }

    /// dz/dt of `p` for the inputs in `values`, into `dz` (as many values as
    /// the model has states; at most MAX_STATES).
    fn model_derivatives(
        p: &mut dyn PlantModel,
        form: Option<&LinearForm>,
        values: &Values,
        time_s: f64,
    ) -> Result<[f64; MAX_STATES], String> {
        let mut dz = [0.0; MAX_STATES];
        let (i, w) = (
            values.real(vr::COIL_CURRENT),
            values.real(vr::EXTERNAL_LOAD),
        );
        let mut z = [0.0; MAX_STATES];
        let n = p.write_me_state(&mut z);
        match form {
            Some(f) => f.derivatives(&z[..n], i, w, &mut dz[..n]),
            None => p.me_derivatives(i, w, time_s, &mut dz[..n])?,
        }
        Ok(dz)
    }

    fn exchange(&self) -> Result<(&dyn PlantModel, &Exchange), String> {
        match (&self.plant, &self.exchange) {
            (Some(p), Some(e)) => Ok((p.as_ref(), e)),
            _ => Err("the plant is not initialized for Model Exchange".into()),
        }
    }

    /// d output / d state[state] (the scaled state) by central differences
    /// of the outputs: exact to rounding where the output is linear in the
    /// states, as every output but the eccentricity and the film thickness is.
    fn output_state_partial(&self, values: &Values, output: u32, state: usize) -> f64 {
        let Ok((p, e)) = self.exchange() else {
            return 0.0;
        };
        let z = p.me_state();
        if state >= z.len() {
            return 0.0;
        }
        let h = 1e-6 * e.scales[state];
        let current = values.real(vr::COIL_CURRENT);
        let at = |dz: f64| {
            let mut moved = p.boxed_clone();
            let mut zk = z.clone();
            zk[state] += dz;
            let mut out = values.clone();
            match moved
                .set_me_state(&zk)
                .and_then(|()| moved.me_refresh(current))
            {
                Ok(()) => {
                    moved.write_outputs(&mut out, current);
                    out.real(output)
                }
                Err(_) => f64::NAN,
            }
        };
        (at(h) - at(-h)) / (2.0 * h) * e.scales[state]
    }

    /// d der(state[k]) / d known: the linear form, scaled; for the
    /// nonlinear model central differences of its derivatives (each a film
    /// solve) on a copy.
    fn derivative_partial(&self, values: &Values, k: usize, known: u32) -> f64 {
        let Ok((p, e)) = self.exchange() else {
            return 0.0;
        };
        let n = e.scales.len();
        if k >= n {
            return 0.0;
        }
        let state = (vr::STATE..vr::STATE + n as u32)
            .contains(&known)
            .then(|| (known - vr::STATE) as usize);
        if let Some(form) = &e.form {
            let column = match (known, state) {
                (_, Some(j)) => return form.a[(k, j)] * e.scales[j] / e.scales[k],
                (vr::COIL_CURRENT, _) => form.b_current[k],
                (vr::EXTERNAL_LOAD, _) => form.b_load[k],
                _ => 0.0,
            };
            return column / e.scales[k];
        }
        // In the scaled state, or in the input's own unit (1 A, 1 N).
        let (h, input_scale) = match (known, state) {
            (_, Some(j)) => (1e-6, e.scales[j]),
            (vr::COIL_CURRENT, _) => (1e-6, 1.0),
            (vr::EXTERNAL_LOAD, _) => (1e-3, 1.0),
            _ => return 0.0,
        };
        let z = p.me_state();
        let at = |delta: f64| -> f64 {
            let mut moved = p.boxed_clone();
            let mut inputs = values.clone();
            let mut zk = z.clone();
            match state {
                Some(j) => zk[j] += delta * input_scale,
                None => inputs.set_real(known, values.real(known) + delta),
            }
            moved
                .set_me_state(&zk)
                .and_then(|()| Self::model_derivatives(moved.as_mut(), None, &inputs, self.time_s))
                .map_or(f64::NAN, |dz| dz[k] / e.scales[k])
        };
        (at(h) - at(-h)) / (2.0 * h)
    }
}

/// The event indicator: how far the more eccentric journal is from contact.
fn contact_margin(values: &Values) -> f64 {
    CONTACT_ECCENTRICITY - values.real(vr::ECCENTRICITY_RATIO)
}

impl Model for PlantFmu {
    fn description() -> ModelDescription {
        let mut variables = vec![
            Variable::real_input(vr::COIL_CURRENT, "coil_current", "A", 0.0, "Coil current (transfer_function: deviation from the operating point)"),
            Variable::real_output(vr::ROTOR_Y, "rotor_y", "um", "Rotor Y displacement, deviation from the initial operating point (transfer_function: G2 G1 coil_current)"),
            Variable::real_output(vr::FILM_FORCE, "film_force", "N", "Vertical hydrodynamic film force, deviation from the initial operating point (transfer_function: G1 coil_current)")
                .depends_on(&[vr::COIL_CURRENT]),
            Variable::real_input(vr::EXTERNAL_LOAD, "external_load", "N", 1000.0, "External downward load W on the disk (the paper: 1000 N); its value at initialization is the operating point"),
            Variable::real_output(vr::X1, "x1", "um", "Journal centre x in bearing 1 (horizontal)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
            Variable::real_output(vr::Y1, "y1", "um", "Journal centre y in bearing 1 (vertical, up)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
            Variable::real_output(vr::X2, "x2", "um", "Journal centre x in bearing 2 (horizontal)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
            Variable::real_output(vr::Y2, "y2", "um", "Journal centre y in bearing 2 (vertical, up)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
            Variable::real_output(vr::ECCENTRICITY_RATIO, "eccentricity_ratio", "1", "Eccentricity ratio of the more eccentric journal (0 in transfer_function: not modelled)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
            Variable::real_output(vr::MIN_FILM_THICKNESS, "min_film_thickness", "um", "Minimum film thickness of the more eccentric journal (0 in transfer_function: not modelled)")
                .initial_depends_on(EQUILIBRIUM_KNOWNS),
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
        variables.push(
            Variable::real_output(
                vr::FLUX_DENSITY,
                "flux_density",
                "mT",
                "Flux density acting in the loaded half of the films",
            )
            .depends_on(&[vr::COIL_CURRENT])
            .initial_depends_on(&[
                vr::COIL_CURRENT,
                vr::MODEL,
                vr::COIL_FLUX_PER_CURRENT,
            ]),
        );
        let states: Vec<u32> = (0..MAX_STATES as u32).map(|k| vr::STATE + k).collect();
        variables.push(
            Variable::real_output(vr::ROTOR_Y_RATE, "rotor_y_rate", "um/s", "Rotor Y velocity d rotor_y / dt (no direct feedthrough from the coil current): the measurement rate of a continuous PID")
                .depends_on(&[vr::EXTERNAL_LOAD]),
        );
        variables.push(
            Variable::event_indicator(vr::CONTACT_MARGIN, "contact_margin", "1", "Event indicator of Model Exchange: 0.99 minus eccentricity_ratio; it crosses zero when a journal reaches the bearing wall, where the models end")
                .depends_on(&states),
        );
        variables.extend(PlantParameters::variables());
        for k in 0..MAX_STATES as u32 {
            variables.push(Variable::continuous_state(
                vr::STATE + k,
                &format!("state[{}]", k + 1),
                "1",
                &format!("Model Exchange state {} of the selected model, divided by its scale (see the documentation)", k + 1),
            ));
        }
        for k in 0..MAX_STATES as u32 {
            let mut inputs = states.clone();
            inputs.extend([vr::COIL_CURRENT, vr::EXTERNAL_LOAD]);
            variables.push(
                Variable::state_derivative(
                    vr::STATE_DERIVATIVE + k,
                    &format!("der(state[{}])", k + 1),
                    "1/s",
                    vr::STATE + k,
                    &format!("Time derivative of state[{}]", k + 1),
                )
                .depends_on(&inputs)
                .initial_depends_on(&initial_derivative_knowns()),
            );
        }
        variables.push(Variable::independent_time(vr::TIME));
        // Model Exchange: the outputs are functions of the states too.
        for v in variables
            .iter_mut()
            .filter(|v| v.causality == fmi2_export::model_description::Causality::Output)
        {
            v.depends_on.extend(&states);
        }
        ModelDescription {
            model_name: "MRF bearing plant (identified model eqs. 19-20, or the rotor on two MRF bearings)".into(),
            model_identifier: "MrfBearingPlant".into(),
            description: "Active MRF journal bearing and rotor: coil current -> film force -> rotor displacement".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            units: vec![
                units::AMPERE, units::NEWTON, units::MICROMETRE, units::SECOND, units::COEFFICIENT, units::ONE,
                PER_SECOND, UM_PER_S, METRE, MILLITESLA, TESLA_PER_AMPERE, PASCAL_SECOND, RPM, KG_PER_M3, KG_M, M_PER_S2,
            ],
            variables,
            default_experiment: DefaultExperiment { start_time_s: 0.0, stop_time_s: 5.0, step_size_s: 1e-4 },
            capabilities: Capabilities {
                model_exchange: true,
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
            operating_point: (0.0, 0.0),
            current_rate: 0.0,
            load_rate: 0.0,
            interface: Interface::CoSimulation,
            exchange: None,
            unused_states: [0.0; MAX_STATES],
            time_s: 0.0,
            states_set: None,
        }
    }

    fn initial_outputs(&mut self, values: &mut Values) -> Result<(), String> {
        self.plant = Some(match self.interface {
            // The equilibrium solved as tightly as the films will be.
            Interface::ModelExchange if values.integer(vr::MODEL) == MODEL_NONLINEAR => {
                let mut tight = values.clone();
                let tolerance = values.real(vr::GRID_TOLERANCE);
                tight.set_real(
                    vr::GRID_TOLERANCE,
                    tolerance.min(physics::MODEL_EXCHANGE_FILM_TOLERANCE),
                );
                plant_model::build(&tight)?
            }
            _ => plant_model::build(values)?,
        });
        self.operating_point = (
            values.real(vr::COIL_CURRENT),
            values.real(vr::EXTERNAL_LOAD),
        );
        self.prepare_exchange();
        self.states_set = None;
        self.write_outputs(values, values.real(vr::COIL_CURRENT));
        Ok(())
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        _start_time_s: f64,
        prepared: bool,
    ) -> Result<(), String> {
        if !(prepared && self.plant.is_some()) {
            self.initial_outputs(values)?;
        }
        Ok(())
    }

    fn save_state(&self) -> Vec<f64> {
        PlantMemory {
            input_rates: [self.current_rate, self.load_rate],
            model: self.plant.as_ref().map(|p| SavedModel {
                model: p.model(),
                operating_point: self.operating_point,
                state: p.save(),
            }),
        }
        .to_numbers()
    }

    fn restore_state(values: &Values, saved: &[f64]) -> Result<Self, String> {
        let memory = PlantMemory::from_numbers(saved)?;
        let [current_rate, load_rate] = memory.input_rates;
        let (plant, operating_point) = match &memory.model {
            None => (None, (0.0, 0.0)),
            Some(m) => (Some(m.rebuild(values)?), m.operating_point),
        };
        Ok(Self {
            plant,
            operating_point,
            current_rate,
            load_rate,
            interface: Interface::CoSimulation,
            exchange: None,
            unused_states: [0.0; MAX_STATES],
            time_s: 0.0,
            states_set: None,
        })
    }

    fn set_interface(&mut self, interface: Interface) {
        self.interface = interface;
        self.prepare_exchange();
    }

    fn continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(&self.unused_states[..x.len()]);
        if let Ok((p, e)) = self.exchange() {
            for ((xk, z), s) in x.iter_mut().zip(p.me_state()).zip(&e.scales) {
                *xk = z / s;
            }
        }
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), String> {
        let (Some(p), Some(e)) = (self.plant.as_mut(), &self.exchange) else {
            return Err("the plant is not initialized for Model Exchange".into());
        };
        let n = e.scales.len();
        self.unused_states = [0.0; MAX_STATES];
        self.unused_states[n..x.len()].copy_from_slice(&x[n..]);
        // The model's states as they are (a solver setting every state when
        // only others moved): nothing to do, so the nonlinear model keeps
        // its films and its right-hand side stays a function of the state.
        if self.states_set.as_deref() == Some(&x[..n]) {
            return Ok(());
        }
        // In place: a solver sets the states before every evaluation.
        let set = self.states_set.get_or_insert_with(Vec::new);
        set.clear();
        set.extend_from_slice(&x[..n]);
        let mut z = [0.0; MAX_STATES];
        for ((zk, x), s) in z.iter_mut().zip(x).zip(&e.scales) {
            *zk = x * s;
        }
        p.set_me_state(&z[..n])
    }

    fn derivatives(&mut self, values: &Values, time_s: f64, dx: &mut [f64]) -> Result<(), String> {
        self.time_s = time_s;
        let (Some(p), Some(e)) = (self.plant.as_mut(), &self.exchange) else {
            return Err("the plant is not initialized for Model Exchange".into());
        };
        // Under Co-Simulation (a state derivative read) the nonlinear model
        // works on a copy: its own steps must not see the films moved.
        let dz = match (self.interface, &e.form) {
            (Interface::CoSimulation, None) => {
                let mut copy = p.boxed_clone();
                Self::model_derivatives(copy.as_mut(), None, values, time_s)?
            }
            _ => Self::model_derivatives(p.as_mut(), e.form.as_ref(), values, time_s)?,
        };
        dx.fill(0.0);
        for ((d, dzk), s) in dx.iter_mut().zip(dz).zip(&e.scales) {
            *d = dzk / s;
        }
        Ok(())
    }

    /// A journal touching its bearing: CONTACT_ECCENTRICITY minus the
    /// eccentricity ratio of the more eccentric journal (transfer_function:
    /// not modelled, never crosses).
    fn event_indicators(
        &mut self,
        values: &Values,
        _time_s: f64,
        z: &mut [f64],
    ) -> Result<(), String> {
        z.fill(contact_margin(values));
        Ok(())
    }

    fn event_update(&mut self, values: &mut Values, time_s: f64) -> Option<String> {
        let eps = values.real(vr::ECCENTRICITY_RATIO);
        (eps >= CONTACT_ECCENTRICITY).then(|| {
            format!(
                "a journal reached eccentricity ratio {eps:.4} at t = {time_s} s (contact at {CONTACT_ECCENTRICITY}): the rotor touches the bearing, and the models do not hold beyond"
            )
        })
    }

    fn update_locals(&mut self, values: &mut Values, time_s: f64) -> Result<(), String> {
        let mut x = [0.0; MAX_STATES];
        let mut dx = [0.0; MAX_STATES];
        if self.exchange.is_none() {
            self.build_exchange();
        }
        if self.exchange.is_some() {
            self.continuous_states(&mut x);
            self.derivatives(values, time_s, &mut dx)?;
        }
        for k in 0..MAX_STATES {
            values.set_real(vr::STATE + k as u32, x[k]);
            values.set_real(vr::STATE_DERIVATIVE + k as u32, dx[k]);
        }
        values.set_real(vr::CONTACT_MARGIN, contact_margin(values));
        Ok(())
    }

    /// The partials the description declares: between steps the direct
    /// feedthrough, in Initialization Mode the static sensitivity of the
    /// equilibrium; zero for every undeclared pair.
    fn partial_derivative(
        &self,
        values: &Values,
        output: u32,
        input: u32,
        initializing: bool,
    ) -> f64 {
        let state = |r: u32, base: u32| (base..base + MAX_STATES as u32).contains(&r);
        match (&self.plant, initializing) {
            (None, _) => 0.0,
            (Some(_), false) if state(output, vr::STATE_DERIVATIVE) => {
                self.derivative_partial(values, (output - vr::STATE_DERIVATIVE) as usize, input)
            }
            (Some(_), false) if state(input, vr::STATE) => {
                self.output_state_partial(values, output, (input - vr::STATE) as usize)
            }
            (Some(p), false) => p.direct_partial(values, output, input),
            // At initialization the states are at rest (0) whatever the
            // knowns; their derivatives move only in transfer_function.
            (Some(_), true) if state(output, vr::STATE) => 0.0,
            (Some(p), true) if state(output, vr::STATE_DERIVATIVE) => initial_derivative_partial(
                p.as_ref(),
                (output - vr::STATE_DERIVATIVE) as usize,
                input,
            ),
            (Some(p), true) => p.initial_partial(values, output, input),
        }
    }

    /// First derivatives from the model (0 where it does not know them);
    /// higher orders are not declared.
    fn output_derivative(&self, values: &Values, output: u32, order: u32) -> f64 {
        match &self.plant {
            Some(p) if order == 1 => p.output_rate(values, output, self.current_rate),
            _ => 0.0,
        }
    }

    /// The coil current or the load moves linearly over the next step at
    /// this rate (first-order hold, integrated exactly by the linear models);
    /// it applies to one step.
    fn set_input_derivative(&mut self, input: u32, _order: u32, value: f64) -> Result<(), String> {
        match input {
            vr::COIL_CURRENT => self.current_rate = value,
            vr::EXTERNAL_LOAD => self.load_rate = value,
            _ => {
                return Err(format!(
                    "value reference {input} is not an input of the plant"
                ))
            }
        }
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) {
        let current = values.real(vr::COIL_CURRENT);
        if let (Interface::ModelExchange, Some(p)) = (self.interface, self.plant.as_mut()) {
            // Model Exchange: the films at the solver's state (nonlinear).
            // A failure (a journal at contact) shows in fmi2GetDerivatives.
            let _ = p.me_refresh(current);
        }
        // After a set: the direct feedthrough of the coil current.
        self.write_outputs(values, current);
    }

    fn do_step(&mut self, values: &mut Values, _time_s: f64, step_s: f64) -> Result<(), String> {
        let current = values.real(vr::COIL_CURRENT);
        let load = values.real(vr::EXTERNAL_LOAD);
        let (rate, load_rate) = (self.current_rate, self.load_rate);
        self.plant
            .as_mut()
            .ok_or("the plant was not initialized")?
            .step([current, rate], [load, load_rate], step_s)?;
        self.current_rate = 0.0;
        self.load_rate = 0.0;
        // A ramped current has moved on to its value at the end of the step.
        self.write_outputs(values, current + rate * step_s);
        Ok(())
    }
}

fmi2_export::export_fmu!(PlantFmu);

#[cfg(test)]
mod tests;
