//! The plant's physics models through the C API of the shipped
//! binary: the Integer and enumeration parameters, their refusals, a journal
//! touching its bearing, and FMU states of the nonlinear model.

use integration_tests::plant_fmu;
use integration_tests::raw_api::{Api, ERROR, OK};
use mrf_tools::importer::Fmu;
use mrf_tools::master::initialize;

#[test]
fn integer_and_enumeration_parameters_are_checked() {
    let api = Api::load(plant_fmu());
    let c = api.new_instance();
    let (model, n_theta, n_z) = (api.vr("model"), api.vr("grid.n_theta"), api.vr("grid.n_z"));
    let (clearance, load) = (api.vr("bearing.radial_clearance"), api.vr("external_load"));
    unsafe {
        api.assert_refused(
            (api.set_integer)(c, &model, 1, &7),
            "model = 7 refused: not an item of PlantModel (1 = transfer_function, 2 = linearized, 3 = nonlinear)",
        );
        api.assert_refused(
            (api.set_integer)(c, &n_theta, 1, &4),
            "grid.n_theta = 4 refused: outside its range [8, 1440]",
        );
        api.assert_refused(
            (api.set_real)(c, &clearance, 1, &0.0),
            "bearing.radial_clearance = 0 m refused",
        );
        api.assert_refused(
            (api.set_real)(c, &model, 1, &3.0),
            "model (value reference 51) is an Integer, not a Real",
        );
        assert_eq!((api.set_integer)(c, &model, 1, &3), OK);
        assert_eq!(
            (api.set_integer)(c, [n_theta, n_z].as_ptr(), 2, [36, 7].as_ptr()),
            OK
        );
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.enter_initialization_mode)(c), OK);
        assert_eq!(
            (api.exit_initialization_mode)(c),
            OK,
            "{:?}",
            api.sink.take()
        );
        let mut read = 0;
        assert_eq!((api.get_integer)(c, &model, 1, &mut read), OK);
        assert_eq!(read, 3);
        api.assert_refused(
            (api.set_integer)(c, &model, 1, &1),
            "can only be set before fmi2ExitInitializationMode",
        );
        assert_eq!((api.do_step)(c, 0.0, 1e-3, 1), OK);
        let eps = api.get1(c, api.vr("eccentricity_ratio"));
        assert!((0.3..0.9).contains(&eps), "{eps}");
        // 1 MN on the disk: the journals are pressed into the bearings.
        assert_eq!((api.set_real)(c, &load, 1, &1e6), OK);
        let status = (api.do_step)(c, 1e-3, 0.05, 1);
        let log = api.sink.take().join("\n");
        assert_eq!(status, ERROR, "{log}");
        assert!(log.contains("touches the bearing"), "{log}");
        // fmi2Reset recovers: the same instance initializes and runs again.
        assert_eq!((api.reset)(c), OK);
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!((api.enter_initialization_mode)(c), OK);
        assert_eq!(
            (api.exit_initialization_mode)(c),
            OK,
            "{:?}",
            api.sink.take()
        );
        assert_eq!((api.do_step)(c, 0.0, 1e-3, 1), OK);
        (api.free_instance)(c);
    }
}

/// A serialized nonlinear state (film pressures and Jacobian included)
/// continues bit for bit in a fresh instance.
#[test]
fn nonlinear_state_continues_in_a_fresh_instance() {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let params: Vec<(String, String)> = [
        ("model", "nonlinear"),
        ("grid.n_theta", "36"),
        ("grid.n_z", "7"),
        ("rotor.unbalance", "0.05"),
        ("coil.time_constant", "0.01"),
    ]
    .iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    let (current, y1) = (fmu.vr("coil_current").unwrap(), fmu.vr("y1").unwrap());
    let h = 1e-3;
    let run = |slave: &mut mrf_tools::importer::Slave<'_>, from: usize, to: usize| -> Vec<u64> {
        (from..to)
            .map(|k| {
                slave.do_step(k as f64 * h, h).unwrap();
                slave.get_real1(y1).unwrap().to_bits()
            })
            .collect()
    };
    let mut a = fmu.instantiate("a", false).unwrap();
    initialize(&mut a, 1.0, &params).unwrap();
    a.set_real(&[current], &[0.5]).unwrap();
    run(&mut a, 0, 20);
    let bytes = a.serialize_state().unwrap();
    let expected = run(&mut a, 20, 30);
    let mut b = fmu.instantiate("b", false).unwrap();
    initialize(&mut b, 1.0, &params).unwrap();
    b.restore_serialized_state(&bytes).unwrap();
    assert_eq!(run(&mut b, 20, 30), expected);
    // The current lifted the journal, and the lag let it rise gradually.
    assert!(f64::from_bits(expected[9]) > f64::from_bits(expected[0]));
}

/// Nonlinear instances on several threads see nothing of each other: each
/// gives what it gives alone.
#[test]
fn nonlinear_instances_on_threads_match_sequential_runs() {
    let fmu = Fmu::load(&plant_fmu()).unwrap();
    let run = |current: f64| -> Vec<u64> {
        let mut s = fmu.instantiate("t", false).unwrap();
        let params: Vec<(String, String)> = [
            ("model", "nonlinear"),
            ("grid.n_theta", "24"),
            ("grid.n_z", "5"),
        ]
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
        initialize(&mut s, 1.0, &params).unwrap();
        let (i, y1) = (fmu.vr("coil_current").unwrap(), fmu.vr("y1").unwrap());
        s.set_real(&[i], &[current]).unwrap();
        (0..20)
            .map(|k| {
                s.do_step(k as f64 * 1e-3, 1e-3).unwrap();
                s.get_real1(y1).unwrap().to_bits()
            })
            .collect()
    };
    let currents = [0.0, 0.5, 1.0, 2.0];
    let sequential: Vec<_> = currents.iter().map(|&c| run(c)).collect();
    let threaded: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = currents
            .iter()
            .map(|&c| scope.spawn(move || run(c)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(sequential, threaded);
    assert_ne!(sequential[0], sequential[3], "the current matters");
}
