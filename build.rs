//! Generates the FMU's value-reference tables (OUT_DIR/variables.rs) from the one definition
//! in modelDescription/variables.toml.

use std::fmt::Write as _;

fn s(v: &toml::Value, k: &str) -> Option<String> {
    v.get(k).map(|x| match x {
        toml::Value::String(s) => s.clone(),
        o => o.to_string(),
    })
}

fn opt(x: Option<String>) -> String {
    match x {
        Some(v) => format!("Some({v:?})"),
        None => "None".into(),
    }
}

/// CamelCase of an id: H_MAX -> HMax.
fn camel(id: &str) -> String {
    id.split('_')
        .map(|w| {
            let mut c = w.chars();
            match c.next() {
                Some(f) => f.to_uppercase().collect::<String>() + &c.as_str().to_lowercase(),
                None => String::new(),
            }
        })
        .collect()
}

/// What a variable addresses: inputs and outputs get consecutive packed indices in the order
/// they are declared (`counter`), parameters the `Param` named after their id, calculated
/// parameters the `slot` the definition names.
fn slot(v: &toml::Value, counters: &mut (i64, i64), rotor: &mut (i64, i64), interface: &mut i64) -> String {
    let size = v.get("size").and_then(|x| x.as_integer()).unwrap_or(0).max(1);
    let id = s(v, "id").expect("id");
    let grouped = s(v, "group").as_deref() == Some("rotor");
    let coupling = s(v, "group").as_deref() == Some("interface");
    match s(v, "causality").expect("causality").as_str() {
        // the interface inertia and the inertia-free loads (group = "interface", sim::coupling)
        "output" if coupling => {
            *interface += size;
            format!("SlotDef::InterfaceOutput({})", *interface - size)
        }
        // the rotor-mode variables (group = "rotor") are the FMU's own, packed apart
        "input" if grouped => {
            rotor.0 += size;
            format!("SlotDef::RotorInput({})", rotor.0 - size)
        }
        "output" if grouped => {
            rotor.1 += size;
            format!("SlotDef::RotorOutput({})", rotor.1 - size)
        }
        "input" => {
            counters.0 += size;
            format!("SlotDef::Input({})", counters.0 - size)
        }
        "output" => {
            counters.1 += size;
            format!("SlotDef::Output({})", counters.1 - size)
        }
        "parameter" => format!("SlotDef::Param(Param::{})", camel(&id)),
        "calculatedParameter" => match s(v, "slot").as_deref() {
            Some("station_count") => "SlotDef::StationCount".into(),
            Some("station_s") => "SlotDef::StationS".into(),
            Some("station_offset") => "SlotDef::StationOffset".into(),
            o => panic!("variables.toml: calculated parameter {id} needs slot = station_count | station_s | station_offset, got {o:?}"),
        },
        o => panic!("variables.toml: {id}: unknown causality {o}"),
    }
}

/// The values of a choice parameter (`choices`), in code order 1, 2, ...
fn choices(v: &toml::Value) -> Vec<String> {
    v.get("choices")
        .and_then(|c| c.as_array())
        .map(|c| c.iter().map(|x| x.as_str().expect("choices are names").to_string()).collect())
        .unwrap_or_default()
}

/// min/max of a variable: of a choice parameter its codes, 1 to the number of choices (and
/// the description must name each code and its value).
fn bounds(v: &toml::Value) -> (Option<String>, Option<String>) {
    let c = choices(v);
    if c.is_empty() {
        return (s(v, "min"), s(v, "max"));
    }
    let id = s(v, "id").unwrap_or_default();
    assert!(v.get("min").is_none() && v.get("max").is_none(), "variables.toml: {id}: a choice parameter's min/max come from its choices");
    let description = s(v, "description").unwrap_or_default();
    for (k, name) in c.iter().enumerate() {
        assert!(
            description.contains(&format!("{} ", k + 1)) && description.contains(name.as_str()),
            "variables.toml: {id}: the description must name code {} ({name})",
            k + 1
        );
    }
    (Some("1".into()), Some(c.len().to_string()))
}

/// The inputs an output depends on directly (`depends_on`: input ids), checked to name inputs.
fn depends_on(v: &toml::Value, inputs: &[String]) -> Vec<String> {
    let id = s(v, "id").unwrap_or_default();
    let list: Vec<String> = v
        .get("depends_on")
        .and_then(|c| c.as_array())
        .map(|c| c.iter().map(|x| x.as_str().expect("depends_on holds input ids").to_string()).collect())
        .unwrap_or_default();
    for d in &list {
        assert!(inputs.contains(d), "variables.toml: {id}: depends_on names {d}, which is not an input");
    }
    assert!(list.is_empty() || s(v, "causality").as_deref() == Some("output"), "variables.toml: {id}: only outputs have depends_on");
    list
}

fn var_def(
    v: &toml::Value,
    station: bool,
    counters: &mut (i64, i64),
    rotor: &mut (i64, i64),
    interface: &mut i64,
    inputs: &[String],
) -> String {
    let int = |k: &str| v.get(k).and_then(|x| x.as_integer()).unwrap_or_else(|| panic!("variables.toml: `{k}` missing in {v:?}"));
    let (min, max) = bounds(v);
    let deps: Vec<String> = depends_on(v, inputs).iter().map(|d| format!("{d:?}")).collect();
    format!(
        "VarDef {{ id: {:?}, name: {:?}, size: {}, vr: {}, ty: VarType::{}, causality: {:?}, variability: {:?}, unit: {}, start: {}, min: {}, max: {}, description: {:?}, declared_type: {}, choices: &[{}], depends_on: &[{}], slot: {} }},\n",
        s(v, "id").expect("id"),
        s(v, "name").expect("name"),
        int("size"),
        if station { int("offset") } else { int("vr") },
        s(v, "type").expect("type"),
        s(v, "causality").expect("causality"),
        s(v, "variability").expect("variability"),
        opt(s(v, "unit")),
        opt(s(v, "start")),
        opt(min),
        opt(max),
        s(v, "description").unwrap_or_default(),
        opt(s(v, "declared_type")),
        choices(v).iter().map(|c| format!("{c:?}")).collect::<Vec<_>>().join(", "),
        deps.join(", "),
        slot(v, counters, rotor, interface),
    )
}

fn main() {
    let path = "modelDescription/variables.toml";
    println!("cargo:rerun-if-changed={path}");
    let text = std::fs::read_to_string(path).expect("read modelDescription/variables.toml");
    let doc: toml::Value = toml::from_str(&text).expect("parse modelDescription/variables.toml");
    let mut out = String::new();
    for k in ["model_identifier", "model_name", "description"] {
        writeln!(out, "pub const {}: &str = {:?};", k.to_uppercase(), s(&doc, k).expect(k)).unwrap();
    }
    for k in ["station_base", "station_stride"] {
        writeln!(out, "pub const {}: u32 = {};", k.to_uppercase(), doc[k].as_integer().expect(k)).unwrap();
    }
    let empty = vec![];
    let list = |k: &str| doc.get(k).and_then(|x| x.as_array()).unwrap_or(&empty).clone();
    let mut fixed = (0, 0);
    let mut rotor = (0, 0);
    let mut interface = 0;
    let inputs: Vec<String> = list("variable")
        .iter()
        .chain(list("station_variable").iter())
        .filter(|v| s(v, "causality").as_deref() == Some("input"))
        .map(|v| s(v, "id").unwrap())
        .collect();
    out.push_str("pub const VARIABLES: &[VarDef] = &[\n");
    for v in &list("variable") {
        out.push_str(&var_def(v, false, &mut fixed, &mut rotor, &mut interface, &inputs));
    }
    let mut station = (0, 0);
    let mut station_rotor = (0, 0);
    let mut station_interface = 0;
    out.push_str("];\npub const STATION_VARIABLES: &[VarDef] = &[\n");
    for v in &list("station_variable") {
        out.push_str(&var_def(v, true, &mut station, &mut station_rotor, &mut station_interface, &inputs));
    }
    assert!(station_interface == 0, "variables.toml: no station variable is of group interface");
    assert!(station_rotor.0 == 0, "variables.toml: a station variable of group rotor must be an output");
    out.push_str("];\n");
    // the packed layouts these declarations imply (checked against sim::signals)
    writeln!(out, "pub const DECLARED_HUB_INPUTS: usize = {};", fixed.0).unwrap();
    writeln!(out, "pub const DECLARED_FIXED_OUTPUTS: usize = {};", fixed.1).unwrap();
    writeln!(out, "pub const DECLARED_STATION_INPUTS: usize = {};", station.0).unwrap();
    writeln!(out, "pub const DECLARED_STATION_OUTPUTS: usize = {};", station.1).unwrap();
    writeln!(out, "pub const ROTOR_INPUTS: usize = {};", rotor.0).unwrap();
    writeln!(out, "pub const ROTOR_OUTPUTS: usize = {};", rotor.1).unwrap();
    writeln!(out, "pub const STATION_ROTOR_OUTPUTS: usize = {};", station_rotor.1).unwrap();
    writeln!(out, "pub const DECLARED_INTERFACE_OUTPUTS: usize = {interface};").unwrap();
    // the parameters, one variant each
    out.push_str("/// The FMU's parameters, one per `parameter` of variables.toml.\n#[derive(Clone, Copy, Debug, PartialEq, Eq)]\npub enum Param {\n");
    for v in list("variable").iter().filter(|v| s(v, "causality").as_deref() == Some("parameter")) {
        writeln!(out, "    {},", camel(&s(v, "id").unwrap())).unwrap();
    }
    out.push_str("}\n");
    // the parameters in declaration order (the state bytes keep them in this order), the
    // definition of each, and the code <-> enum table of each choice parameter
    let vars = list("variable");
    let params: Vec<(usize, &toml::Value)> =
        vars.iter().enumerate().filter(|(_, v)| s(v, "causality").as_deref() == Some("parameter")).collect();
    out.push_str("/// Every parameter, in declaration order.\npub const PARAMS: &[Param] = &[\n");
    for (_, v) in &params {
        writeln!(out, "    Param::{},", camel(&s(v, "id").unwrap())).unwrap();
    }
    out.push_str(
        "];\nimpl Param {\n    /// Its definition in variables.toml.\n    pub fn def(self) -> &'static VarDef {\n        match self {\n",
    );
    for (i, v) in &params {
        writeln!(out, "            Param::{} => &VARIABLES[{i}],", camel(&s(v, "id").unwrap())).unwrap();
    }
    out.push_str("        }\n    }\n}\n");
    for (_, v) in &params {
        let c = choices(v);
        if c.is_empty() {
            continue;
        }
        let ty = s(v, "rust_type").unwrap_or_else(|| panic!("variables.toml: {:?}: a choice parameter needs rust_type", s(v, "id")));
        let items: Vec<String> = c.iter().map(|n| format!("({n:?}, {ty}::{})", camel(n))).collect();
        writeln!(out, "impl Choice for {ty} {{\n    const CHOICES: &'static [(&'static str, Self)] = &[{}];\n}}", items.join(", "))
            .unwrap();
    }
    for v in &list("variable") {
        writeln!(out, "pub const VR_{}: u32 = {};", s(v, "id").unwrap(), v["vr"].as_integer().unwrap()).unwrap();
    }
    for v in &list("station_variable") {
        writeln!(out, "pub const OFF_{}: u32 = {};", s(v, "id").unwrap(), v["offset"].as_integer().unwrap()).unwrap();
    }
    out.push_str("pub const UNITS: &[(&str, &[(&str, i64)])] = &[\n");
    for u in &list("unit") {
        let t = u.as_table().unwrap();
        let exps: Vec<String> =
            t.iter().filter(|(k, _)| *k != "name").map(|(k, v)| format!("({k:?}, {})", v.as_integer().unwrap())).collect();
        writeln!(out, "({:?}, &[{}]),", s(u, "name").unwrap(), exps.join(", ")).unwrap();
    }
    out.push_str("];\npub const ENUMERATIONS: &[(&str, &[&str])] = &[\n");
    for e in &list("enumeration") {
        let items: Vec<String> = e["items"].as_array().unwrap().iter().map(|x| format!("{:?}", x.as_str().unwrap())).collect();
        writeln!(out, "({:?}, &[{}]),", s(e, "name").unwrap(), items.join(", ")).unwrap();
    }
    out.push_str("];\n");
    let dest = std::path::Path::new(&std::env::var("OUT_DIR").unwrap()).join("variables.rs");
    std::fs::write(dest, out).unwrap();
}
