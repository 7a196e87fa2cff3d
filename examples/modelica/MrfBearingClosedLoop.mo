within ;
model MrfBearingClosedLoop
  "The paper's loop of the two FMUs under Model Exchange: 10 um setpoint step at t = 0, IGWO gains of Table 4 (see docs/modelica.md)"
  // The two classes are the wrappers that OpenModelica's importFMU (OMEdit: File > Import > FMU)
  // generates for target/fmu/MrfBearingPlant.fmu and target/fmu/IgwoPidController.fmu, as
  // <modelIdentifier>_me_FMU, with input and output connectors named after the FMU variables.
  MrfBearingPlant_me_FMU plant "Identified plant (model = transfer_function): coil current -> rotor displacement"
    annotation (Placement(transformation(extent = {{20, -10}, {40, 10}})));
  IgwoPidController_me_FMU controller(Kp = 800, Ki = 0.001, Kd = 144.66)
    "The continuous PID, derivative on the measurement"
    annotation (Placement(transformation(extent = {{-20, -10}, {0, 10}})));
  Modelica.Blocks.Sources.Step setpoint(height = 10, startTime = 0) "Setpoint of rotor_y, um"
    annotation (Placement(transformation(extent = {{-60, 20}, {-40, 40}})));
  Modelica.Blocks.Sources.Constant load(k = 1000) "Downward load W on the disk, N (the paper's)"
    annotation (Placement(transformation(extent = {{-20, -50}, {0, -30}})));
equation
  connect(setpoint.y, controller.setpoint);
  connect(plant.rotor_y, controller.measurement);
  // Model Exchange only (Co-Simulation ignores it): the derivative term is -Kd measurement_rate.
  connect(plant.rotor_y_rate, controller.measurement_rate);
  connect(controller.coil_current, plant.coil_current);
  connect(load.y, plant.external_load);
  annotation (experiment(StartTime = 0, StopTime = 5, Tolerance = 1e-8, Interval = 1e-3));
end MrfBearingClosedLoop;
