//! modelDescription.xml, generated from the variable tables (the same ones the binary
//! resolves value references with).

use super::variables::{station_vr, Access, VarDef, ENUMERATIONS, MODEL_IDENTIFIER, MODEL_NAME, STATION_VARIABLES, UNITS, VARIABLES};
use std::fmt::Write as _;

/// Log categories the FMU knows (fmi2SetDebugLogging).
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logStatusWarning", "warnings"),
    ("logStatusDiscard", "steps that were discarded"),
    ("logStatusError", "errors"),
    ("logStatusFatal", "fatal errors"),
    ("logAll", "everything, including instantiation, initialisation and step details"),
];

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// One expanded scalar variable.
pub struct Scalar {
    pub name: String,
    pub vr: u32,
    pub def: &'static VarDef,
    pub description: String,
}

/// All scalar variables in modelDescription order (index = position + 1).
pub fn scalars(stations: usize, station_s: &[f64]) -> Vec<Scalar> {
    let mut v = Vec::new();
    let expand = |v: &mut Vec<Scalar>, d: &'static VarDef, base: String, vr0: u32, desc: String| {
        if d.size == 0 {
            v.push(Scalar { name: base, vr: vr0, def: d, description: desc });
        } else {
            for k in 0..d.size {
                v.push(Scalar { name: format!("{base}[{}]", k + 1), vr: vr0 + k, def: d, description: desc.clone() });
            }
        }
    };
    for d in VARIABLES {
        expand(&mut v, d, d.name.to_string(), d.vr, d.description.to_string());
    }
    for i in 0..stations {
        for d in STATION_VARIABLES {
            let at = station_s.get(i).map(|s| format!(" (station {} at s = {s:.4} m)", i + 1)).unwrap_or_default();
            expand(&mut v, d, format!("aero[{}].{}", i + 1, d.name), station_vr(d, i, 0), format!("{}{at}", d.description));
        }
    }
    v
}

/// The complete modelDescription.xml.
pub fn model_description(guid: &str, description: &str, stations: usize, station_s: &[f64]) -> String {
    let vars = scalars(stations, station_s);
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{}" description="{}" generationTool="ffr-blade {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        esc(MODEL_NAME),
        esc(guid),
        esc(description),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>"#
    );
    x.push_str("  <UnitDefinitions>\n");
    for (name, exps) in UNITS {
        let attrs: String = exps.iter().map(|(b, e)| format!(r#" {b}="{e}""#)).collect();
        let _ = writeln!(x, r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#, esc(name));
    }
    x.push_str("  </UnitDefinitions>\n");
    if !ENUMERATIONS.is_empty() {
        x.push_str("  <TypeDefinitions>\n");
    }
    for (name, items) in ENUMERATIONS {
        let _ = writeln!(x, r#"    <SimpleType name="{name}">"#);
        x.push_str("      <Enumeration>\n");
        for (i, it) in items.iter().enumerate() {
            let _ = writeln!(x, r#"        <Item name="{it}" value="{}"/>"#, i + 1);
        }
        x.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    if !ENUMERATIONS.is_empty() {
        x.push_str("  </TypeDefinitions>\n");
    }
    x.push_str("  <LogCategories>\n");
    for (n, d) in LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{n}" description="{}"/>"#, esc(d));
    }
    x.push_str("  </LogCategories>\n");
    x.push_str(r#"  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>"#);
    x.push_str("\n  <ModelVariables>\n");
    for (idx, s) in vars.iter().enumerate() {
        let d = s.def;
        let initial = match d.causality {
            "calculatedParameter" => r#" initial="calculated""#,
            "parameter" => r#" initial="exact""#,
            _ => "",
        };
        let _ = writeln!(
            x,
            r#"    <!-- index {} -->
    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}"{initial}>"#,
            idx + 1,
            esc(&s.name),
            s.vr,
            esc(&s.description),
            d.causality,
            d.variability
        );
        let mut attrs = String::new();
        if let Some(t) = d.declared_type {
            let _ = write!(attrs, r#" declaredType="{t}""#);
        }
        if let Some(u) = d.unit {
            let _ = write!(attrs, r#" unit="{}""#, esc(u));
        }
        for (k, b) in [("min", d.min), ("max", d.max)] {
            if let Some(b) = b {
                let _ = write!(attrs, r#" {k}="{b}""#);
            }
        }
        if let Some(st) = d.start {
            let v = match d.ty.access() {
                Access::Real => {
                    let f: f64 = st.parse().unwrap_or(0.0);
                    format!("{f:?}")
                }
                _ => st.to_string(),
            };
            let _ = write!(attrs, r#" start="{v}""#);
        }
        let _ = writeln!(x, "      <{}{attrs}/>\n    </ScalarVariable>", d.ty.xml_element());
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    // Dependencies (docs/fmu.md, "Direct feedthrough"): at a communication point the outputs
    // are those of the state the last fmi2DoStep reached, evaluated with the inputs as they
    // are now; the loads depend directly on the inputs the physics makes them depend on (the
    // accelerations through the blade's instantaneous inertia, the velocities, gravity and the
    // station loads), the shaft-frame station motion on the pitch and the rates: each output's
    // `depends_on` in variables.toml, exact fmi2GetDirectionalDerivative for every pair. In
    // Initialization Mode the outputs are those of the initial state, the steady deflection
    // under the inputs set (initial_state = steady): the loads and deflections depend on every
    // input, declared in full (conservative for initial_state = rest); the station velocities
    // are zero there whatever the inputs.
    let all_inputs: Vec<String> =
        vars.iter().enumerate().filter(|(_, s)| s.def.causality == "input").map(|(i, _)| (i + 1).to_string()).collect();
    let all_inputs = all_inputs.join(" ");
    x.push_str("    <Outputs>\n");
    for (i, o) in vars.iter().enumerate().filter(|(_, s)| s.def.causality == "output") {
        let deps: Vec<String> = vars
            .iter()
            .enumerate()
            .filter(|(_, s)| s.def.causality == "input" && o.def.depends_on.contains(&s.def.id))
            .map(|(k, _)| (k + 1).to_string())
            .collect();
        let _ = writeln!(x, r#"      <Unknown index="{}" dependencies="{}"/>"#, i + 1, deps.join(" "));
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    for (i, s) in vars.iter().enumerate().filter(|(_, s)| s.def.causality == "output" || s.def.causality == "calculatedParameter") {
        let deps = if s.def.causality == "output" && s.def.id != "AERO_VEL" { all_inputs.as_str() } else { "" };
        let _ = writeln!(x, r#"      <Unknown index="{}" dependencies="{deps}"/>"#, i + 1);
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// documentation/index.html: the variable table.
pub fn documentation(guid: &str, blade_name: &str, stations: usize, station_s: &[f64]) -> String {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>ffr_blade FMU</title>\n<style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:3px 8px;text-align:left}}</style></head><body>\n<h1>ffr_blade: rotor blade FMU (FMI 2.0 co-simulation)</h1>\n<p>Blade: {}. {} aerodynamic stations. GUID {}.</p>\n<p>Root frame: 1 = x spanwise, 2 = y chordwise toward the leading edge, 3 = z flapwise. Aero loads are per length, interpolated linearly between stations and held constant to the root and the tip. Root loads are those the blade exerts on the hub.</p>\n<table><tr><th>name</th><th>value reference</th><th>causality</th><th>variability</th><th>type</th><th>unit</th><th>start</th><th>description</th></tr>\n",
        esc(blade_name),
        stations,
        esc(guid)
    );
    for s in scalars(stations, station_s) {
        let d = s.def;
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&s.name),
            s.vr,
            d.causality,
            d.variability,
            d.declared_type.unwrap_or(d.ty.xml_element()),
            d.unit.unwrap_or(""),
            d.start.unwrap_or(""),
            esc(&s.description)
        );
    }
    h.push_str("</table>\n</body></html>\n");
    h
}
