//! `mrf-tools orbit`.

use super::prelude::*;

/// Shaft-centre orbits of the rigid rotor (Table 2) on two Table 1
/// bearings from the nonlinear simulation (films re-solved every step),
/// for each current (the paper's Figure 10). Writes <out>/<stem>.csv
/// (current_a, time_s, x1_um, y1_um) and .png, prints a markdown table.
#[derive(Args)]
pub struct Args {
    /// Coil currents [A]
    #[arg(long, value_delimiter = ',', default_value = "0,1,2", value_parser = finite)]
    pub currents: Vec<f64>,
    /// What sets the orbit going
    #[arg(long, value_enum, value_parser = one_of::<ExcitationChoice>(), default_value_t = ExcitationChoice::Release)]
    pub excitation: ExcitationChoice,
    /// Disk unbalance [kg m] for --excitation unbalance (default: ISO G2.5 at 200 rpm)
    #[arg(long, default_value_t = mrf_bearing::rotor::ISO_G2_5_UNBALANCE_KG_M, value_parser = finite)]
    pub unbalance: f64,
    /// External load W on the disk [N]
    #[arg(long, default_value_t = 1000.0, value_parser = finite)]
    pub load: f64,
    /// Journal speed [rpm]
    #[arg(long, default_value_t = 200.0, value_parser = positive)]
    pub speed_rpm: f64,
    /// Simulated time [s]
    #[arg(long, default_value_t = 0.6, value_parser = positive)]
    pub duration: f64,
    /// Integration step [s]
    #[arg(long, default_value_t = 1e-4, value_parser = positive)]
    pub step: f64,
    /// Film grid nodes around the journal
    #[arg(long, default_value_t = 60)]
    pub n_theta: usize,
    /// Film grid nodes along the journal
    #[arg(long, default_value_t = 11)]
    pub n_z: usize,
    /// Output folder (figure10.csv and .png, or figure10_unbalance.* for
    /// --excitation unbalance)
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn run(
    Args {
        currents,
        excitation,
        unbalance,
        load,
        speed_rpm,
        duration,
        step,
        n_theta,
        n_z,
        out,
    }: Args,
) -> Result<()> {
    use mrf_tools::orbit_study::{orbits_for_currents, write_orbits, Excitation};
    writable_folder("--out", &out)?;
    let mut system = mrf_bearing::rotor::RotorSystem::paper();
    system.external_load_n = load;
    system.speed_rpm = speed_rpm;
    system.options.n_theta = n_theta;
    system.options.n_z = n_z;
    let (excitation, stem) = if excitation == ExcitationChoice::Release {
        (Excitation::Release, "figure10")
    } else {
        (
            Excitation::Unbalance {
                unbalance_kg_m: unbalance,
            },
            "figure10_unbalance",
        )
    };
    let orbits = orbits_for_currents(&system, &currents, excitation, duration, step)?;
    let table = write_orbits(&out, stem, &orbits, excitation, duration)?;
    println!("{table}");
    for o in &orbits {
        println!(
            "{} A: {} film solves ({:.1} PSOR sweeps per internal step, two film solves), {:.2} s wall time ({:.2} s per simulated second)",
            o.current_a,
            o.film_solves,
            o.film_sweeps as f64 / (duration / step).round(),
            o.wall_time_s,
            o.wall_time_s / duration
        );
    }
    println!("wrote {}/{stem}.csv and {stem}.png", out.display());
    Ok(())
}
