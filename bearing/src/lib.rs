//! The active MRF journal bearing of the paper (eqs. 2-11), in plain Rust.
//!
//! * [`mrf`]: the MRF-132DG fits (eqs. 9-11) and the coil field model.
//! * [`reynolds`]: the finite-length Reynolds equation (eq. 2) on a grid over
//!   the full 360 degrees and the bearing length, with Reynolds
//!   (Swift-Stieber) or half-Sommerfeld cavitation.
//!
//! Work in progress towards issue 4: forces, coefficients, the rotor and the
//! plant FMU's physics models are still to come.

pub mod coefficients;
pub mod mrf;
pub mod reynolds;
pub mod rotor;
