//! The FMU's variables and its `modelDescription.xml` (FMI 2.0, co-simulation; the FMI
//! 2.0.x standard, section 2.2 for the description schema, 4.3 for the co-simulation element).

use squall::atmosphere::DisturbanceRecord;
use std::fmt::Write as _;

/// The model identifier: the FMU's shared library is `binaries/<platform>/squall.so`.
pub const MODEL_IDENTIFIER: &str = "squall";

/// The GUID the description and the library share (`fmi2Instantiate` checks it).
pub const GUID: &str = concat!("{5a3c9e1e-2b7d-4f0a-9c61-squall-", env!("CARGO_PKG_VERSION"), "}");

/// Value reference of the `scenario` string parameter.
pub const VR_SCENARIO: u32 = 0;
/// Value reference of the `seed` integer parameter.
pub const VR_SEED: u32 = 1;
/// Value reference of the first real input; the inputs are consecutive.
pub const VR_FIRST_INPUT: u32 = 0;
/// Value reference of the first real output; the outputs are consecutive.
pub const VR_FIRST_OUTPUT: u32 = 100;

/// The real inputs (the columns of a `squall atmosphere` trajectory after `t_s`) with their
/// units and descriptions.
pub const INPUTS: [(&str, &str, &str); 9] = [
    ("x_m", "m", "c.g. position north in F_E"),
    ("y_m", "m", "c.g. position east in F_E"),
    ("z_m", "m", "c.g. position down in F_E (height = -z)"),
    ("vn_m_s", "m/s", "ground velocity north"),
    ("ve_m_s", "m/s", "ground velocity east"),
    ("vd_m_s", "m/s", "ground velocity down"),
    ("roll_rad", "rad", "roll angle (3-2-1 Euler sequence)"),
    ("pitch_rad", "rad", "pitch angle"),
    ("yaw_rad", "rad", "yaw angle"),
];

/// Units of the outputs, in the order of `DisturbanceRecord::COLUMNS` ("" = dimensionless).
const OUTPUT_UNITS: [&str; 14] =
    ["m/s", "m/s", "m/s", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad/s", "m/s2", "m/s2", "m/s2", ""];

/// `modelDescription.xml` of the squall FMU.
pub fn model_description_xml() -> String {
    let mut x = String::new();
    let version = env!("CARGO_PKG_VERSION");
    let _ = write!(
        x,
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="squall" guid="{GUID}"
  description="squall atmosphere (Robinson and Reid 1990): wind, gust rates and F-factor along the aircraft's path"
  generationTool="squall-ffi {version}" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="60" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="scenario" valueReference="{VR_SCENARIO}" causality="parameter" variability="fixed" initial="exact"
      description="path of a scenario TOML (its [atmosphere] section); empty: the bundled resources/default.toml">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="seed" valueReference="{VR_SEED}" causality="parameter" variability="fixed" initial="exact"
      description="seed of the turbulence realisation">
      <Integer start="1"/>
    </ScalarVariable>
"#
    );
    for (k, (name, unit, description)) in INPUTS.iter().enumerate() {
        let vr = VR_FIRST_INPUT + k as u32;
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{name}" valueReference="{vr}" causality="input" variability="continuous" description="{description}">
      <Real unit="{unit}" start="0"/>
    </ScalarVariable>"#
        );
    }
    for (k, name) in DisturbanceRecord::COLUMNS.iter().enumerate() {
        let vr = VR_FIRST_OUTPUT + k as u32;
        let unit = match OUTPUT_UNITS[k] {
            "" => String::new(),
            u => format!(r#" unit="{u}""#),
        };
        let _ = writeln!(
            x,
            r#"    <ScalarVariable name="{name}" valueReference="{vr}" causality="output" variability="discrete" initial="calculated">
      <Real{unit}/>
    </ScalarVariable>"#
        );
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let first_output_index = 2 + INPUTS.len() + 1;
    let outputs = first_output_index..first_output_index + DisturbanceRecord::COLUMNS.len();
    for i in outputs.clone() {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for i in outputs {
        let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_description_lists_every_variable_once_with_units() {
        let x = model_description_xml();
        assert_eq!(x.matches("<ScalarVariable ").count(), 2 + 9 + 14);
        assert_eq!(x.matches("<Unknown index=").count(), 2 * 14);
        for name in DisturbanceRecord::COLUMNS.iter().chain(INPUTS.iter().map(|i| &i.0)) {
            assert_eq!(x.matches(&format!("name=\"{name}\"")).count(), 1, "{name}");
        }
        assert!(x.contains(r#"name="wind_north_m_s" valueReference="100""#));
        assert!(x.contains(r#"<Unknown index="12"/>"#) && x.contains(r#"<Unknown index="25"/>"#));
        assert!(!x.contains("<Unknown index=\"26\""));
        assert!(x.contains(GUID));
    }
}
