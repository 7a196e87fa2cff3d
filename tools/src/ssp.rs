//! An SSP 1.0 package (System Structure and Parameterization) of the closed
//! loop: `SystemStructure.ssd` plus both FMUs under `resources/`, so that SSP
//! importers (libcosim, OMSimulator, ecos, fmpy) can load and run the
//! paper's experiment.

use anyhow::{Context, Result};
use mrf_models::paper::{Table4Row, IGWO, SETPOINT_UM};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The MIME type of an FMU component. SSP 1.0 makes it the default of
/// `ssd:Component@type`, but OMSimulator's import drops a component whose
/// `type` is not written out.
pub const FMU_COMPONENT_TYPE: &str = "application/x-fmu-sharedlibrary";

/// The system structure: plant.rotor_y -> controller.measurement,
/// controller.coil_current -> plant.coil_current, the controller's setpoint
/// and gains (`row`) bound inline, the fixed communication step `step_s` where
/// each importer looks for it: libcosim in its `com.opensimulationplatform`
/// annotation of the DefaultExperiment, OMSimulator in its `org.openmodelica`
/// annotation of the System (`oms:FixedStepMaster@stepSize`; without it
/// OMSimulator steps at 1e-3 s). SSP 1.0's DefaultExperiment itself has only
/// start and stop times. The units the connectors name are declared.
pub fn system_structure(
    row: &Table4Row,
    setpoint_um: f64,
    stop_time_s: f64,
    step_s: f64,
) -> String {
    let Table4Row { kp, ki, kd, .. } = row;
    let controller_name = row.controller;
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"
    xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
    name="MrfBearingClosedLoop" version="1.0">
  <ssd:System name="closed_loop" description="Active MRF bearing with the IGWO-PID controller (paper Figure 11)">
    <ssd:Elements>
      <ssd:Component name="plant" type="{FMU_COMPONENT_TYPE}" source="resources/MrfBearingPlant.fmu">
        <ssd:Connectors>
          <ssd:Connector name="coil_current" kind="input"><ssc:Real unit="A"/></ssd:Connector>
          <ssd:Connector name="rotor_y" kind="output"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="film_force" kind="output"><ssc:Real unit="N"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="controller" type="{FMU_COMPONENT_TYPE}" source="resources/IgwoPidController.fmu">
        <ssd:Connectors>
          <ssd:Connector name="setpoint" kind="input"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="measurement" kind="input"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="coil_current" kind="output"><ssc:Real unit="A"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="step" description="{controller_name} of Table 4, {setpoint_um} um setpoint step at t = 0">
                <ssv:Parameters>
                  <ssv:Parameter name="setpoint"><ssv:Real value="{setpoint_um}"/></ssv:Parameter>
                  <ssv:Parameter name="Kp"><ssv:Real value="{kp}"/></ssv:Parameter>
                  <ssv:Parameter name="Ki"><ssv:Real value="{ki}"/></ssv:Parameter>
                  <ssv:Parameter name="Kd"><ssv:Real value="{kd}"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="plant" startConnector="rotor_y" endElement="controller" endConnector="measurement"/>
      <ssd:Connection startElement="controller" startConnector="coil_current" endElement="plant" endConnector="coil_current"/>
    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations>
          <oms:SimulationInformation>
            <oms:FixedStepMaster description="oms-ma" stepSize="{step_s}" absoluteTolerance="1e-4" relativeTolerance="1e-4"/>
          </oms:SimulationInformation>
        </oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:Units>
    <ssc:Unit name="um"><ssc:BaseUnit m="1" factor="1e-6"/></ssc:Unit>
    <ssc:Unit name="A"><ssc:BaseUnit A="1"/></ssc:Unit>
    <ssc:Unit name="N"><ssc:BaseUnit kg="1" m="1" s="-2"/></ssc:Unit>
  </ssd:Units>
  <ssd:DefaultExperiment startTime="0" stopTime="{stop_time_s}">
    <ssd:Annotations>
      <ssc:Annotation type="com.opensimulationplatform">
        <osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="{step_s}"/></osp:Algorithm>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#
    )
}

/// Writes `<out_dir>/closed_loop.ssp` (a zip) and, beside it, the unpacked
/// folder `<out_dir>/closed_loop/` (some importers take the .ssd path).
pub fn write(fmu_dir: &Path, out_dir: &Path) -> Result<(PathBuf, PathBuf)> {
    let ssd = system_structure(&IGWO, SETPOINT_UM, 5.0, 1e-4);
    let (plant, controller) = crate::bundle::fmu_paths(fmu_dir);
    let folder = out_dir.join("closed_loop");
    std::fs::create_dir_all(folder.join("resources"))?;
    std::fs::write(folder.join("SystemStructure.ssd"), &ssd)?;
    let archive = out_dir.join("closed_loop.ssp");
    let mut zip = zip::ZipWriter::new(
        std::fs::File::create(&archive)
            .with_context(|| format!("cannot write {}", archive.display()))?,
    );
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("SystemStructure.ssd", options)?;
    zip.write_all(ssd.as_bytes())?;
    for fmu in [&plant, &controller] {
        let name = fmu
            .file_name()
            .context("FMU path")?
            .to_string_lossy()
            .into_owned();
        let bytes = std::fs::read(fmu).with_context(|| {
            format!("{} is missing: run `mrf-tools bundle` first", fmu.display())
        })?;
        std::fs::write(folder.join("resources").join(&name), &bytes)?;
        zip.start_file(format!("resources/{name}"), options)?;
        zip.write_all(&bytes)?;
    }
    zip.finish()?;
    Ok((archive, folder.join("SystemStructure.ssd")))
}
