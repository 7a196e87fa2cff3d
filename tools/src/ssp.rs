//! An SSP 1.0 package (System Structure and Parameterization) of the closed
//! loop: `SystemStructure.ssd` plus both FMUs under `resources/`, so that SSP
//! importers such as libcosim can load and run the paper's experiment.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The system structure: plant.rotor_y -> controller.measurement,
/// controller.coil_current -> plant.coil_current, setpoint bound to
/// `setpoint_um`, fixed step `step_s` (libcosim's OSP annotation).
pub fn system_structure(setpoint_um: f64, stop_time_s: f64, step_s: f64) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
    xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"
    name="MrfBearingClosedLoop" version="1.0">
  <ssd:System name="closed_loop" description="Active MRF bearing with the IGWO-PID controller (paper Figure 11)">
    <ssd:Elements>
      <ssd:Component name="plant" source="resources/MrfBearingPlant.fmu">
        <ssd:Connectors>
          <ssd:Connector name="coil_current" kind="input"><ssc:Real unit="A"/></ssd:Connector>
          <ssd:Connector name="rotor_y" kind="output"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="film_force" kind="output"><ssc:Real unit="N"/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
      <ssd:Component name="controller" source="resources/IgwoPidController.fmu">
        <ssd:Connectors>
          <ssd:Connector name="setpoint" kind="input"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="measurement" kind="input"><ssc:Real unit="um"/></ssd:Connector>
          <ssd:Connector name="coil_current" kind="output"><ssc:Real unit="A"/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="step">
                <ssv:Parameters>
                  <ssv:Parameter name="setpoint"><ssv:Real value="{setpoint_um}"/></ssv:Parameter>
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
  </ssd:System>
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
    let ssd = system_structure(mrf_models::paper::SETPOINT_UM, 5.0, 1e-4);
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
