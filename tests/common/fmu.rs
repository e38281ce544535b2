//! The one FMU test harness: the C API in-process with a logger that records every line
//! per instance name (tests run in threads; every instance gets its own name), an instance
//! that frees itself, and the few calls every FMI test makes.
#![allow(dead_code)]

use ffr_blade::fmi::config;
use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::VR_REFERENCE;
use std::collections::BTreeMap;
use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, OnceLock};

/// One logged line.
#[derive(Clone, Debug)]
pub struct Line {
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

static LOG: Mutex<BTreeMap<String, Vec<Line>>> = Mutex::new(BTreeMap::new());

/// Every line logged so far, per instance name.
pub fn log() -> MutexGuard<'static, BTreeMap<String, Vec<Line>>> {
    LOG.lock().unwrap_or_else(|e| e.into_inner())
}

/// On x86-64 System V a variadic call passes its first six integer arguments in the same
/// registers as a fixed one, so the single "%s" argument can be read as a sixth parameter
/// (what a C logger with vsnprintf would see). Never panics (a panic here would abort: it is
/// called from `extern "C"` code); a call with another format is recorded as such.
unsafe extern "C" fn logger(
    _env: *mut c_void,
    name: *const c_char,
    status: i32,
    cat: *const c_char,
    fmt: *const c_char,
    msg: *const c_char,
) {
    let s = |p: *const c_char| if p.is_null() { "<NULL>".to_string() } else { CStr::from_ptr(p).to_string_lossy().into_owned() };
    let fmt_s = s(fmt);
    let message = if fmt_s == "%s" { s(msg) } else { format!("<logger called with format {fmt_s:?}, not \"%s\">") };
    log().entry(s(name)).or_default().push(Line { status, category: s(cat), message });
}

/// Callbacks with the recording logger.
pub fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: see `logger`.
        logger: Some(unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char, *const c_char),
                fmi2CallbackLogger,
            >(logger)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// Callbacks without a logger (tests that count allocations).
pub fn silent_callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    }
}

/// Number of lines logged by instance `name` so far.
pub fn mark(name: &str) -> usize {
    log().get(name).map_or(0, |v| v.len())
}

/// The lines logged by instance `name` since `mark`.
pub fn since(name: &str, m: usize) -> Vec<Line> {
    log().get(name).map(|v| v[m.min(v.len())..].to_vec()).unwrap_or_default()
}

/// Whether any instance logged a line containing `fragment`.
pub fn logged(fragment: &str) -> bool {
    log().values().flatten().any(|l| l.message.contains(fragment))
}

/// The embedded default blade's GUID.
pub fn guid() -> &'static CStr {
    static G: OnceLock<CString> = OnceLock::new();
    G.get_or_init(|| CString::new(config::embedded(None).unwrap().guid).unwrap())
}

/// The embedded default blade's aero station count.
pub fn stations() -> usize {
    static N: OnceLock<usize> = OnceLock::new();
    *N.get_or_init(|| config::embedded(None).unwrap().blade.aero.stations.len())
}

static NEXT: AtomicUsize = AtomicUsize::new(0);

/// A unique instance name with a readable prefix.
pub fn unique(prefix: &str) -> String {
    format!("{prefix}-{}", NEXT.fetch_add(1, Ordering::Relaxed))
}

/// An instance, freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub name: String,
    pub logging: bool,
    _cb: Box<fmi2CallbackFunctions>,
}

// SAFETY: an instance is used by one thread at a time (FMI 2.0 allows instances of one FMU
// in different threads); the component pointer is only handed back to the FMU.
unsafe impl Send for Fmu {}

impl Drop for Fmu {
    fn drop(&mut self) {
        if !self.c.is_null() {
            unsafe { fmi2FreeInstance(self.c) }
        }
    }
}

impl Fmu {
    /// fmi2Instantiate with these arguments; None if it returned NULL.
    pub fn instantiate(name: &str, guid: &CStr, resources: Option<&str>, cb: fmi2CallbackFunctions, logging: bool) -> Option<Fmu> {
        let cb = Box::new(cb);
        let n = CString::new(name).unwrap();
        let u = resources.map(|r| CString::new(r).unwrap());
        let c = unsafe {
            fmi2Instantiate(
                n.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                u.as_ref().map_or(std::ptr::null(), |u| u.as_ptr()),
                &*cb,
                0,
                logging as i32,
            )
        };
        (!c.is_null()).then_some(Fmu { c, name: name.to_string(), logging, _cb: cb })
    }

    /// Leaves Initialization Mode: fmi2OK, or fmi2Warning where the initial state is near or
    /// beyond what the linearisation about the blade's reference vouches for (the default
    /// blade at speed without lift is at the limit about the undeformed one).
    pub fn exit_initialization(&self) {
        let s = unsafe { fmi2ExitInitializationMode(self.c) };
        assert!(s == fmi2OK || s == fmi2Warning, "fmi2ExitInitializationMode returned {s}");
    }

    /// The instance's state as serialised bytes (fmi2GetFMUstate, fmi2SerializeFMUstate).
    pub fn snapshot(&self) -> Vec<u8> {
        unsafe {
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(self.c, &mut st), fmi2OK);
            let mut n = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(self.c, st, &mut n), fmi2OK);
            let mut b = vec![0u8; n];
            assert_eq!(fmi2SerializeFMUstate(self.c, st, b.as_mut_ptr() as *mut c_char, n), fmi2OK);
            assert_eq!(fmi2FreeFMUstate(self.c, &mut st), fmi2OK);
            assert!(st.is_null());
            b
        }
    }

    /// Puts serialised state bytes back (fmi2DeSerializeFMUstate, fmi2SetFMUstate): the first
    /// status that is not fmi2OK, else fmi2OK.
    pub fn load_state(&self, b: &[u8]) -> fmi2Status {
        unsafe {
            let mut st: fmi2FMUstate = std::ptr::null_mut();
            let s = fmi2DeSerializeFMUstate(self.c, b.as_ptr() as *const c_char, b.len(), &mut st);
            if s != fmi2OK {
                return s;
            }
            let r = fmi2SetFMUstate(self.c, st);
            fmi2FreeFMUstate(self.c, &mut st);
            r
        }
    }

    /// Sets `structure.reference` (1 deflected; 2 undeformed, the FMU's default).
    pub fn set_reference(&self, code: i32) {
        assert_eq!(unsafe { fmi2SetInteger(self.c, &VR_REFERENCE, 1, &code) }, fmi2OK);
    }

    /// The embedded default blade, recording logger, a unique name with `prefix`.
    pub fn new(prefix: &str, logging: bool) -> Fmu {
        let name = unique(prefix);
        Self::instantiate(&name, guid(), None, callbacks(), logging)
            .unwrap_or_else(|| panic!("fmi2Instantiate failed: {:?}", since(&name, 0)))
    }

    /// fmi2SetupExperiment (t = 0) and fmi2EnterInitializationMode.
    pub fn enter_initialization(&self) {
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2OK);
        }
    }

    /// Through initialisation with the default parameters and inputs.
    pub fn initialised(prefix: &str) -> Fmu {
        let f = Self::new(prefix, false);
        f.enter_initialization();
        assert_eq!(unsafe { fmi2ExitInitializationMode(f.c) }, fmi2OK);
        f
    }

    pub fn mark(&self) -> usize {
        mark(&self.name)
    }

    pub fn since(&self, m: usize) -> Vec<Line> {
        since(&self.name, m)
    }

    pub fn set_real(&self, vr: u32, v: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &v) }
    }

    pub fn set_boolean(&self, vr: u32, v: bool) -> fmi2Status {
        let b = v as fmi2Boolean;
        unsafe { fmi2SetBoolean(self.c, &vr, 1, &b) }
    }

    /// fmi2GetReal of one value, which must succeed.
    pub fn get_real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(unsafe { fmi2GetReal(self.c, &vr, 1, &mut v) }, fmi2OK);
        v
    }
}

/// Resources of an FMU of the blade `toml` (written as `blade.toml`) with `stations` aero
/// stations, and its GUID.
pub fn blade_resources(tag: &str, toml: &str, stations: usize) -> (std::path::PathBuf, CString) {
    let dir = std::env::temp_dir().join(format!("ffr-blade-{tag}-{}", std::process::id())).join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("blade.toml"), toml).unwrap();
    std::fs::write(dir.join(config::CONFIG_FILE), config::config_text(Some("blade.toml"), None, Some(stations))).unwrap();
    let guid = CString::new(config::load(Some(&dir)).unwrap().guid).unwrap();
    (dir, guid)
}
