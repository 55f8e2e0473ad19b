//! Measurements on a simulation's state or its series: flow diagnostics, the contact angle of
//! a fitted circle, the equilibrium of a decaying oscillation.

pub mod contact_angle;
pub mod equilibrium;
