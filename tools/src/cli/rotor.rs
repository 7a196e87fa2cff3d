//! `mrf-tools rotor`.

use super::prelude::*;

/// The rigid rotor of Table 2 on two Table 1 bearings, linearized about its
/// static equilibrium (eq. 18), as JSON: masses and inertias, the load per
/// bearing, the equilibrium, one bearing's K [N/m], C [N s/m] and dF/dB
/// [N/T], the 8 x 8 matrix A_s (rows) in Z = (x1, y1, x2, y2, and their
/// rates) [m, m/s], the inputs b_flux [per T] and b_load [per N, downwards],
/// and the eigenvalues [1/s]. Frame as for `bearing`.
#[derive(Args)]
pub struct Args {
    /// External load W on the disk [N]
    #[arg(long, default_value_t = 1000.0, value_parser = finite)]
    pub load: f64,
    /// Coil current [A] (25 mT/A in the loaded half)
    #[arg(long, default_value_t = 0.0, value_parser = finite)]
    pub current: f64,
    /// Journal speed [rpm]
    #[arg(long, default_value_t = 200.0, value_parser = positive)]
    pub speed_rpm: f64,
    /// Distance between the bearing centres [m]
    #[arg(long, default_value_t = 0.84, value_parser = positive)]
    pub bearing_span: f64,
    /// Film grid nodes around the journal
    #[arg(long, default_value_t = 60)]
    pub n_theta: usize,
    /// Film grid nodes along the journal
    #[arg(long, default_value_t = 11)]
    pub n_z: usize,
}

pub fn run(
    Args {
        load,
        current,
        speed_rpm,
        bearing_span,
        n_theta,
        n_z,
    }: Args,
) -> Result<()> {
    let mut sys = mrf_bearing::rotor::RotorSystem::paper();
    sys.external_load_n = load;
    sys.coil_current_a = current;
    sys.speed_rpm = speed_rpm;
    sys.rotor.bearing_span_m = bearing_span;
    sys.options.n_theta = n_theta;
    sys.options.n_z = n_z;
    println!("{}", mrf_tools::bearing_study::rotor_json(&sys)?);
    Ok(())
}
