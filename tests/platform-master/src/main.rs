//! platform-master: the Table 4 closed loop of the two FMUs (the sampled
//! loop of `mrf-tools simulate`, in the same calling order as
//! mrf_tools::master::ClosedLoop), a few refused-call probes, and a check
//! that this platform's standard library unwinds. It is cross-built for each
//! platform the FMUs ship for and run there (wine, qemu-aarch64), so that an
//! FMU binary for Windows or ARM runs on what it was built for.
//!
//! ```text
//! platform-master loop --fmi 2|3 --plant LIB TOKEN --controller LIB TOKEN
//!     --vrs PLANT_IN,PLANT_OUT,SETPOINT,MEASUREMENT,CONTROLLER_OUT --out FILE
//!     [--stop-time 5] [--step 1e-4] [--setpoint 10]
//!     [--save-at K PREFIX] [--restore-at K PREFIX]
//! platform-master probe --fmi 2|3 --fmu LIB TOKEN
//! platform-master unwind
//! ```
//! `loop` writes one line per communication point k: `k t y u` with t, the
//! plant's output y and the controller's output u as the hex bits of the f64,
//! so the caller compares platforms bit for bit. `--save-at K PREFIX` writes
//! both FMU states, serialized, at point k = K to PREFIX.plant and
//! PREFIX.controller; `--restore-at K PREFIX` initializes, restores them and
//! goes on from point K.

mod fmi;

use fmi::{Fmi2, Fmi3, Instance};
use std::io::Write;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("loop") => run_loop(&args[1..]),
        Some("probe") => probe(&args[1..]),
        Some("unwind") => unwind(),
        _ => Err(
            "usage: platform-master loop|probe|unwind ... (see the crate's documentation)".into(),
        ),
    };
    if let Err(e) = result {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

/// `--name v1 v2 ...`: the `count` values after `--name`, if it is given.
fn option<'a>(
    args: &'a [String],
    name: &str,
    count: usize,
) -> Result<Option<&'a [String]>, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(None),
        Some(i) => args
            .get(i + 1..i + 1 + count)
            .map(Some)
            .ok_or_else(|| format!("{name} wants {count} value(s)")),
    }
}

fn required<'a>(args: &'a [String], name: &str, count: usize) -> Result<&'a [String], String> {
    option(args, name, count)?.ok_or_else(|| format!("{name} is required"))
}

fn number<T: std::str::FromStr>(text: &str, what: &str) -> Result<T, String> {
    text.parse()
        .map_err(|_| format!("{what}: {text:?} is not a number"))
}

fn number_or<T: std::str::FromStr>(args: &[String], name: &str, default: T) -> Result<T, String> {
    match option(args, name, 1)? {
        Some(v) => number(&v[0], name),
        None => Ok(default),
    }
}

fn instantiate(
    version: &str,
    lib: &str,
    token: &str,
    name: &str,
) -> Result<Box<dyn Instance>, String> {
    Ok(match version {
        "2" => Box::new(Fmi2::instantiate(lib, token, name)?),
        "3" => Box::new(Fmi3::instantiate(lib, token, name)?),
        other => return Err(format!("--fmi {other}: 2 or 3")),
    })
}

/// Value references the loop couples.
struct Wiring {
    plant_input: u32,
    plant_output: u32,
    setpoint: u32,
    measurement: u32,
    controller_output: u32,
}

fn wiring(args: &[String]) -> Result<Wiring, String> {
    let text = &required(args, "--vrs", 1)?[0];
    let vrs = text
        .split(',')
        .map(|v| number::<u32>(v, "--vrs"))
        .collect::<Result<Vec<_>, _>>()?;
    let [plant_input, plant_output, setpoint, measurement, controller_output] = vrs[..] else {
        return Err(format!("--vrs {text}: five value references"));
    };
    Ok(Wiring {
        plant_input,
        plant_output,
        setpoint,
        measurement,
        controller_output,
    })
}

/// The communication point k, computed from k (as StepExperiment::time_at).
fn time_at(k: usize, step_s: f64, stop_s: f64) -> f64 {
    (k as f64 * step_s).min(stop_s)
}

fn run_loop(args: &[String]) -> Result<(), String> {
    let version = &required(args, "--fmi", 1)?[0];
    let plant_args = required(args, "--plant", 2)?;
    let controller_args = required(args, "--controller", 2)?;
    let w = wiring(args)?;
    let out = &required(args, "--out", 1)?[0];
    let stop_s: f64 = number_or(args, "--stop-time", 5.0)?;
    let step_s: f64 = number_or(args, "--step", 1e-4)?;
    let setpoint_um: f64 = number_or(args, "--setpoint", 10.0)?;
    let save = option(args, "--save-at", 2)?;
    let restore = option(args, "--restore-at", 2)?;
    let mut plant = instantiate(version, &plant_args[0], &plant_args[1], "plant")?;
    let mut controller = instantiate(
        version,
        &controller_args[0],
        &controller_args[1],
        "controller",
    )?;
    // As mrf_tools::master::ClosedLoop::run_observed, with the step at t = 0.
    plant.enter_initialization(stop_s)?;
    controller.enter_initialization(stop_s)?;
    let mut y = [0.0];
    let mut u = [0.0];
    plant.get(&[w.plant_output], &mut y)?;
    controller.set(&[w.setpoint, w.measurement], &[setpoint_um, y[0]])?;
    plant.exit_initialization()?;
    controller.exit_initialization()?;
    let mut first = 0;
    if let Some(r) = restore {
        first = number(&r[0], "--restore-at")?;
        let read = |suffix: &str| {
            let path = format!("{}.{suffix}", r[1]);
            std::fs::read(&path).map_err(|e| format!("cannot read {path}: {e}"))
        };
        plant.restore_state(&read("plant")?)?;
        controller.restore_state(&read("controller")?)?;
    }
    let save_at = save
        .map(|s| number::<usize>(&s[0], "--save-at"))
        .transpose()?;
    let n = ((stop_s / step_s) - 1e-9).ceil().max(0.0) as usize;
    let mut lines = String::new();
    for k in first..=n {
        if save_at == Some(k) {
            let prefix = &save.expect("save_at comes from --save-at")[1];
            for (suffix, instance) in [("plant", &mut plant), ("controller", &mut controller)] {
                let path = format!("{prefix}.{suffix}");
                std::fs::write(&path, instance.save_state()?)
                    .map_err(|e| format!("cannot write {path}: {e}"))?;
            }
        }
        let t = time_at(k, step_s, stop_s);
        plant.get(&[w.plant_output], &mut y)?;
        controller.get(&[w.controller_output], &mut u)?;
        lines.push_str(&format!(
            "{k} {:016x} {:016x} {:016x}\n",
            t.to_bits(),
            y[0].to_bits(),
            u[0].to_bits()
        ));
        controller.set(&[w.setpoint, w.measurement], &[setpoint_um, y[0]])?;
        plant.set(&[w.plant_input], &u)?;
        if k < n {
            let h = time_at(k + 1, step_s, stop_s) - t;
            plant.do_step(t, h)?;
            controller.do_step(t, h)?;
        }
    }
    plant.terminate()?;
    controller.terminate()?;
    let mut file = std::fs::File::create(out).map_err(|e| format!("cannot write {out}: {e}"))?;
    file.write_all(lines.as_bytes())
        .map_err(|e| format!("cannot write {out}: {e}"))?;
    println!(
        "{} communication points, y({stop_s}) = {} um",
        n + 1 - first,
        y[0]
    );
    Ok(())
}

/// Calls an FMU must refuse, each with a message; prints one line per probe
/// (`probe NAME: refused: MESSAGE` or `probe NAME: ACCEPTED`), the same on
/// every platform for the same FMU.
fn probe(args: &[String]) -> Result<(), String> {
    let version = &required(args, "--fmi", 1)?[0];
    let fmu = required(args, "--fmu", 2)?;
    // A refusal's error holds the FMU's last log message.
    let report = |name: &str, outcome: Result<(), String>| match outcome {
        Ok(()) => println!("probe {name}: ACCEPTED"),
        Err(e) => println!("probe {name}: refused: {e}"),
    };
    match instantiate(version, &fmu[0], "{not-this-fmu}", "wrong-token") {
        Ok(_) => println!("probe wrong-token: ACCEPTED"),
        Err(e) => println!("probe wrong-token: refused: {e}"),
    }
    let mut instance = instantiate(version, &fmu[0], &fmu[1], "probe")?;
    let outcome = instance.do_step(0.0, 1e-4);
    report("step-before-initialization", outcome);
    instance.enter_initialization(1.0)?;
    let outcome = instance.get(&[u32::MAX], &mut [0.0]);
    report("unknown-value-reference", outcome);
    instance.exit_initialization()?;
    let outcome = instance.do_step(0.0, -1.0);
    report("negative-step", outcome);
    let outcome = instance.restore_state(b"not a serialized FMU state");
    report("foreign-state-bytes", outcome);
    Ok(())
}

/// The FMUs catch panics at every C entry point (catch_unwind, panic =
/// "unwind"); this checks that the standard library built for this
/// platform unwinds, the same std the FMU binaries were linked with.
fn unwind() -> Result<(), String> {
    std::panic::set_hook(Box::new(|_| {}));
    let caught = std::panic::catch_unwind(|| {
        let values: Vec<u32> = Vec::new();
        // An index out of bounds panics in the standard library itself.
        values[std::hint::black_box(3)]
    });
    match caught {
        Err(_) => {
            println!("unwind: panic caught");
            Ok(())
        }
        Ok(v) => Err(format!("no panic (got {v})")),
    }
}
