//! The rigid rotor on two MRF journal bearings (eqs. 12-18): its masses and
//! inertias from Table 2, the linear state-space model from the bearing
//! coefficients (eq. 18), and a nonlinear time-domain simulation that
//! re-solves both films as the journals move.
//!
//! Frame (the same as [`crate::coefficients`]): x horizontal, y vertical
//! up, z along the shaft towards the drive end, the shaft spinning about +z
//! (counter-clockwise seen from the drive end). Bearing 1 sits at
//! z = -span/2, bearing 2 at +span/2, the disk in the middle. Rotor
//! coordinates q = (xc, yc, theta_x, theta_y) [m, m, rad, rad]; journal
//! positions Y = (x1, y1, x2, y2) = T q with
//! x1 = xc - a theta_y, y1 = yc + a theta_x, x2 = xc + a theta_y,
//! y2 = yc - a theta_x, a = span/2 (eq. 16, with L = a).
//!
//! Equations of motion (eq. 12 written for the whole rotor, y up):
//! M q'' + omega G q' = T^T F_film(Y, Y') + F_ext, M = diag(m, m, Jt, Jt),
//! G = [[0, 0, 0, 0], [0, 0, 0, 0], [0, 0, 0, Jz], [0, 0, -Jz, 0]],
//! F_ext = (U omega^2 cos(omega t), -m g - W + U omega^2 sin(omega t), 0, 0):
//! the weight and the external load W act at the disk, as does the
//! unbalance U [kg m]. The paper's eq. 12 writes one bearing's half of this
//! symmetric system with y downwards; it uses m_r for the inertia but
//! m = m_r + m_d for the weight, whereas the whole rotor mass is used here
//! for both.

use crate::coefficients::{
    equilibrium, field_sensitivity, film_force_on, force_derivatives, force_derivatives_on,
    require_positive, Bearing, Coefficients, Equilibrium, OperatingPoint,
};
use crate::mrf::{CoilField, ZeroField};
use crate::reynolds::{FilmGrid, FilmMethod, JournalState, SolverOptions};
use nalgebra::{DMatrix, DVector, Matrix4, Vector4};
use std::f64::consts::PI;

/// Standard gravity [m/s^2].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// The most internal steps one call may take (a step far longer than the
/// internal step is a mistake, not a request to run for hours).
pub const MAX_INTERNAL_STEPS: f64 = 1e8;

/// The disk unbalance of balance quality ISO 1940 G2.5 for the Table 2 rotor
/// at 200 rpm [kg m] (Figure 10's unbalance excitation).
pub const ISO_G2_5_UNBALANCE_KG_M: f64 = 0.0115;

/// A rigid shaft with one disk in the middle, on two bearings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotor {
    pub shaft_length_m: f64,
    pub shaft_diameter_m: f64,
    pub disk_diameter_m: f64,
    pub disk_thickness_m: f64,
    pub density_kg_per_m3: f64,
    /// Distance between the two bearing centres [m].
    pub bearing_span_m: f64,
}

impl Rotor {
    /// The paper's Table 2: shaft 0.9 m, disk 0.5 m x 0.05 m, steel at
    /// 7800 kg/m^3. Two figures are not in the paper and are assumed: the
    /// shaft diameter equals the journal diameter of Table 1 (60 mm), and
    /// the bearings sit at the shaft ends, their centres half a bearing
    /// length (30 mm) in, so the span is 0.84 m.
    pub const TABLE2: Rotor = Rotor {
        shaft_length_m: 0.9,
        shaft_diameter_m: 0.060,
        disk_diameter_m: 0.5,
        disk_thickness_m: 0.05,
        density_kg_per_m3: 7800.0,
        bearing_span_m: 0.84,
    };

    pub fn shaft_mass_kg(&self) -> f64 {
        self.density_kg_per_m3 * PI * (0.5 * self.shaft_diameter_m).powi(2) * self.shaft_length_m
    }

    pub fn disk_mass_kg(&self) -> f64 {
        self.density_kg_per_m3 * PI * (0.5 * self.disk_diameter_m).powi(2) * self.disk_thickness_m
    }

    /// The shaft passes through the disk: the disk's mass is that of the
    /// full cylinder (as the paper's m = m_d + m_r), a 1 % overlap of the
    /// shaft's volume inside the disk is counted twice, as in the paper.
    pub fn mass_kg(&self) -> f64 {
        self.shaft_mass_kg() + self.disk_mass_kg()
    }

    /// Moment of inertia about a transverse axis through the centre of mass
    /// (Jx = Jy) [kg m^2]: a solid cylinder each, m (3 r^2 + l^2) / 12.
    pub fn transverse_inertia_kg_m2(&self) -> f64 {
        let cyl = |m: f64, d: f64, l: f64| m * (3.0 * (0.5 * d).powi(2) + l * l) / 12.0;
        cyl(
            self.shaft_mass_kg(),
            self.shaft_diameter_m,
            self.shaft_length_m,
        ) + cyl(
            self.disk_mass_kg(),
            self.disk_diameter_m,
            self.disk_thickness_m,
        )
    }

    /// Polar moment of inertia Jz [kg m^2], m r^2 / 2 each.
    pub fn polar_inertia_kg_m2(&self) -> f64 {
        0.5 * self.shaft_mass_kg() * (0.5 * self.shaft_diameter_m).powi(2)
            + 0.5 * self.disk_mass_kg() * (0.5 * self.disk_diameter_m).powi(2)
    }

    pub fn validate(&self) -> Result<(), String> {
        require_positive(
            "rotor ",
            &[
                ("shaft length", self.shaft_length_m),
                ("shaft diameter", self.shaft_diameter_m),
                ("disk diameter", self.disk_diameter_m),
                ("disk thickness", self.disk_thickness_m),
                ("density", self.density_kg_per_m3),
                ("bearing span", self.bearing_span_m),
            ],
        )?;
        if self.bearing_span_m > self.shaft_length_m {
            return Err(format!(
                "bearing span {} m is longer than the shaft ({} m)",
                self.bearing_span_m, self.shaft_length_m
            ));
        }
        Ok(())
    }

    /// T of eq. 16: Y = T q.
    fn journal_transform(&self) -> Matrix4<f64> {
        let a = 0.5 * self.bearing_span_m;
        Matrix4::new(
            1.0, 0.0, 0.0, -a, //
            0.0, 1.0, a, 0.0, //
            1.0, 0.0, 0.0, a, //
            0.0, 1.0, -a, 0.0,
        )
    }

    fn mass_matrix(&self) -> Matrix4<f64> {
        let (m, jt) = (self.mass_kg(), self.transverse_inertia_kg_m2());
        Matrix4::from_diagonal(&Vector4::new(m, m, jt, jt))
    }

    fn mass_inverse(&self) -> Matrix4<f64> {
        self.mass_matrix().try_inverse().expect("positive masses")
    }

    /// omega G: the gyroscopic coupling of the tilts.
    fn gyroscopic_matrix(&self, omega_rad_s: f64) -> Matrix4<f64> {
        let jz = self.polar_inertia_kg_m2() * omega_rad_s;
        let mut g = Matrix4::zeros();
        g[(2, 3)] = jz;
        g[(3, 2)] = -jz;
        g
    }
}

/// The rotor, its two identical bearings and what they run at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorSystem {
    pub rotor: Rotor,
    pub bearing: Bearing,
    pub speed_rpm: f64,
    /// External downward load on the disk W [N] (the paper: 1000 N).
    pub external_load_n: f64,
    pub coil_current_a: f64,
    pub coil: CoilField,
    pub zero_field: ZeroField,
    pub gravity_m_per_s2: f64,
    /// Mass unbalance of the disk U = m_u e [kg m] (0: none).
    pub unbalance_kg_m: f64,
    pub options: SolverOptions,
}

impl RotorSystem {
    /// Tables 1 and 2 at the paper's Figure 10 operating point: 200 rpm,
    /// W = 1000 N, no current, no unbalance; a 60 x 11 grid (against 360 x 61
    /// nodes: eccentricity 0.602 vs 0.599, kyy and cyy within 0.6 %).
    pub fn paper() -> Self {
        Self {
            rotor: Rotor::TABLE2,
            bearing: Bearing::TABLE1,
            speed_rpm: 200.0,
            external_load_n: 1000.0,
            coil_current_a: 0.0,
            coil: CoilField::default(),
            zero_field: ZeroField::Newtonian,
            gravity_m_per_s2: STANDARD_GRAVITY,
            unbalance_kg_m: 0.0,
            options: SolverOptions {
                n_theta: 60,
                n_z: 11,
                tolerance: 1e-7,
                ..SolverOptions::default()
            },
        }
    }

    pub fn omega_rad_s(&self) -> f64 {
        self.speed_rpm * 2.0 * PI / 60.0
    }

    /// The static load on each bearing, (m g + W) / 2 [N] (eq. 12).
    pub fn bearing_load_n(&self) -> f64 {
        0.5 * (self.rotor.mass_kg() * self.gravity_m_per_s2 + self.external_load_n)
    }

    /// The operating point of either bearing at flux density `flux_density_t`.
    pub fn operating_point(&self, flux_density_t: f64) -> OperatingPoint {
        OperatingPoint {
            speed_rpm: self.speed_rpm,
            load_n: self.bearing_load_n(),
            flux_density_t,
            zero_field: self.zero_field,
        }
    }

    pub fn flux_density_t(&self) -> f64 {
        self.coil.flux_density_t(self.coil_current_a)
    }

    pub fn validate(&self) -> Result<(), String> {
        self.rotor.validate()?;
        self.bearing.validate()?;
        require_positive("", &[("speed", self.speed_rpm)])?;
        if !(self.external_load_n.is_finite()
            && self.unbalance_kg_m.is_finite()
            && self.coil_current_a.is_finite()
            && self.gravity_m_per_s2.is_finite())
        {
            return Err("load, unbalance, current and gravity must be finite".into());
        }
        if self.bearing_load_n() <= 0.0 {
            return Err(format!(
                "the bearings carry {} N: weight plus external load must push down",
                self.bearing_load_n()
            ));
        }
        Ok(())
    }

    /// The static equilibrium of each (identical) bearing.
    pub fn equilibrium(&self) -> Result<Equilibrium, String> {
        self.validate()?;
        equilibrium(
            &self.bearing,
            &self.operating_point(self.flux_density_t()),
            &self.options,
        )
    }

    /// The linear model about the static equilibrium (eq. 18).
    pub fn linearize(&self) -> Result<LinearRotor, String> {
        let eq = self.equilibrium()?;
        let op = self.operating_point(self.flux_density_t());
        let coefficients = force_derivatives(&self.bearing, &op, &eq.state, &self.options)?;
        let field = field_sensitivity(&self.bearing, &op, &eq.state, &self.options)?;
        Ok(LinearRotor::new(self, eq, coefficients, field))
    }
}

/// diag(m1, m2): one bearing's 2 x 2 coefficients per journal, in (x1, y1, x2, y2).
fn block_diagonal(m1: [[f64; 2]; 2], m2: [[f64; 2]; 2]) -> Matrix4<f64> {
    let mut b = Matrix4::zeros();
    for i in 0..2 {
        for j in 0..2 {
            b[(i, j)] = m1[i][j];
            b[(i + 2, j + 2)] = m2[i][j];
        }
    }
    b
}

/// Journal states in metres, both bearings, from rotor coordinates.
fn journals(t: &Matrix4<f64>, q: &Vector4<f64>) -> Vector4<f64> {
    t * q
}

/// The linear model of eq. 18 about an equilibrium, in journal coordinates
/// Z = (dY, dY') [m, m/s], Y = (x1, y1, x2, y2), with two inputs: the flux
/// density change dB [T] in both bearings and the external load change dW
/// [N, downwards].
#[derive(Debug, Clone, PartialEq)]
pub struct LinearRotor {
    pub equilibrium: Equilibrium,
    /// Of one bearing, [N/m] and [N s/m].
    pub coefficients: Coefficients,
    /// dF/dB of one bearing at the equilibrium [N/T].
    pub field_sensitivity_n_per_t: [f64; 2],
    /// 8 x 8 system matrix A_s.
    pub a: DMatrix<f64>,
    /// 8 x 1 input for dB [T].
    pub b_flux: DVector<f64>,
    /// 8 x 1 input for dW [N].
    pub b_load: DVector<f64>,
    /// Static journal positions of both bearings [m].
    pub static_journals_m: [f64; 4],
}

impl LinearRotor {
    fn new(
        sys: &RotorSystem,
        equilibrium: Equilibrium,
        coefficients: Coefficients,
        field: [f64; 2],
    ) -> Self {
        let r = &sys.rotor;
        let t = r.journal_transform();
        let t_inv = t.try_inverse().expect("a positive span makes T invertible");
        let m_inv = r.mass_inverse();
        let (k, c) = (coefficients.stiffness, coefficients.damping);
        let (kb, cb) = (block_diagonal(k, k), block_diagonal(c, c));
        // Y'' = T M^-1 (-T^T Kb Y - (T^T Cb + omega G T^-1) Y' + ...).
        let tm = t * m_inv;
        let stiffness = -tm * t.transpose() * kb;
        let damping = -tm * (t.transpose() * cb + r.gyroscopic_matrix(sys.omega_rad_s()) * t_inv);
        let mut a = DMatrix::zeros(8, 8);
        for i in 0..4 {
            a[(i, i + 4)] = 1.0;
            for j in 0..4 {
                a[(i + 4, j)] = stiffness[(i, j)];
                a[(i + 4, j + 4)] = damping[(i, j)];
            }
        }
        let flux_force = t.transpose() * Vector4::new(field[0], field[1], field[0], field[1]);
        let load_force = Vector4::new(0.0, -1.0, 0.0, 0.0);
        let (bf, bl) = (tm * flux_force, tm * load_force);
        let mut b_flux = DVector::zeros(8);
        let mut b_load = DVector::zeros(8);
        for i in 0..4 {
            b_flux[i + 4] = bf[i];
            b_load[i + 4] = bl[i];
        }
        let c = sys.bearing.radial_clearance_m;
        let (x, y) = (equilibrium.state.x * c, equilibrium.state.y * c);
        Self {
            equilibrium,
            coefficients,
            field_sensitivity_n_per_t: field,
            a,
            b_flux,
            b_load,
            static_journals_m: [x, y, x, y],
        }
    }

    /// Eigenvalues of A_s [1/s]: all with negative real part for a stable rotor.
    pub fn eigenvalues(&self) -> Vec<nalgebra::Complex<f64>> {
        self.a.complex_eigenvalues().iter().copied().collect()
    }
}

mod nonlinear;
pub use nonlinear::{NonlinearRotor, RotorState};

#[cfg(test)]
mod tests;
