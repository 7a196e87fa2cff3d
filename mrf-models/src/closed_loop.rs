//! The closed loop of the paper's Figure 11 run in-process, as the two FMUs
//! run it under any FMI 2.0 master: the controller is sampled at the
//! communication points and its output is held over the following step, so
//! the plant over [t_k, t_k+1] gets u_k-1, computed from the measurement at
//! t_k-1 (one communication step of computational delay); before the first
//! step the output is the initial one, u_init = Kp e(t_0), computed in
//! Initialization Mode.

use crate::pid::{Pid, PidConfig};
use crate::plant::{FixedSizePlant, IdentifiedPlant};

/// Samples of a closed-loop run at the communication points.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoopTrajectory {
    pub time_s: Vec<f64>,
    pub setpoint_um: Vec<f64>,
    pub rotor_y_um: Vec<f64>,
    pub film_force_n: Vec<f64>,
    pub coil_current_a: Vec<f64>,
}

/// A setpoint step of `setpoint_um` at `step_time_s`, run from 0 to
/// `stop_time_s` with communication step `step_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepExperiment {
    pub setpoint_um: f64,
    pub step_time_s: f64,
    pub stop_time_s: f64,
    pub step_s: f64,
}

impl Default for StepExperiment {
    fn default() -> Self {
        Self {
            setpoint_um: crate::paper::SETPOINT_UM,
            step_time_s: 0.0,
            stop_time_s: 5.0,
            step_s: 1e-4,
        }
    }
}

impl StepExperiment {
    pub fn setpoint_at(&self, t: f64) -> f64 {
        if t >= self.step_time_s {
            self.setpoint_um
        } else {
            0.0
        }
    }

    /// Number of communication steps; the last one is shortened to end on the
    /// stop time exactly.
    pub fn step_count(&self) -> usize {
        ((self.stop_time_s / self.step_s) - 1e-9).ceil().max(0.0) as usize
    }

    /// The communication point of step `k` (k = 0 .. step_count), computed
    /// from k rather than accumulated, so no rounding drift.
    pub fn time_at(&self, k: usize) -> f64 {
        (k as f64 * self.step_s).min(self.stop_time_s)
    }
}

/// What the loop needs of a plant: [`IdentifiedPlant`] itself, or its
/// fixed-size copy for the paper's 6 states (the same bits, faster).
trait LoopPlant {
    fn rotor_y_um(&self) -> f64;
    fn film_force_n(&self) -> f64;
    fn step(&mut self, coil_current_a: f64, step_s: f64);
}

macro_rules! loop_plant {
    ($($plant:ty),*) => {$(
        impl LoopPlant for $plant {
            #[inline(always)]
            fn rotor_y_um(&self) -> f64 {
                <$plant>::rotor_y_um(self)
            }
            #[inline(always)]
            fn film_force_n(&self) -> f64 {
                <$plant>::film_force_n(self)
            }
            #[inline(always)]
            fn step(&mut self, coil_current_a: f64, step_s: f64) {
                <$plant>::step(self, coil_current_a, step_s)
            }
        }
    )*};
}
loop_plant!(IdentifiedPlant, FixedSizePlant<'_, 6>);

/// Runs the loop in-process.
pub fn simulate(
    plant: &mut IdentifiedPlant,
    config: &PidConfig,
    experiment: &StepExperiment,
) -> LoopTrajectory {
    let n = experiment.step_count();
    let mut out = LoopTrajectory::with_capacity(n + 1);
    let sample = |t, r, y, f: f64, u| out.push(t, r, y, f, u);
    run_fastest(plant, config, experiment, true, sample);
    out
}

/// [`run`] on the fastest form of `plant` (the fixed-size copy for the
/// paper's 6 states), compiled for AVX2 where the CPU has it: the 6 x 6
/// update then runs in 4-wide lanes with the same IEEE operations (Rust never
/// fuses a multiply and an add), so the bits are the same on any x86-64.
fn run_fastest(
    plant: &mut IdentifiedPlant,
    config: &PidConfig,
    experiment: &StepExperiment,
    with_force: bool,
    sample: impl FnMut(f64, f64, f64, f64, f64),
) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2, checked just above.
        unsafe { run_avx2(plant, config, experiment, with_force, sample) };
        return;
    }
    run_portable(plant, config, experiment, with_force, sample);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2(
    plant: &mut IdentifiedPlant,
    config: &PidConfig,
    experiment: &StepExperiment,
    with_force: bool,
    sample: impl FnMut(f64, f64, f64, f64, f64),
) {
    run_portable(plant, config, experiment, with_force, sample);
}

#[inline(always)]
fn run_portable(
    plant: &mut IdentifiedPlant,
    config: &PidConfig,
    experiment: &StepExperiment,
    with_force: bool,
    sample: impl FnMut(f64, f64, f64, f64, f64),
) {
    if plant.state().len() == 6 {
        let mut fixed = FixedSizePlant::<6>::new(plant).expect("6 states");
        run(&mut fixed, config, experiment, with_force, sample);
    } else {
        run(plant, config, experiment, with_force, sample);
    }
}

/// The loop, handing (t, setpoint, rotor_y, film force if `with_force` else
/// NaN, coil_current held over the next step) of every communication point
/// to `sample`.
#[inline(always)]
fn run<P: LoopPlant>(
    plant: &mut P,
    config: &PidConfig,
    experiment: &StepExperiment,
    with_force: bool,
    mut sample: impl FnMut(f64, f64, f64, f64, f64),
) {
    let force = |plant: &P| {
        if with_force {
            plant.film_force_n()
        } else {
            f64::NAN
        }
    };
    let mut pid = Pid::new();
    let t0 = experiment.time_at(0);
    // Initialization Mode: the output follows the inputs, nothing is committed.
    let mut u = pid
        .sample(config, experiment.setpoint_at(t0), plant.rotor_y_um())
        .output;
    let n = experiment.step_count();
    let mut t = t0;
    for k in 0..n {
        let t_next = experiment.time_at(k + 1);
        let h = t_next - t;
        let (r, y) = (experiment.setpoint_at(t), plant.rotor_y_um());
        sample(t, r, y, force(plant), u);
        plant.step(u, h);
        // The controller's fmi2DoStep: sampled at t_k, its output from t_k+1.
        u = pid.commit(config, r, y, h).output;
        t = t_next;
    }
    sample(
        t,
        experiment.setpoint_at(t),
        plant.rotor_y_um(),
        force(plant),
        u,
    );
}

/// The ITAE (eq. 32) of the loop that [`simulate`] runs, computed as it
/// runs: no trajectory is stored, so a tuning evaluation allocates nothing.
/// Equal to the bit to `StepMetrics::from_response` of the trajectory.
pub fn itae(plant: &mut IdentifiedPlant, config: &PidConfig, experiment: &StepExperiment) -> f64 {
    let mut itae = crate::metrics::Itae::new(experiment.setpoint_um, experiment.step_time_s);
    run_fastest(plant, config, experiment, false, |t, _, y, _, _| {
        itae.push(t, y)
    });
    itae.value()
}

impl LoopTrajectory {
    fn with_capacity(n: usize) -> Self {
        let v = || Vec::with_capacity(n);
        Self {
            time_s: v(),
            setpoint_um: v(),
            rotor_y_um: v(),
            film_force_n: v(),
            coil_current_a: v(),
        }
    }

    fn push(&mut self, t: f64, r: f64, y: f64, f: f64, u: f64) {
        self.time_s.push(t);
        self.setpoint_um.push(r);
        self.rotor_y_um.push(y);
        self.film_force_n.push(f);
        self.coil_current_a.push(u);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::StepMetrics;
    use crate::paper::TABLE4;

    /// Table 4 through the in-process loop, against docs/REFERENCE.md section 1
    /// (2 % on tr and ts, 0.3 points on Mp, as the FMUs are held to).
    #[test]
    fn reproduces_table4_in_process() {
        let exp = StepExperiment::default();
        for row in TABLE4 {
            let config = PidConfig::paper_row(&row);
            let traj = simulate(&mut IdentifiedPlant::paper(), &config, &exp);
            let m =
                StepMetrics::from_response(&traj.time_s, &traj.rotor_y_um, exp.setpoint_um, 0.0);
            let tr = m.rise_time_s.unwrap();
            let ts = m.settling_time_s.unwrap();
            assert!(
                (tr / row.reference_rise_time_s - 1.0).abs() < 0.02,
                "{} tr {tr}",
                row.controller
            );
            assert!(
                (ts / row.reference_settling_time_s - 1.0).abs() < 0.02,
                "{} ts {ts}",
                row.controller
            );
            assert!(
                (m.overshoot_percent - row.reference_overshoot_percent).abs() < 0.3,
                "{} Mp {}",
                row.controller,
                m.overshoot_percent
            );
            let itae_unit = m.itae / exp.setpoint_um;
            assert!(
                (itae_unit / row.reference_itae_unit_step - 1.0).abs() < 0.01,
                "{} ITAE {itae_unit}",
                row.controller
            );
        }
    }

    #[test]
    fn streamed_itae_equals_the_trajectory_itae_to_the_bit() {
        let exp = StepExperiment {
            step_time_s: 0.05,
            stop_time_s: 1.0,
            ..Default::default()
        };
        for row in TABLE4 {
            let config = PidConfig::paper_row(&row);
            let traj = simulate(&mut IdentifiedPlant::paper(), &config, &exp);
            let m = StepMetrics::from_response(
                &traj.time_s,
                &traj.rotor_y_um,
                exp.setpoint_um,
                exp.step_time_s,
            );
            let streamed = itae(&mut IdentifiedPlant::paper(), &config, &exp);
            assert_eq!(streamed.to_bits(), m.itae.to_bits(), "{}", row.controller);
        }
    }

    /// The AVX2 build of the loop (where the CPU has it) and the portable one
    /// give the same bits.
    #[test]
    fn every_build_of_the_loop_gives_the_same_bits() {
        let exp = StepExperiment {
            stop_time_s: 0.5,
            ..Default::default()
        };
        for row in TABLE4 {
            let config = PidConfig::paper_row(&row);
            let mut itae_portable = crate::metrics::Itae::new(exp.setpoint_um, exp.step_time_s);
            run_portable(
                &mut IdentifiedPlant::paper(),
                &config,
                &exp,
                false,
                |t, _, y, _, _| itae_portable.push(t, y),
            );
            let dispatched = itae(&mut IdentifiedPlant::paper(), &config, &exp);
            assert_eq!(dispatched.to_bits(), itae_portable.value().to_bits());
        }
    }

    #[test]
    fn step_count_covers_stop_time() {
        let e = StepExperiment {
            stop_time_s: 1.0,
            step_s: 0.3,
            ..Default::default()
        };
        assert_eq!(e.step_count(), 4);
        assert_eq!(e.time_at(4), 1.0);
        assert_eq!(StepExperiment::default().step_count(), 50_000);
    }
}
