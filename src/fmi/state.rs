//! FMU state bytes: a versioned, pointer-free little-endian format with a checksum.
//!
//! ```text
//! magic "FFRBLADE" | version u32 | GUID hash u64 | stations u32 | params | state u8
//! | start time f64 | time f64 | inputs (12 + 6N) f64 | has-sim u8 | m u32 | x, v, a (m f64 each)
//! | FNV-1a checksum u64 of everything before
//! ```
//! Truncated, corrupt or foreign bytes are refused with a message, never applied.

use super::config::fnv1a;
use super::instance::{Failure, Instance, Params, State};
use crate::sim::InitialState;
use crate::model::Projection;

const MAGIC: &[u8; 8] = b"FFRBLADE";
const VERSION: u32 = 1;
const SEED: u64 = 0xcbf2_9ce4_8422_2325;

/// A decoded state, not yet applied.
pub struct Decoded {
    pub params: Params,
    pub state: State,
    pub start_time: f64,
    pub time: f64,
    pub inputs: Vec<f64>,
    pub sim: Option<(Vec<f64>, Vec<f64>, Vec<f64>)>,
}

fn guid_hash(guid: &str) -> u64 {
    fnv1a(SEED, guid.as_bytes())
}

pub fn encode(inst: &Instance) -> Vec<u8> {
    let mut b = Vec::with_capacity(256 + 8 * inst.inputs.len());
    b.extend_from_slice(MAGIC);
    b.extend_from_slice(&VERSION.to_le_bytes());
    b.extend_from_slice(&guid_hash(&inst.fmu.guid).to_le_bytes());
    b.extend_from_slice(&(inst.stations() as u32).to_le_bytes());
    let p = &inst.params;
    b.push(if p.projection == Projection::Complemented { 1 } else { 2 });
    b.push(p.modal as u8);
    b.extend_from_slice(&(p.modes as u32).to_le_bytes());
    for x in [p.h_max, p.rho_inf, p.damping_scale] {
        b.extend_from_slice(&x.to_le_bytes());
    }
    b.push(if p.initial == InitialState::Rest { 1 } else { 2 });
    b.push(match inst.state {
        State::Instantiated => 1,
        State::InitializationMode => 2,
        State::StepComplete => 3,
        State::StepFailed => 4,
        State::Terminated => 5,
    });
    b.extend_from_slice(&inst.start_time.to_le_bytes());
    b.extend_from_slice(&inst.time.to_le_bytes());
    for x in &inst.inputs {
        b.extend_from_slice(&x.to_le_bytes());
    }
    match inst.sim_state() {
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
    let sum = fnv1a(SEED, &b);
    b.extend_from_slice(&sum.to_le_bytes());
    b
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], Failure> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.b.len()).ok_or_else(|| Failure::error("FMU state bytes are truncated"))?;
        let s = &self.b[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn u8(&mut self) -> Result<u8, Failure> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, Failure> {
        let s = self.take(4)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn u64(&mut self) -> Result<u64, Failure> {
        let s = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(s);
        Ok(u64::from_le_bytes(a))
    }
    fn f64(&mut self) -> Result<f64, Failure> {
        let v = f64::from_bits(self.u64()?);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Failure::error("FMU state holds a non-finite number"))
        }
    }
    fn f64s(&mut self, n: usize) -> Result<Vec<f64>, Failure> {
        (0..n).map(|_| self.f64()).collect()
    }
}

/// Decodes and checks state bytes for `inst`.
pub fn decode(bytes: &[u8], inst: &Instance) -> Result<Decoded, Failure> {
    if bytes.len() < MAGIC.len() + 12 || &bytes[..8] != MAGIC {
        return Err(Failure::error("these bytes are not an ffr-blade FMU state"));
    }
    let body = &bytes[..bytes.len() - 8];
    let mut tail = [0u8; 8];
    tail.copy_from_slice(&bytes[bytes.len() - 8..]);
    if fnv1a(SEED, body) != u64::from_le_bytes(tail) {
        return Err(Failure::error("FMU state bytes are corrupt (checksum mismatch)"));
    }
    let mut r = Reader { b: body, pos: 8 };
    let version = r.u32()?;
    if version != VERSION {
        return Err(Failure::error(format!("FMU state version {version} is not supported (this FMU writes {VERSION})")));
    }
    if r.u64()? != guid_hash(&inst.fmu.guid) {
        return Err(Failure::error("FMU state belongs to another FMU (GUID mismatch)"));
    }
    let ns = r.u32()? as usize;
    if ns != inst.stations() {
        return Err(Failure::error(format!("FMU state has {ns} aero stations, this FMU {}", inst.stations())));
    }
    let projection = match r.u8()? {
        1 => Projection::Complemented,
        2 => Projection::Translational,
        x => return Err(Failure::error(format!("FMU state: bad projection code {x}"))),
    };
    let modal = match r.u8()? {
        0 => false,
        1 => true,
        x => return Err(Failure::error(format!("FMU state: bad modal flag {x}"))),
    };
    let modes = r.u32()? as usize;
    let (h_max, rho_inf, damping_scale) = (r.f64()?, r.f64()?, r.f64()?);
    if !(h_max > 0.0 && (0.0..=1.0).contains(&rho_inf) && damping_scale >= 0.0 && modes >= 1) {
        return Err(Failure::error("FMU state: solver parameters out of range"));
    }
    let initial = match r.u8()? {
        1 => InitialState::Rest,
        2 => InitialState::Steady,
        x => return Err(Failure::error(format!("FMU state: bad initial-state code {x}"))),
    };
    let state = match r.u8()? {
        1 => State::Instantiated,
        2 => State::InitializationMode,
        3 => State::StepComplete,
        4 => State::StepFailed,
        5 => State::Terminated,
        x => return Err(Failure::error(format!("FMU state: bad state code {x}"))),
    };
    let start_time = r.f64()?;
    let time = r.f64()?;
    let inputs = r.f64s(inst.inputs.len())?;
    let sim = match r.u8()? {
        0 => None,
        1 => {
            let m = r.u32()? as usize;
            if m == 0 || m > 1_000_000 || m.checked_mul(24).is_none_or(|x| x > body.len()) {
                return Err(Failure::error("FMU state: bad coordinate count"));
            }
            Some((r.f64s(m)?, r.f64s(m)?, r.f64s(m)?))
        }
        x => return Err(Failure::error(format!("FMU state: bad simulator flag {x}"))),
    };
    if r.pos != body.len() {
        return Err(Failure::error("FMU state has trailing bytes"));
    }
    Ok(Decoded { params: Params { projection, h_max, rho_inf, modal, modes, damping_scale, initial }, state, start_time, time, inputs, sim })
}
