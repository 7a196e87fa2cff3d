//! The bearing results of the paper: Figure 9 (load capacity against
//! eccentricity) and a table of equilibrium, stiffness and damping against
//! coil current for the Table 1 bearing.

use crate::plot::{panels_plot, LinePlot, Panel, Series};
use anyhow::{anyhow, Result};
use mrf_bearing::coefficients::{
    coefficients, equilibrium, load_capacity, Bearing, Coefficients, Equilibrium, OperatingPoint,
};
use mrf_bearing::mrf::{CoilField, ZeroField};
use mrf_bearing::reynolds::{solve, SolverOptions};
use std::fmt::Write as _;
use std::path::Path;

/// Figure 9's bearing: D = L = 50 mm, C = 0.1 mm, 200 rpm, MRF-122-2ED with no
/// field. Its base viscosity is not in the paper; 0.042 Pa s is the
/// manufacturer's nominal value at 40 C (docs/REFERENCE.md).
pub const FIGURE9_BEARING: Bearing = Bearing {
    diameter_m: 0.050,
    length_m: 0.050,
    radial_clearance_m: 0.1e-3,
    viscosity_pa_s: 0.042,
};

/// Intervals of eccentricity ratio, 0.02 wide, between 0.1 and 0.9 on Figure 9's curve.
pub const LOAD_CURVE_INTERVALS: usize = 40;

/// (eccentricity ratio, load [N], attitude angle [deg]) for Figure 9.
pub fn load_curve(
    bearing: &Bearing,
    speed_rpm: f64,
    options: &SolverOptions,
) -> Result<Vec<(f64, f64, f64)>> {
    let r = bearing.radius_m();
    let omega = speed_rpm * std::f64::consts::PI / 30.0;
    let scale = bearing.viscosity_pa_s * omega * r.powi(4) / bearing.radial_clearance_m.powi(2);
    // 41 points from 0.1 to 0.9: the curve steepens fast above 0.7, and 9
    // points drew visible kinks; a solve costs about a millisecond.
    (0..=LOAD_CURVE_INTERVALS)
        .map(|k| {
            // (10 + 2k) / 100: the ratios print as 0.1, 0.12, ... in the CSV.
            let eps = (10 + 2 * k) as f64 / 100.0;
            let film =
                solve(eps, bearing.length_m / r, options, &|_, _| 1.0).map_err(|e| anyhow!(e))?;
            // Journal displaced towards -x; the film pushes it back along +x and across.
            let attitude = film.force_y.atan2(film.force_x).to_degrees().abs();
            Ok((eps, film.load() * scale, attitude))
        })
        .collect()
}

/// Coil currents of Figure 9's family [A]: 0, 25 and 50 mT in the loaded
/// half, as in the paper's Figure 10 and `bearing_vs_current.md`.
pub const FAMILY_CURRENTS_A: [f64; 3] = [0.0, 1.0, 2.0];

/// The load the Table 1 bearing carries at `speed_rpm` at each eccentricity
/// ratio of the load curve, one column per current of [`FAMILY_CURRENTS_A`]:
/// rows (eccentricity ratio, loads [N]). With a field the film is not
/// symmetric (the field is in the lower half), so the load is the vertical
/// force at the attitude where the horizontal one vanishes
/// ([`load_capacity`]).
pub fn current_family(speed_rpm: f64, options: &SolverOptions) -> Result<Vec<(f64, Vec<f64>)>> {
    use rayon::prelude::*;
    let coil = CoilField::default();
    (0..=LOAD_CURVE_INTERVALS)
        .into_par_iter()
        .map(|k| {
            let eps = (10 + 2 * k) as f64 / 100.0;
            let loads = FAMILY_CURRENTS_A
                .iter()
                .map(|&i| {
                    let op = OperatingPoint {
                        speed_rpm,
                        load_n: 0.0,
                        flux_density_t: coil.flux_density_t(i),
                        zero_field: ZeroField::Newtonian,
                    };
                    load_capacity(&Bearing::TABLE1, &op, options, eps).map_err(|e| anyhow!(e))
                })
                .collect::<Result<Vec<f64>>>()?;
            Ok((eps, loads))
        })
        .collect()
}

fn family_csv(family: &[(f64, Vec<f64>)]) -> String {
    let mut csv = String::from("eccentricity_ratio");
    for i in FAMILY_CURRENTS_A {
        let _ = write!(csv, ",load_{i}a_n");
    }
    csv.push('\n');
    for (eps, loads) in family {
        let _ = write!(csv, "{eps}");
        for w in loads {
            let _ = write!(csv, ",{w}");
        }
        csv.push('\n');
    }
    csv
}

pub fn write_figure9(out_dir: &Path, options: &SolverOptions) -> Result<String> {
    write_load_curve(out_dir, &FIGURE9_BEARING, 200.0, options)
}

/// The load the film of bearing_vs_current.md carries [N]: a reference line.
const TABLE_LOAD_N: f64 = 1000.0;

/// The legend entry of Figure 9's reference line at `load_n`: what the load
/// is, the one of [`current_table`]'s equilibria (where the curves cross the
/// line), not the file that tabulates them, which means nothing beside a plot.
pub fn reference_label(load_n: f64) -> String {
    let currents: Vec<String> = FAMILY_CURRENTS_A.iter().map(|i| i.to_string()).collect();
    format!(
        "{load_n} N, the load of the equilibria at {} A",
        currents.join(", ")
    )
}

/// Figure 9: the load curves of the Table 1 bearing for each coil current
/// (figure9_currents.csv, the left panel) and the no-field load curve of
/// `bearing` (figure9.csv, the right panel; the paper's validation case on
/// the defaults); returns figure9.csv.
pub fn write_load_curve(
    out_dir: &Path,
    bearing: &Bearing,
    speed_rpm: f64,
    options: &SolverOptions,
) -> Result<String> {
    let curve = load_curve(bearing, speed_rpm, options)?;
    let family = current_family(speed_rpm, options)?;
    std::fs::create_dir_all(out_dir)?;
    let mut csv = String::from("eccentricity_ratio,load_n,attitude_angle_deg\n");
    for (e, w, a) in &curve {
        let _ = writeln!(csv, "{e},{w},{a}");
    }
    std::fs::write(out_dir.join("figure9.csv"), &csv)?;
    std::fs::write(out_dir.join("figure9_currents.csv"), family_csv(&family))?;
    let coil = CoilField::default();
    let family_series: Vec<Series> = FAMILY_CURRENTS_A
        .iter()
        .enumerate()
        .map(|(k, &i)| Series {
            label: format!("{i} A ({:.0} mT)", coil.flux_density_t(i) * 1e3),
            points: family.iter().map(|(e, w)| (*e, w[k])).collect(),
        })
        .collect();
    let peak_family = family
        .iter()
        .flat_map(|(_, w)| w.iter().copied())
        .fold(TABLE_LOAD_N, f64::max);
    let anchor = [Series {
        label: "no field".into(),
        points: curve.iter().map(|c| (c.0, c.1)).collect(),
    }];
    let peak_anchor = curve.iter().map(|c| c.1).fold(0.0, f64::max);
    let describe = |b: &Bearing| {
        format!(
            "D = {} mm, L = {} mm, C = {} mm, η0 = {} Pa s",
            b.diameter_m * 1e3,
            b.length_m * 1e3,
            b.radial_clearance_m * 1e3,
            b.viscosity_pa_s
        )
    };
    let anchor_title = if *bearing == FIGURE9_BEARING {
        format!("Validation case (MRF-122-2ED): {}", describe(bearing))
    } else {
        format!("The bearing given: {}", describe(bearing))
    };
    let family_title = format!(
        "The paper's bearing (Table 1): {}",
        describe(&Bearing::TABLE1)
    );
    let load_axes = |title, peak_n: f64| LinePlot {
        title,
        x_label: "eccentricity ratio",
        y_label: "load capacity (N)",
        x_range: (0.0, 1.0),
        y_range: (0.0, peak_n * 1.1),
        title_font_max: 16.0,
        ..Default::default()
    };
    let reference_label = reference_label(TABLE_LOAD_N);
    panels_plot(
        &out_dir.join("figure9.png"),
        (1600, 700),
        &format!("Load capacity against eccentricity, {speed_rpm} rpm, finite-length Reynolds equation, Swift-Stieber cavitation (paper Figure 9)"),
        20.0,
        &[
            Panel {
                plot: LinePlot {
                    reference: Some((TABLE_LOAD_N, &reference_label)),
                    ..load_axes(&family_title, peak_family)
                },
                series: &family_series,
            },
            Panel {
                plot: load_axes(&anchor_title, peak_anchor),
                series: &anchor,
            },
        ],
    )?;
    Ok(csv)
}

/// Equilibrium and coefficients of the Table 1 bearing at 200 rpm, 1000 N,
/// for 0, 1 and 2 A.
pub fn current_table(options: &SolverOptions) -> Result<Vec<(f64, Equilibrium, Coefficients)>> {
    let coil = CoilField::default();
    FAMILY_CURRENTS_A
        .iter()
        .map(|&i| {
            let op = OperatingPoint {
                speed_rpm: 200.0,
                load_n: TABLE_LOAD_N,
                flux_density_t: coil.flux_density_t(i),
                zero_field: ZeroField::Newtonian,
            };
            let eq = equilibrium(&Bearing::TABLE1, &op, options).map_err(|e| anyhow!(e))?;
            let c = coefficients(&Bearing::TABLE1, &op, &eq, options).map_err(|e| anyhow!(e))?;
            Ok((i, eq, c))
        })
        .collect()
}

pub fn current_table_markdown(rows: &[(f64, Equilibrium, Coefficients)]) -> String {
    let mut s = String::from(
        "Table 1 bearing (D = L = 60 mm, C = 0.1 mm, eta0 = 0.11 Pa s) at 200 rpm and 1000 N, Reynolds cavitation; \
         x horizontal, y up, K = -dF/dq [N/m], C = -dF/dq_dot [N s/m].\n\n\
         | current (A) | B (mT) | eps | attitude (deg) | h_min (um) | p_max (MPa) | kxx | kxy | kyx | kyy | cxx | cxy | cyx | cyy |\n\
         |---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for (i, eq, c) in rows {
        let k = c.stiffness;
        let d = c.damping;
        let _ = writeln!(
            s,
            "| {i} | {:.0} | {:.4} | {:.2} | {:.2} | {:.4} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} | {:.4e} |",
            i * 25.0,
            eq.eccentricity_ratio,
            eq.attitude_angle_deg,
            eq.min_film_thickness_m * 1e6,
            eq.max_pressure_pa * 1e-6,
            k[0][0],
            k[0][1],
            k[1][0],
            k[1][1],
            d[0][0],
            d[0][1],
            d[1][0],
            d[1][1]
        );
    }
    s
}

/// {"xx": .., "xy": .., "yx": .., "yy": ..} of a 2 x 2 matrix (row: force, column: motion).
fn matrix_json(m: [[f64; 2]; 2]) -> String {
    format!(
        "{{\"xx\": {:.6e}, \"xy\": {:.6e}, \"yx\": {:.6e}, \"yy\": {:.6e}}}",
        m[0][0], m[0][1], m[1][0], m[1][1]
    )
}

/// The equilibrium and the 8 coefficients of one bearing as JSON (the keys
/// of `mrf-tools bearing --help`).
pub fn bearing_json(
    bearing: &Bearing,
    op: &OperatingPoint,
    options: &SolverOptions,
) -> Result<String> {
    let eq = equilibrium(bearing, op, options).map_err(|e| anyhow!(e))?;
    let c = coefficients(bearing, op, &eq, options).map_err(|e| anyhow!(e))?;
    Ok(format!(
        "{{\"eccentricity_ratio\": {:.6}, \"attitude_angle_deg\": {:.4}, \"min_film_thickness_um\": {:.4}, \"max_pressure_mpa\": {:.6}, \"friction_torque_nm\": {:.6}, \"power_loss_w\": {:.6}, \"flux_density_mt\": {:.3}, \"k_n_per_m\": {}, \"c_n_s_per_m\": {}}}",
        eq.eccentricity_ratio,
        eq.attitude_angle_deg,
        eq.min_film_thickness_m * 1e6,
        eq.max_pressure_pa * 1e-6,
        eq.friction_torque_nm,
        eq.power_loss_w,
        op.flux_density_t * 1e3,
        matrix_json(c.stiffness),
        matrix_json(c.damping)
    ))
}

/// The linearized rotor (eq. 18) as JSON (see `mrf-tools rotor --help` for the keys).
pub fn rotor_json(sys: &mrf_bearing::rotor::RotorSystem) -> Result<String> {
    let lin = sys.linearize().map_err(|e| anyhow!(e))?;
    let r = &sys.rotor;
    let list = |v: &mut dyn Iterator<Item = f64>| {
        v.map(|x| format!("{x:.6e}")).collect::<Vec<_>>().join(", ")
    };
    let rows: Vec<String> = (0..8)
        .map(|i| format!("[{}]", list(&mut lin.a.row(i).iter().copied())))
        .collect();
    let eig: Vec<String> = lin
        .eigenvalues()
        .iter()
        .map(|e| format!("[{:.6e}, {:.6e}]", e.re, e.im))
        .collect();
    let eq = &lin.equilibrium;
    Ok(format!(
        "{{\"mass_kg\": {:.4}, \"shaft_mass_kg\": {:.4}, \"disk_mass_kg\": {:.4}, \"transverse_inertia_kg_m2\": {:.5}, \"polar_inertia_kg_m2\": {:.5}, \"bearing_load_n\": {:.3}, \"flux_density_mt\": {:.3}, \"eccentricity_ratio\": {:.6}, \"attitude_angle_deg\": {:.4}, \"min_film_thickness_um\": {:.4}, \"journal_um\": [{:.4}, {:.4}], \"k_n_per_m\": {}, \"c_n_s_per_m\": {}, \"df_db_n_per_t\": [{:.6e}, {:.6e}], \"a_s\": [{}], \"b_flux\": [{}], \"b_load\": [{}], \"eigenvalues\": [{}]}}",
        r.mass_kg(),
        r.shaft_mass_kg(),
        r.disk_mass_kg(),
        r.transverse_inertia_kg_m2(),
        r.polar_inertia_kg_m2(),
        sys.bearing_load_n(),
        sys.flux_density_t() * 1e3,
        eq.eccentricity_ratio,
        eq.attitude_angle_deg,
        eq.min_film_thickness_m * 1e6,
        lin.static_journals_m[0] * 1e6,
        lin.static_journals_m[1] * 1e6,
        matrix_json(lin.coefficients.stiffness),
        matrix_json(lin.coefficients.damping),
        lin.field_sensitivity_n_per_t[0],
        lin.field_sensitivity_n_per_t[1],
        rows.join(", "),
        list(&mut lin.b_flux.iter().copied()),
        list(&mut lin.b_load.iter().copied()),
        eig.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A word like `bearing_vs_current.md` or `figure9.csv`: a stem, a dot
    /// and a few letters (a number like 0.5 is none).
    fn names_a_file(text: &str) -> bool {
        text.split(|c: char| c.is_whitespace() || "(),;:".contains(c))
            .filter_map(|word| word.rsplit_once('.'))
            .any(|(stem, extension)| {
                !stem.is_empty()
                    && (1..=4).contains(&extension.len())
                    && extension.chars().all(|c| c.is_ascii_alphabetic())
            })
    }

    #[test]
    fn figure9s_reference_line_is_labelled_by_its_load_not_a_file() {
        let label = reference_label(TABLE_LOAD_N);
        assert_eq!(label, "1000 N, the load of the equilibria at 0, 1, 2 A");
        assert!(!names_a_file(&label), "{label}");
        assert!(names_a_file("1000 N (bearing_vs_current.md)"));
        assert!(!names_a_file("0.5 µm off, 1.25 s"));
    }

    #[test]
    fn rotor_json_holds_eq18_and_a_stable_spectrum() {
        let mut sys = mrf_bearing::rotor::RotorSystem::paper();
        sys.options.n_theta = 36;
        sys.options.n_z = 7;
        let json = rotor_json(&sys).unwrap();
        let eig = &json[json.find("\"eigenvalues\": [").unwrap()..];
        assert_eq!(
            eig.matches("[-").count(),
            8,
            "8 eigenvalues, all decaying: {eig}"
        );
        let a_s = &json[json.find("\"a_s\": [").unwrap()..json.find("\"b_flux\"").unwrap()];
        assert_eq!(a_s.matches('[').count(), 9, "8 rows: {a_s}");
        assert!(json.contains("\"bearing_load_n\": 972.803"), "{json}");
        // The rotor's bearing is the `bearing` command's at the same load and grid.
        let op = sys.operating_point(0.0);
        let one = bearing_json(&sys.bearing, &op, &sys.options).unwrap();
        let k = |j: &str| {
            j[j.find("\"k_n_per_m\"").unwrap()..]
                .split('}')
                .next()
                .unwrap()
                .to_owned()
        };
        assert_eq!(k(&one), k(&json));
        for key in [
            "eccentricity_ratio",
            "attitude_angle_deg",
            "min_film_thickness_um",
            "max_pressure_mpa",
            "friction_torque_nm",
            "power_loss_w",
            "flux_density_mt",
            "k_n_per_m",
            "c_n_s_per_m",
        ] {
            assert!(one.contains(&format!("\"{key}\": ")), "{key} in {one}");
        }
    }

    /// Width and height from a PNG's IHDR chunk.
    fn png_size(bytes: &[u8]) -> (u32, u32) {
        let be = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
        assert_eq!(&bytes[1..4], b"PNG");
        (be(16), be(20))
    }

    #[test]
    fn figure9_writes_both_panels_and_both_csvs() {
        let dir = tempfile::tempdir().unwrap();
        let options = SolverOptions {
            n_theta: 36,
            n_z: 7,
            ..Default::default()
        };
        let csv = write_figure9(dir.path(), &options).unwrap();
        assert_eq!(
            std::fs::read_to_string(dir.path().join("figure9.csv")).unwrap(),
            csv
        );
        assert!(csv.starts_with("eccentricity_ratio,load_n,attitude_angle_deg\n"));
        let family = std::fs::read_to_string(dir.path().join("figure9_currents.csv")).unwrap();
        assert!(family.starts_with("eccentricity_ratio,load_0a_n,load_1a_n,load_2a_n\n0.1,"));
        assert_eq!(family.lines().count(), 1 + LOAD_CURVE_INTERVALS + 1);
        let png = std::fs::read(dir.path().join("figure9.png")).unwrap();
        assert_eq!(png_size(&png), (1600, 700), "two panels side by side");
    }

    #[test]
    fn figure9_load_rises_with_eccentricity_and_current_lifts_the_journal() {
        let options = SolverOptions {
            n_theta: 90,
            n_z: 15,
            ..Default::default()
        };
        let curve = load_curve(&FIGURE9_BEARING, 200.0, &options).unwrap();
        // At least 40 points, so the plotted curve has no kinks.
        assert_eq!(curve.len(), 41);
        assert_eq!((curve[0].0, curve[20].0, curve[40].0), (0.1, 0.5, 0.9));
        assert!(
            curve.windows(2).all(|w| w[1].1 > w[0].1 && w[1].2 < w[0].2),
            "{curve:?}"
        );
        let rows = current_table(&options).unwrap();
        // The paper: more current, larger minimum film thickness.
        assert!(rows
            .windows(2)
            .all(|w| w[1].1.min_film_thickness_m > w[0].1.min_film_thickness_m));
        let md = current_table_markdown(&rows);
        assert_eq!(md.matches("\n| ").count(), 4, "header and three rows: {md}");
        // Figure 9's family: without field the load curve of the Table 1
        // bearing; more current, more load at every eccentricity; and each
        // curve crosses 1000 N where the table's equilibrium is.
        let family = current_family(200.0, &options).unwrap();
        let plain = load_curve(&Bearing::TABLE1, 200.0, &options).unwrap();
        assert_eq!(family.len(), plain.len());
        for ((eps, loads), (e, w, _)) in family.iter().zip(&plain) {
            assert_eq!(eps, e);
            // The same film turned on the grid (its nodes sit elsewhere on
            // it): 0.12 % apart at most on this grid.
            assert!(
                (loads[0] - w).abs() < 2e-3 * w,
                "{eps}: {} vs {w}",
                loads[0]
            );
            assert!(
                loads[0] < loads[1] && loads[1] < loads[2],
                "{eps}: {loads:?}"
            );
        }
        for (k, (_, eq, _)) in rows.iter().enumerate() {
            let above = family.iter().position(|(_, w)| w[k] > 1000.0).unwrap();
            let ((e0, w0), (e1, w1)) = (
                (family[above - 1].0, family[above - 1].1[k]),
                (family[above].0, family[above].1[k]),
            );
            let crossing = e0 + (1000.0 - w0) / (w1 - w0) * (e1 - e0);
            assert!(
                (crossing - eq.eccentricity_ratio).abs() < 0.005,
                "{k} A: {crossing} vs {}",
                eq.eccentricity_ratio
            );
        }
    }
}
