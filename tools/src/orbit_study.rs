//! Figure 10: shaft-centre orbits of the rigid rotor on the two MRF
//! bearings at 200 rpm and W = 1000 N for 0, 1 and 2 A, from the nonlinear
//! simulation that re-solves both films at every internal step.
//!
//! What excites the motion is a choice the paper does not state; two are
//! offered and both are reported:
//! * `release`: the journals start at rest at the bearing centres and the
//!   rotor falls into its film (the start-up transient). It spirals into the
//!   static equilibrium, which is a point.
//! * `unbalance`: a mass unbalance U on the disk, starting from the static
//!   equilibrium; the orbit settles on a steady 1x ellipse.

use crate::plot::{line_plot, panels_plot, LinePlot, Marker, MarkerShape, Panel, Series};
use anyhow::{anyhow, Result};
use mrf_bearing::rotor::{NonlinearRotor, RotorSystem};
use std::fmt::Write as _;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Excitation {
    Release,
    Unbalance { unbalance_kg_m: f64 },
}

/// A simulated orbit of journal 1 (the two are equal on the symmetric rotor).
#[derive(Debug, Clone)]
pub struct Orbit {
    pub current_a: f64,
    /// Shaft speed [rpm]: an unbalance turns once per revolution.
    pub speed_rpm: f64,
    /// External load W on the disk [N].
    pub external_load_n: f64,
    /// (t [s], x [um], y [um]).
    pub samples: Vec<(f64, f64, f64)>,
    /// Static equilibrium [um].
    pub equilibrium_um: (f64, f64),
    pub film_solves: u64,
    /// PSOR sweeps of the time-step film solves.
    pub film_sweeps: u64,
    pub wall_time_s: f64,
}

impl Orbit {
    fn distance_to_equilibrium(&self, s: &(f64, f64, f64)) -> f64 {
        (s.1 - self.equilibrium_um.0).hypot(s.2 - self.equilibrium_um.1)
    }

    /// Largest distance from the static equilibrium over the run [um].
    pub fn max_excursion_um(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| self.distance_to_equilibrium(s))
            .fold(0.0, f64::max)
    }

    /// How far the spiral swings out again: the largest distance from the
    /// equilibrium after the first approach ends (the first time the
    /// distance stops shrinking) [um].
    pub fn spiral_overshoot_um(&self) -> f64 {
        let d: Vec<f64> = self
            .samples
            .iter()
            .map(|s| self.distance_to_equilibrium(s))
            .collect();
        let first_minimum = d
            .windows(2)
            .position(|w| w[1] > w[0])
            .unwrap_or(d.len() - 1);
        d[first_minimum..].iter().copied().fold(0.0, f64::max)
    }

    /// Peak-to-peak amplitudes (x, y) after `t0` [um].
    pub fn peak_to_peak_after(&self, t0: f64) -> (f64, f64) {
        let tail: Vec<_> = self.samples.iter().filter(|s| s.0 >= t0).collect();
        let span = |f: fn(&(f64, f64, f64)) -> f64| {
            let lo = tail.iter().map(|s| f(s)).fold(f64::INFINITY, f64::min);
            let hi = tail.iter().map(|s| f(s)).fold(f64::NEG_INFINITY, f64::max);
            hi - lo
        };
        (span(|s| s.1), span(|s| s.2))
    }

    /// One revolution of the shaft [s]: the period of the unbalance force.
    pub fn revolution_s(&self) -> f64 {
        60.0 / self.speed_rpm
    }

    /// The last revolution of the run as a closed lap, (t [s], x [um], y [um]):
    /// the samples of the final `revolution_s` and, to close the curve, the
    /// first of them again, timed one revolution later. None if the run is
    /// shorter than a revolution.
    pub fn steady_lap(&self) -> Option<Vec<(f64, f64, f64)>> {
        let period = self.revolution_s();
        let (first, last) = (self.samples.first()?, self.samples.last()?);
        // Half a sample interval of slack, so that the sample one period
        // before the end starts the lap despite rounding.
        let slack = 0.5 * (last.0 - first.0) / (self.samples.len().max(2) - 1) as f64;
        let long_enough = period > 0.0 && last.0 - first.0 >= period - slack;
        if !long_enough {
            return None;
        }
        let start = last.0 - period - slack;
        let mut lap: Vec<(f64, f64, f64)> = self
            .samples
            .iter()
            .filter(|s| s.0 >= start)
            .copied()
            .collect();
        let first = *lap.first()?;
        lap.push((first.0 + period, first.1, first.2));
        Some(lap)
    }

    /// The samples from the time the journal settles within `band_um` of
    /// its equilibrium on (see [`Orbit::settling_time_s`]); empty if it does not.
    pub fn settled_tail(&self, band_um: f64) -> &[(f64, f64, f64)] {
        match self
            .samples
            .iter()
            .rposition(|s| self.distance_to_equilibrium(s) > band_um)
        {
            Some(last_out) => &self.samples[(last_out + 1).min(self.samples.len())..],
            None => &self.samples,
        }
    }

    /// The first time after which the journal stays within `band_um` of its equilibrium.
    pub fn settling_time_s(&self, band_um: f64) -> Option<f64> {
        let last_out = self
            .samples
            .iter()
            .rposition(|s| self.distance_to_equilibrium(s) > band_um)?;
        self.samples.get(last_out + 1).map(|s| s.0)
    }
}

/// Runs one orbit for `duration_s`, recording every `record_every` internal steps.
pub fn simulate_orbit(
    system: &RotorSystem,
    excitation: Excitation,
    duration_s: f64,
    step_s: f64,
    record_every: usize,
) -> Result<Orbit> {
    let started = std::time::Instant::now();
    let mut sys = *system;
    let eq = sys.equilibrium().map_err(|e| anyhow!(e))?;
    let c = sys.bearing.radial_clearance_m;
    let mut rotor = match excitation {
        Excitation::Release => NonlinearRotor::new(&sys, [0.0; 4], [0.0; 4]),
        Excitation::Unbalance { unbalance_kg_m } => {
            sys.unbalance_kg_m = unbalance_kg_m;
            NonlinearRotor::at_equilibrium(&sys)
        }
    }
    .map_err(|e| anyhow!(e))?;
    let um = |m: f64| m * 1e6;
    let mut samples = Vec::new();
    let record = |r: &NonlinearRotor, samples: &mut Vec<(f64, f64, f64)>| {
        let y = r.journals_m();
        samples.push((r.state.time_s, um(y[0]), um(y[1])));
    };
    record(&rotor, &mut samples);
    let steps = (duration_s / step_s).round() as usize;
    for k in 1..=steps {
        rotor.advance(step_s, step_s).map_err(|e| anyhow!(e))?;
        if k % record_every.max(1) == 0 || k == steps {
            record(&rotor, &mut samples);
        }
    }
    Ok(Orbit {
        current_a: sys.coil_current_a,
        speed_rpm: sys.speed_rpm,
        external_load_n: sys.external_load_n,
        samples,
        equilibrium_um: (um(eq.state.x * c), um(eq.state.y * c)),
        film_solves: rotor.film_solves,
        film_sweeps: rotor.film_sweeps,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

/// The orbits for each current, run in parallel.
pub fn orbits_for_currents(
    system: &RotorSystem,
    currents_a: &[f64],
    excitation: Excitation,
    duration_s: f64,
    step_s: f64,
) -> Result<Vec<Orbit>> {
    use rayon::prelude::*;
    currents_a
        .par_iter()
        .map(|&i| {
            let sys = RotorSystem {
                coil_current_a: i,
                ..*system
            };
            simulate_orbit(&sys, excitation, duration_s, step_s, 10)
        })
        .collect()
}

fn orbits_csv(orbits: &[Orbit]) -> String {
    let mut csv = String::from("current_a,time_s,x1_um,y1_um\n");
    for o in orbits {
        for (t, x, y) in &o.samples {
            let _ = writeln!(csv, "{},{t:.6},{x:.6},{y:.6}", o.current_a);
        }
    }
    csv
}

fn current_label(o: &Orbit) -> String {
    format!("{} A ({:.0} mT)", o.current_a, o.current_a * 25.0)
}

/// The points' bounding box, padded by 5 % of each side (at least 1 nm).
fn padded_box(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, y) in points {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let pad = |a: f64, b: f64| 0.05 * (b - a).max(1e-3);
    (
        (x0 - pad(x0, x1), x1 + pad(x0, x1)),
        (y0 - pad(y0, y1), y1 + pad(y0, y1)),
    )
}

/// (x, y) of samples about the orbit's equilibrium [um].
fn about_equilibrium(o: &Orbit, samples: &[(f64, f64, f64)]) -> Vec<(f64, f64)> {
    samples
        .iter()
        .map(|s| (s.1 - o.equilibrium_um.0, s.2 - o.equilibrium_um.1))
        .collect()
}

/// The right panel of Figure 10 shows the path within this distance of the
/// equilibrium [um]: the table's settling band.
const SETTLED_BAND_UM: f64 = 1.0;

/// The title of Figure 10's right panel: which part of each path it draws,
/// and no claim that a path reaches its equilibrium (the legend says how far
/// each ends from it, [`settled_label`]).
pub fn settled_panel_title(band_um: f64, end_s: f64) -> String {
    format!("From where each stays within {band_um} µm of its equilibrium to the end of the run ({end_s:.2} s)")
}

/// The legend entry of one orbit in Figure 10's right panel: its current
/// and how far from its equilibrium it ends; or, if it is not within
/// `band_um` by the end (so not drawn), that and how far off it ends.
pub fn settled_label(o: &Orbit, band_um: f64) -> String {
    let off = o
        .samples
        .last()
        .map_or(f64::NAN, |s| o.distance_to_equilibrium(s));
    if o.settled_tail(band_um).is_empty() {
        format!(
            "{}: not within {band_um} µm by the end ({off:.2} µm off), not drawn",
            current_label(o)
        )
    } else {
        format!("{}: {off:.2} µm off at the end", current_label(o))
    }
}
const ORBIT_TITLE_FONT_MAX: f64 = 18.0;
const PANEL_TITLE_FONT_MAX: f64 = 16.0;

/// Figure 10 of the released rotor: the whole path from the bearing centre
/// (left) and, at a scale where it shows, the final spiral about each
/// equilibrium (right).
fn release_png(path: &Path, orbits: &[Orbit]) -> Result<()> {
    let whole: Vec<Series> = orbits
        .iter()
        .map(|o| Series {
            label: current_label(o),
            points: o.samples.iter().map(|s| (s.1, s.2)).collect(),
        })
        .collect();
    let mut markers: Vec<Marker> = orbits
        .iter()
        .enumerate()
        .map(|(i, o)| Marker {
            at: o.equilibrium_um,
            shape: MarkerShape::Cross,
            series: Some(i),
        })
        .collect();
    if let Some(&(_, x, y)) = orbits.first().and_then(|o| o.samples.first()) {
        markers.push(Marker {
            at: (x, y),
            shape: MarkerShape::Circle,
            series: None,
        });
    }
    let spirals: Vec<Series> = orbits
        .iter()
        .map(|o| Series {
            label: settled_label(o, SETTLED_BAND_UM),
            points: about_equilibrium(o, o.settled_tail(SETTLED_BAND_UM)),
        })
        .collect();
    let centre = [Marker {
        at: (0.0, 0.0),
        shape: MarkerShape::Cross,
        series: None,
    }];
    let (x_whole, y_whole) = padded_box(whole.iter().flat_map(|s| s.points.iter().copied()));
    let band = (-1.05 * SETTLED_BAND_UM, 1.05 * SETTLED_BAND_UM);
    let (speed, load) = orbits
        .first()
        .map_or((0.0, 0.0), |o| (o.speed_rpm, o.external_load_n));
    let end_s = orbits
        .iter()
        .filter_map(|o| o.samples.last())
        .map(|s| s.0)
        .fold(0.0, f64::max);
    let settled_title = settled_panel_title(SETTLED_BAND_UM, end_s);
    panels_plot(
        path,
        (1600, 800),
        &format!("Shaft-centre orbit at bearing 1, released at the bearing centre, {speed} rpm, W = {load} N (paper Figure 10)"),
        ORBIT_TITLE_FONT_MAX,
        &[
            Panel {
                plot: LinePlot {
                    title: "From the bearing centre to the static equilibrium",
                    x_label: "x1 (µm, horizontal)",
                    y_label: "y1 (µm, up)",
                    x_range: x_whole,
                    y_range: y_whole,
                    equal_aspect: true,
                    markers: &markers,
                    marker_legend: &[
                        (MarkerShape::Circle, "start: bearing centre"),
                        (MarkerShape::Cross, "static equilibrium"),
                    ],
                    title_font_max: PANEL_TITLE_FONT_MAX,
                    ..Default::default()
                },
                series: &whole,
            },
            Panel {
                plot: LinePlot {
                    title: &settled_title,
                    x_label: "x1 - x1 at equilibrium (µm)",
                    y_label: "y1 - y1 at equilibrium (µm)",
                    x_range: band,
                    y_range: band,
                    equal_aspect: true,
                    markers: &centre,
                    marker_legend: &[(MarkerShape::Cross, "static equilibrium")],
                    title_font_max: PANEL_TITLE_FONT_MAX,
                    ..Default::default()
                },
                series: &spirals,
            },
        ],
    )
}

/// The steady unbalance orbits: the last revolution of each, closed, about
/// its equilibrium, with an arrowhead in the direction of the whirl.
fn unbalance_png(path: &Path, orbits: &[Orbit]) -> Result<()> {
    let mut series = Vec::new();
    let mut markers = Vec::new();
    for (i, o) in orbits.iter().enumerate() {
        // A run shorter than a revolution is drawn whole.
        let lap = o.steady_lap().unwrap_or_else(|| o.samples.clone());
        let points = about_equilibrium(o, &lap);
        // The arrowhead, along the motion, at the lap's extreme point in a
        // direction of its own for each orbit (so that arrowheads of nearly
        // equal orbits do not cover each other): up, lower left, lower right.
        let angle = std::f64::consts::FRAC_PI_2 + i as f64 * std::f64::consts::TAU / 3.0;
        let reach = |p: &(f64, f64)| p.0 * angle.cos() + p.1 * angle.sin();
        let at = (0..points.len().saturating_sub(1))
            .max_by(|&a, &b| reach(&points[a]).total_cmp(&reach(&points[b])))
            .unwrap_or(0);
        let (here, next) = (points[at], points[(at + 1).min(points.len() - 1)]);
        markers.push(Marker {
            at: here,
            shape: MarkerShape::Arrow {
                direction: (next.0 - here.0, next.1 - here.1),
            },
            series: Some(i),
        });
        series.push(Series {
            label: current_label(o),
            points,
        });
    }
    let (x_range, y_range) = padded_box(series.iter().flat_map(|s| s.points.iter().copied()));
    let (speed, load) = orbits
        .first()
        .map_or((0.0, 0.0), |o| (o.speed_rpm, o.external_load_n));
    line_plot(
        path,
        &LinePlot {
            title: &format!(
                "Unbalance orbit at bearing 1: the last revolution ({speed} rpm, W = {load} N)"
            ),
            x_label: "x1 - x1 at equilibrium (µm, horizontal)",
            y_label: "y1 - y1 at equilibrium (µm, up)",
            x_range,
            y_range,
            equal_aspect: true,
            size: (900, 820),
            markers: &markers,
            marker_legend: &[(
                MarkerShape::Arrow {
                    direction: (1.0, 0.0),
                },
                "direction of the whirl",
            )],
            title_font_max: ORBIT_TITLE_FONT_MAX,
            ..Default::default()
        },
        &series,
    )
}

/// One line per orbit, as markdown.
pub fn orbit_table(orbits: &[Orbit], excitation: Excitation, duration_s: f64) -> String {
    let mut s = String::new();
    match excitation {
        Excitation::Release => {
            s.push_str(
                "| current (A) | B (mT) | equilibrium x, y (um) | path from the centre: max distance to equilibrium (um) | spiral swings out again to (um) | settles within 1 um at (s) |\n|---|---|---|---|---|---|\n",
            );
            for o in orbits {
                let _ = writeln!(
                    s,
                    "| {} | {:.0} | {:.2}, {:.2} | {:.2} | {:.3} | {} |",
                    o.current_a,
                    o.current_a * 25.0,
                    o.equilibrium_um.0,
                    o.equilibrium_um.1,
                    o.max_excursion_um(),
                    o.spiral_overshoot_um(),
                    o.settling_time_s(SETTLED_BAND_UM)
                        .map_or("not in the run".into(), |t| format!("{t:.3}")),
                );
            }
        }
        Excitation::Unbalance { unbalance_kg_m } => {
            let _ = writeln!(
                s,
                "Unbalance {unbalance_kg_m} kg m; steady orbit over the second half of the run.\n\n| current (A) | B (mT) | equilibrium x, y (um) | peak-to-peak x (um) | peak-to-peak y (um) |\n|---|---|---|---|---|"
            );
            for o in orbits {
                let (px, py) = o.peak_to_peak_after(0.5 * duration_s);
                let _ = writeln!(
                    s,
                    "| {} | {:.0} | {:.2}, {:.2} | {:.3} | {:.3} |",
                    o.current_a,
                    o.current_a * 25.0,
                    o.equilibrium_um.0,
                    o.equilibrium_um.1,
                    px,
                    py
                );
            }
        }
    }
    s
}

/// Writes `<stem>.csv`, `<stem>.png` and returns the markdown table.
pub fn write_orbits(
    out_dir: &Path,
    stem: &str,
    orbits: &[Orbit],
    excitation: Excitation,
    duration_s: f64,
) -> Result<String> {
    std::fs::create_dir_all(out_dir)?;
    std::fs::write(out_dir.join(format!("{stem}.csv")), orbits_csv(orbits))?;
    let png = out_dir.join(format!("{stem}.png"));
    match excitation {
        Excitation::Release => release_png(&png, orbits)?,
        Excitation::Unbalance { .. } => unbalance_png(&png, orbits)?,
    }
    Ok(orbit_table(orbits, excitation, duration_s))
}

#[cfg(test)]
mod tests;
