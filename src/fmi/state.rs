//! FMU state bytes: a versioned, pointer-free little-endian format with a checksum.
//!
//! ```text
//! magic "FFRBLADE" | version u32 | GUID hash u64 | stations u32 | params | state u8
//! | start time f64 | time f64 | inputs (12 + 6N packed, then the 18 rotor-mode inputs) f64
//! | has-sim u8 | m u32 | x, v, a (m f64 each)
//! | has-reference u8 | the simulator inputs the deflected reference was solved at (12 + 6N f64)
//! | FNV-1a checksum u64 of everything before
//! ```
//! The parameters are those of variables.toml in declaration order (`PARAMS`), each by its
//! type: Real f64, a choice parameter's code u8, another Integer u32, Boolean u8 (the
//! geometric-stiffness code since version 2, the hub-frame code since 3, the aero-frame code
//! since 4, the reference code and inputs since 5). Truncated, corrupt or foreign bytes are refused with a message, never applied. The bytes
//! encode a [`Snapshot`]; what the instance makes of one is the instance's business.

use super::config::fnv1a;
use super::params::{FmuParams, Value};
use super::status::State;
use super::variables::{Access, PARAMS};
use crate::sim::rotor::{RotorInputs, ROTOR_INPUTS};

const MAGIC: &[u8; 8] = b"FFRBLADE";
const VERSION: u32 = 5;
const SEED: u64 = 0xcbf2_9ce4_8422_2325;

/// What the state bytes hold: an instance's parameters, state, times, inputs (packed) and
/// integrator state.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub stations: usize,
    pub params: FmuParams,
    pub state: State,
    pub start_time: f64,
    pub time: f64,
    /// The packed inputs (`sim::Inputs`) and the rotor-mode inputs.
    pub inputs: Vec<f64>,
    pub rotor: RotorInputs,
    pub sim: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
    /// The packed simulator inputs a deflected reference was solved at.
    pub reference: Option<Vec<f64>>,
}

fn guid_hash(guid: &str) -> u64 {
    fnv1a(SEED, guid.as_bytes())
}

/// The bytes of a snapshot of the FMU with GUID `guid`.
pub fn encode(snap: &Snapshot, guid: &str) -> Vec<u8> {
    let mut b = Vec::with_capacity(256 + 8 * snap.inputs.len());
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&guid_hash(guid).to_le_bytes());
    b.extend_from_slice(&(snap.stations as u32).to_le_bytes());
    for p in PARAMS {
        match snap.params.get(*p) {
            Value::Real(x) => b.extend_from_slice(&x.to_le_bytes()),
            Value::Integer(c) if !p.def().choices.is_empty() => b.push(c as u8),
            Value::Integer(c) => b.extend_from_slice(&(c as u32).to_le_bytes()),
            Value::Boolean(x) => b.push(x as u8),
        }
    }
    b.push(match snap.state {
        State::Instantiated => 1,
        State::InitializationMode => 2,
        State::StepComplete => 3,
        State::StepFailed => 4,
        State::Terminated => 5,
        State::Error => 6,
    });
    b.extend_from_slice(&snap.start_time.to_le_bytes());
    b.extend_from_slice(&snap.time.to_le_bytes());
    for x in snap.inputs.iter().copied().chain((0..ROTOR_INPUTS).map(|k| snap.rotor.get(k).unwrap_or(0.0))) {
        b.extend_from_slice(&x.to_le_bytes());
    }
    match &snap.sim {
        None => b.push(0),
        Some((x, v, a)) => {
            b.push(1);
            b.extend_from_slice(&(x.len() as u32).to_le_bytes());
            for part in [x, v, a] {
                for y in part {
                    b.extend_from_slice(&y.to_le_bytes());
                }
            }
        }
    }
    match &snap.reference {
        None => b.push(0),
        Some(u) => {
            b.push(1);
            for y in u {
                b.extend_from_slice(&y.to_le_bytes());
            }
        }
    }
    let sum = fnv1a(SEED, &b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.b.len()).ok_or_else(|| String::from("FMU state bytes are truncated"))?;
        let s = &self.b[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        let s = self.take(4)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn u64(&mut self) -> Result<u64, String> {
        let s = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self) -> Result<f64, String> {
        let v = f64::from_bits(self.u64()?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(String::from("FMU state holds a non-finite number"))
        }
    }
    fn f64s(&mut self, n: usize) -> Result<Vec<f64>, String> {
        (0..n).map(|_| self.f64()).collect()
    }
}

/// Decodes and checks state bytes for the FMU with GUID `guid`, `stations` aero stations and
/// `input_count` packed inputs (the rotor-mode inputs follow them).
pub fn decode(bytes: &[u8], guid: &str, stations: usize, input_count: usize) -> Result<Snapshot, String> {
    if bytes.len() < MAGIC.len() + 12 || &bytes[..8] != MAGIC {
        return Err(String::from("these bytes are not an ffr-blade FMU state"));
    }
    let body = &bytes[..bytes.len() - 8];
    let mut tail = [0u8; 8];
    tail.copy_from_slice(&bytes[bytes.len() - 8..]);
    if fnv1a(SEED, body) != u64::from_le_bytes(tail) {
        return Err(String::from("FMU state bytes are corrupt (checksum mismatch)"));
    }
    let mut r = Reader { b: body, pos: 8 };
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!("FMU state version {version} is not supported (this FMU writes {VERSION})"));
    }
    if r.u64()? != guid_hash(guid) {
        return Err(String::from("FMU state belongs to another FMU (GUID mismatch)"));
    }
    let ns = r.u32()? as usize;
    if ns != stations {
        return Err(format!("FMU state has {ns} aero stations, this FMU {stations}"));
    }
    let mut params = FmuParams::default();
    for p in PARAMS {
        let name = p.def().name;
        let v = match p.def().ty.access() {
            Access::Real => Value::Real(r.f64()?),
            Access::Integer if !p.def().choices.is_empty() => Value::Integer(r.u8()? as i32),
            Access::Integer => Value::Integer(r.u32()? as i32),
            Access::Boolean => Value::Boolean(match r.u8()? {
                0 => false,
                1 => true,
                x => return Err(format!("FMU state: bad {name} flag {x}")),
            }),
        };
        params.set(*p, name, v).map_err(|e| format!("FMU state: parameter out of range ({e})"))?;
    }
    params.consistent().map_err(|e| format!("FMU state: parameters out of range ({e})"))?;
    let state = match r.u8()? {
        1 => State::Instantiated,
        2 => State::InitializationMode,
        3 => State::StepComplete,
        4 => State::StepFailed,
        5 => State::Terminated,
        6 => State::Error,
        x => return Err(format!("FMU state: bad state code {x}")),
    };
    let start_time = r.f64()?;
    let time = r.f64()?;
    let inputs = r.f64s(input_count)?;
    let mut rotor = RotorInputs::default();
    for (k, x) in r.f64s(ROTOR_INPUTS)?.into_iter().enumerate() {
        rotor.set(k, x);
    }
    let sim = match r.u8()? {
        0 => None,
        1 => {
            let m = r.u32()? as usize;
            if m == 0 || m > 1_000_000 || m.checked_mul(24).is_none_or(|x| x > body.len()) {
                return Err(String::from("FMU state: bad coordinate count"));
            }
            Some((r.f64s(m)?, r.f64s(m)?, r.f64s(m)?))
        }
        x => return Err(format!("FMU state: bad simulator flag {x}")),
    };
    let reference = match r.u8()? {
        0 => None,
        1 => Some(r.f64s(input_count)?),
        x => return Err(format!("FMU state: bad reference flag {x}")),
    };
    if r.pos != body.len() {
        return Err(String::from("FMU state has trailing bytes"));
    }
    Ok(Snapshot { stations: ns, params, state, start_time, time, inputs, rotor, sim, reference })
}
