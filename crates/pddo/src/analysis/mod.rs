//! Measurements on a simulation's state or its series: the bodies of a painted lattice, the
//! contact angle of a fitted circle, the equilibrium of a decaying oscillation.

pub mod bodies;
pub mod contact_angle;
pub mod equilibrium;
