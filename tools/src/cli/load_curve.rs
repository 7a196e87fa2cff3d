//! `mrf-tools load-curve`.

use super::prelude::*;

/// Load capacity against eccentricity ratio 0.1-0.9 at no field (the
/// paper's Figure 9 on its defaults: D = L = 50 mm, C = 0.1 mm, 200 rpm,
/// MRF-122-2ED at 0.042 Pa s). Prints CSV (eccentricity_ratio, load_n,
/// attitude_angle_deg) and writes <out>/figure9.csv and figure9.png.
#[derive(Args)]
pub struct Args {
    #[command(flatten)]
    pub bearing: BearingArgs,
    /// Output folder (figure9.csv, figure9.png)
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
}

pub fn run(Args { bearing, out }: Args) -> Result<()> {
    writable_folder("--out", &out)?;
    let b = bearing.bearing(mrf_tools::bearing_study::FIGURE9_BEARING);
    let csv = mrf_tools::bearing_study::write_load_curve(
        &out,
        &b,
        bearing.speed_rpm,
        &bearing.options(),
    )?;
    print!("{csv}");
    eprintln!("wrote {}/figure9.csv and figure9.png", out.display());
    Ok(())
}
