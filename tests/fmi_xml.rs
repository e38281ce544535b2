//! modelDescription.xml and the binary's value-reference table come from one definition
//! (modelDescription/variables.toml); this test fails if they disagree.
#![allow(clippy::type_complexity)] // the parsed XML as plain tuples

use ffr_blade::fmi::variables::{resolve, Access, Slot, VarType};
use ffr_blade::fmi::xml::model_description;
use quick_xml::events::Event;
use quick_xml::Reader;

struct XmlVar {
    name: String,
    vr: u32,
    causality: String,
    variability: String,
    ty: String,
}

fn parse(xml: &str) -> (Vec<XmlVar>, Vec<(usize, String)>, Vec<(usize, String)>, String) {
    let mut r = Reader::from_str(xml);
    let mut vars = Vec::new();
    let mut outputs = Vec::new();
    let mut initial = Vec::new();
    let mut in_initial = false;
    let mut guid = String::new();
    let mut current: Option<XmlVar> = None;
    let mut in_outputs = false;
    loop {
        match r.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes()
                        .filter_map(|a| a.ok())
                        .find(|a| a.key.as_ref() == k.as_bytes())
                        .map(|a| a.unescape_value().unwrap().into_owned())
                };
                match e.name().as_ref() {
                    b"fmiModelDescription" => guid = attr("guid").unwrap(),
                    b"ScalarVariable" => {
                        current = Some(XmlVar {
                            name: attr("name").unwrap(),
                            vr: attr("valueReference").unwrap().parse().unwrap(),
                            causality: attr("causality").unwrap(),
                            variability: attr("variability").unwrap(),
                            ty: String::new(),
                        })
                    }
                    b"Real" | b"Integer" | b"Boolean" | b"Enumeration" | b"String" => {
                        if let Some(v) = current.as_mut() {
                            v.ty = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                        }
                    }
                    b"Outputs" => in_outputs = true,
                    b"Unknown" if in_outputs => {
                        outputs.push((attr("index").unwrap().parse().unwrap(), attr("dependencies").expect("dependencies declared")))
                    }
                    b"InitialUnknowns" => in_initial = true,
                    b"Unknown" if in_initial => {
                        initial.push((attr("index").unwrap().parse().unwrap(), attr("dependencies").expect("dependencies declared")))
                    }
                    _ => {}
                }
            }
            Event::End(e) => match e.name().as_ref() {
                b"ScalarVariable" => vars.push(current.take().unwrap()),
                b"Outputs" => in_outputs = false,
                b"InitialUnknowns" => in_initial = false,
                _ => {}
            },
            _ => {}
        }
    }
    (vars, outputs, initial, guid)
}

#[test]
fn xml_and_value_reference_table_agree() {
    for stations in [1usize, 10, 37] {
        let s: Vec<f64> = (0..stations).map(|i| i as f64).collect();
        let xml = model_description("{guid}", "test", stations, &s);
        let (vars, outputs, initial, guid) = parse(&xml);
        assert_eq!(guid, "{guid}");
        // 12 hub inputs, 18 rotor-mode inputs, 12 fixed outputs, 6 shaft-frame root loads,
        // the interface masses (2 × 36) and inertia-free loads (2 × 6), 11 parameters, the
        // station count; per station force 3, moment 3, disp 3, vel 3, rot 3, s 1, offset 2 and
        // the shaft-frame position, velocity, chord and normal 3 each
        assert_eq!(vars.len(), 12 + 18 + 12 + 6 + 84 + 11 + 1 + 30 * stations);
        let mut seen = std::collections::HashSet::new();
        for v in &vars {
            assert!(seen.insert(v.vr), "value reference {} twice", v.vr);
            let r = resolve(v.vr, stations).unwrap_or_else(|| panic!("{} ({}) not resolved by the binary", v.name, v.vr));
            assert_eq!(r.name(), v.name, "vr {}", v.vr);
            assert_eq!(r.def.causality, v.causality, "{}", v.name);
            assert_eq!(r.def.variability, v.variability, "{}", v.name);
            assert_eq!(r.def.ty.xml_element(), v.ty, "{}", v.name);
            // inputs and outputs map into the right vectors
            match (v.causality.as_str(), r.slot) {
                ("input", Slot::Input(_) | Slot::RotorInput(_))
                | ("output", Slot::Output(_) | Slot::RotorOutput(_) | Slot::InterfaceOutput(_)) => {}
                ("input", s) | ("output", s) => panic!("{} maps to {s:?}", v.name),
                _ => {}
            }
            if v.causality == "input" || v.causality == "output" {
                assert_eq!(r.def.ty, VarType::Real);
                assert_eq!(r.def.ty.access(), Access::Real);
            }
        }
        // every input slot and output slot is covered exactly once
        let n_in = vars.iter().filter(|v| v.causality == "input").count();
        let n_out = vars.iter().filter(|v| v.causality == "output").count();
        assert_eq!(n_in, 12 + 18 + 6 * stations);
        assert_eq!(n_out, 12 + 6 + 84 + 21 * stations);
        assert_eq!(outputs.len(), n_out);
        // at a communication point the loads depend directly on every input (the accelerations
        // through the blade's instantaneous inertia, the velocities, gravity, the station
        // loads), the elastic motion on none, the root-frame interface mass on none, the
        // inertia-free root loads on none of the root accelerations; tests/fmi_ffi.rs perturbs
        // every input to check the declarations against the outputs
        let inputs: Vec<String> =
            vars.iter().enumerate().filter(|(_, v)| v.causality == "input").map(|(i, _)| (i + 1).to_string()).collect();
        let index_of = |name: &str| vars.iter().position(|v| v.name == name).map(|i| (i + 1).to_string()).unwrap();
        for (idx, deps) in &outputs {
            let v = &vars[idx - 1];
            assert_eq!(v.causality, "output");
            let r = resolve(v.vr, stations).unwrap();
            let want: Vec<String> = vars
                .iter()
                .enumerate()
                .filter(|(_, u)| u.causality == "input" && r.def.depends_on.contains(&resolve(u.vr, stations).unwrap().def.id))
                .map(|(i, _)| (i + 1).to_string())
                .collect();
            assert_eq!(deps, &want.join(" "), "{}: dependencies against variables.toml's depends_on", v.name);
            let loads = ["root.force[", "root.moment[", "shaft.force[", "shaft.moment["];
            if loads.iter().any(|l| v.name.starts_with(l)) {
                assert_eq!(deps, &inputs.join(" "), "{} depends on every input", v.name);
            }
            if v.name.starts_with("tip.") || v.name.starts_with("root.mass_") || v.name.contains("].disp[") || v.name.contains("].rot[") {
                assert!(deps.is_empty(), "{}: {deps}", v.name);
            }
            if v.name.starts_with("root.force_free") {
                let d: Vec<&str> = deps.split(' ').collect();
                for acc in ["hub.acc[1]", "hub.omega_dot[3]", "rotor.speed_dot", "rotor.hub_acc[2]"] {
                    assert!(!d.contains(&index_of(acc).as_str()), "{} depends on {acc}", v.name);
                }
                assert!(d.contains(&index_of("hub.omega[3]").as_str()) && d.contains(&index_of("rotor.speed").as_str()));
            }
        }
        // (the station count and each station's s and offset are calculated parameters)
        assert_eq!(initial.len(), n_out + 1 + 3 * stations, "every output and calculated parameter is an initial unknown");
        for (idx, deps) in &initial {
            let v = &vars[idx - 1];
            let want = if v.causality == "output" && !v.name.contains("].vel[") { inputs.join(" ") } else { String::new() };
            assert_eq!(deps, &want, "{}", v.name);
        }
        // references outside the table are refused
        assert!(resolve(0, stations).is_none());
        assert!(resolve(99_999, stations).is_none());
        assert!(resolve(ffr_blade::fmi::variables::STATION_BASE + ffr_blade::fmi::variables::STATION_STRIDE * stations as u32, stations)
            .is_none());
    }
}
