//! The linearisation check of the instance (docs/fmu.md, "Reference configuration"): a
//! warning at initialisation when the initial state is beyond what the linearisation about
//! the model's reference vouches for, and during stepping once each time the deformation
//! crosses into that range (re-armed when it comes back below 80 % of every limit).

use super::{Instance, R};
use crate::fmi::status::Failure;
use crate::model::linearisation::LinearisationCheck;
use crate::model::reference::Reference;

/// The check is re-armed once every measure is below this fraction of its limit.
const REARM: f64 = 0.8;

impl Instance {
    /// fmi2Warning (through `Err`, the call otherwise done) when the deformation is beyond the
    /// check's limits and was not at the last call (`stepping`: after a step, else at the
    /// initial state). Allocates nothing unless it warns.
    pub(super) fn check_linearisation(&mut self, stepping: bool) -> R<()> {
        let Some(sim) = self.sim.as_mut() else { return Ok(()) };
        let check = sim.linearisation_check();
        if !self.lin_warned && check.exceeded() {
            self.lin_warned = true;
            let (about, advice) = match self.params.reference {
                Reference::Undeformed => {
                    ("undeformed blade", "; set structure.reference = 1 (deflected) to linearise about the steady deflected shape")
                }
                Reference::Deflected => (
                    "deflected reference",
                    "; the blade has moved far from the steady shape of the initial inputs (a run-up, a large change of load): start the FMU nearer this operating state",
                ),
            };
            let what = if stepping {
                format!("fmi2DoStep: at t = {} s the blade", self.time)
            } else {
                "fmi2ExitInitializationMode: the initial state".to_string()
            };
            return Err(Failure::warning(format!(
                "{what} is beyond what the linearisation about the {about} vouches for: {}{advice}",
                check.describe()
            )));
        }
        if self.lin_warned && below(&check, REARM) {
            self.lin_warned = false;
        }
        Ok(())
    }
}

/// Every measure below `fraction` of its limit.
fn below(c: &LinearisationCheck, fraction: f64) -> bool {
    use crate::model::linearisation::{FORESHORTENING_LIMIT, ROTATION_LIMIT, SLOPE_RATIO_LIMIT};
    c.flap_ratio < fraction * SLOPE_RATIO_LIMIT
        && c.lag_ratio < fraction * SLOPE_RATIO_LIMIT
        && c.rotation < fraction * ROTATION_LIMIT
        && c.foreshortening < fraction * FORESHORTENING_LIMIT
}
