"""The paper's closed loop of the two FMUs, driven by fmpy as a Co-Simulation master.

10 um setpoint step at t = 0, communication step 1e-4 s, 5 s, the IGWO gains of Table 4.
From the repository root, after `cargo run --release -p mrf-tools -- bundle` and `pip install fmpy`:

    python3 examples/fmpy_closed_loop.py            # or: ... examples/fmpy_closed_loop.py path/to/fmu-dir
"""

import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

FMU_DIR = sys.argv[1] if len(sys.argv) > 1 else "target/fmu"
SETPOINT_UM, STEP_S, STOP_S = 10.0, 1e-4, 5.0
# Both FMUs are unpacked in here, which is removed at the end (also if the run fails).
unpacked = tempfile.TemporaryDirectory(prefix="fmpy_closed_loop-")


def open_fmu(model_identifier):
    """Instantiates one FMU and leaves it in Initialization Mode; returns it with its value references."""
    path = f"{FMU_DIR}/{model_identifier}.fmu"
    description = read_model_description(path)
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=extract(path, f"{unpacked.name}/{model_identifier}"),
                    modelIdentifier=model_identifier, instanceName=model_identifier)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0, stopTime=STOP_S)
    fmu.enterInitializationMode()
    return fmu, {v.name: v.valueReference for v in description.modelVariables}


plant, p = open_fmu("MrfBearingPlant")
controller, c = open_fmu("IgwoPidController")
controller.setReal([c["Kp"], c["Ki"], c["Kd"]], [800.0, 0.001, 144.66])  # Table 4, IGWO (also the defaults)
controller.setReal([c["setpoint"], c["measurement"]], [SETPOINT_UM, plant.getReal([p["rotor_y"]])[0]])
plant.exitInitializationMode()
controller.exitInitializationMode()

steps = int(round(STOP_S / STEP_S))
rotor_y_um = np.empty(steps + 1)
for k in range(steps + 1):
    # At each communication point: read both outputs, set both inputs, step both (FMI 2.0, 4.2.4).
    rotor_y_um[k] = plant.getReal([p["rotor_y"]])[0]
    current_a = controller.getReal([c["coil_current"]])[0]
    controller.setReal([c["setpoint"], c["measurement"]], [SETPOINT_UM, rotor_y_um[k]])
    plant.setReal([p["coil_current"]], [current_a])
    if k < steps:
        plant.doStep(k * STEP_S, STEP_S)
        controller.doStep(k * STEP_S, STEP_S)
for fmu in (plant, controller):
    fmu.terminate()
    fmu.freeInstance()  # also unloads the binary, before its folder goes
unpacked.cleanup()

# Step metrics at the sample points (1e-4 s resolution): rise time 10-90 %, overshoot, 2 % settling time.
t_s = np.arange(steps + 1) * STEP_S
relative = rotor_y_um / SETPOINT_UM
rise_s = t_s[np.argmax(relative >= 0.9)] - t_s[np.argmax(relative >= 0.1)]
overshoot_pct = (relative.max() - 1.0) * 100.0
settling_s = t_s[np.nonzero(np.abs(relative - 1.0) > 0.02)[0][-1] + 1]
print(f"tr = {rise_s:.4f} s, Mp = {overshoot_pct:.2f} %, ts = {settling_s:.4f} s, "
      f"rotor_y({STOP_S:g} s) = {rotor_y_um[-1]:.4f} um")
