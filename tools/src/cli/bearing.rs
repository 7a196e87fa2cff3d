//! `mrf-tools bearing`.

use super::prelude::*;

/// Static equilibrium and the 8 stiffness and damping coefficients of the
/// MRF journal bearing, as JSON. Frame: x horizontal, y vertical up,
/// journal turning counter-clockwise seen from the drive end; K = -dF/dq,
/// C = -dF/dq_dot of the film force on the journal. Keys: eccentricity_ratio,
/// attitude_angle_deg, min_film_thickness_um, max_pressure_mpa,
/// friction_torque_nm, power_loss_w, flux_density_mt, k_n_per_m {xx, xy, yx, yy},
/// c_n_s_per_m {xx, xy, yx, yy}.
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub bearing: BearingArgs,
    /// Static load on the bearing [N], downwards
    #[arg(long, default_value_t = 1000.0, value_parser = finite)]
    pub load: f64,
    /// Coil current [A] (25 mT/A in the loaded half)
    #[arg(long, default_value_t = 0.0, value_parser = finite)]
    pub current: f64,
}

pub fn run(
    Args {
        bearing: args,
        load,
        current,
    }: Args,
) -> Result<()> {
    use mrf_bearing::coefficients::OperatingPoint;
    let (bearing, options) = (
        args.bearing(mrf_bearing::coefficients::Bearing::TABLE1),
        args.options(),
    );
    let b = mrf_bearing::mrf::CoilField::default().flux_density_t(current);
    let op = OperatingPoint {
        speed_rpm: args.speed_rpm,
        load_n: load,
        flux_density_t: b,
        zero_field: Default::default(),
    };
    println!(
        "{}",
        mrf_tools::bearing_study::bearing_json(&bearing, &op, &options)?
    );
    Ok(())
}
