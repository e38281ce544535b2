//! fmi2DoStep allocates nothing (also with interpolated inputs), nor do fmi2SetReal,
//! fmi2SetRealInputDerivatives, fmi2GetReal (the interface outputs too) and fmi2GetDirectionalDerivative: a counting global allocator around the
//! whole test binary.
#![cfg(target_arch = "x86_64")]

use ffr_blade::fmi::ffi::*;
use ffr_blade::fmi::variables::*;
use std::alloc::{GlobalAlloc, Layout, System};
mod common;
use common::fmu::{guid, silent_callbacks, Fmu};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        System.alloc(l)
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        System.dealloc(p, l)
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        System.realloc(p, l, n)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn steps(modal: bool) -> usize {
    let f = Fmu::instantiate("alloc", guid(), None, silent_callbacks(), false).unwrap();
    f.enter_initialization();
    assert_eq!(f.set_boolean(VR_MODAL, modal), fmi2OK);
    // the deflected reference (the FMU's default, issue 24) at the operating speed, so that
    // the run stays within its linearisation; its warning path is the one allocation
    f.set_reference(1);
    assert_eq!(f.set_real(VR_HUB_OMEGA + 2, 44.4), fmi2OK);
    let c = f.c;
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        let mut t = 0.0;
        let vr_w = VR_HUB_OMEGA + 2;
        let vr_f: Vec<u32> = (0..10).map(|i| STATION_BASE + STATION_STRIDE * i + OFF_AERO_FORCE + 2).collect();
        let outs: Vec<u32> = (0..3)
            .map(|k| VR_ROOT_FORCE + k)
            .chain((0..3).map(|k| VR_TIP_DISP + k))
            .chain((0..9).map(|k| VR_ROOT_MASS_RR + k))
            .chain((0..3).map(|k| VR_SHAFT_MOMENT_FREE + k))
            .collect();
        let mut dz = vec![0.0; outs.len()];
        let vr_wd = VR_HUB_OMEGA_DOT + 2;
        let mut vals = vec![0.0; outs.len()];
        let mut l = [0.0; 10];
        // warm up: the first steps factorise and size everything
        for k in 0..5 {
            let w = 44.4;
            fmi2SetReal(c, &vr_w, 1, &w);
            assert_eq!(fmi2DoStep(c, t, 2e-3, 0), fmi2OK);
            t += 2e-3;
            let _ = k;
        }
        let before = ALLOCS.load(Ordering::SeqCst);
        for k in 0..500 {
            // changing loads and hub motion every step, step sizes that need substeps
            let w = 44.4 + 1e-3 * k as f64;
            fmi2SetReal(c, &vr_w, 1, &w);
            // (100 N/m: within the linearisation, whose warning would allocate its log line)
            l.iter_mut().for_each(|x| *x = 100.0 * (k as f64 * 0.1).sin());
            fmi2SetReal(c, vr_f.as_ptr(), vr_f.len(), l.as_ptr());
            if k % 2 == 0 {
                // interpolated inputs over the step (first and second derivatives)
                let (orders, d) = ([1; 10], [30.0 * (k as f64 * 0.1).cos(); 10]);
                assert_eq!(fmi2SetRealInputDerivatives(c, vr_f.as_ptr(), vr_f.len(), orders.as_ptr(), d.as_ptr()), fmi2OK);
                assert_eq!(fmi2SetRealInputDerivatives(c, vr_f.as_ptr(), vr_f.len(), [2; 10].as_ptr(), d.as_ptr()), fmi2OK);
            }
            let h = if k % 3 == 0 { 2.5e-3 } else { 1e-3 };
            assert_eq!(fmi2DoStep(c, t, h, 0), fmi2OK);
            fmi2GetReal(c, outs.as_ptr(), outs.len(), vals.as_mut_ptr());
            // an input set at the communication point (direct feedthrough) and the derivatives
            // of a loop-solving master
            let wd = 1e-3 * k as f64;
            fmi2SetReal(c, &vr_wd, 1, &wd);
            fmi2GetReal(c, outs.as_ptr(), outs.len(), vals.as_mut_ptr());
            assert_eq!(fmi2GetDirectionalDerivative(c, outs.as_ptr(), outs.len(), &vr_wd, 1, &1.0, dz.as_mut_ptr()), fmi2OK);
            t += h;
        }
        let after = ALLOCS.load(Ordering::SeqCst);
        drop(f);
        after - before
    }
}

#[test]
fn do_step_set_real_and_get_real_allocate_nothing() {
    assert_eq!(steps(false), 0, "nodal form allocated");
    assert_eq!(steps(true), 0, "modal form allocated");
}
