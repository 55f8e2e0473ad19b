//! pddo: a Lagrangian peridynamic differential operator (PDDO) solver for 2D multiphase flow.

pub mod neighbours;
pub mod operators;
pub mod scene;

/// A 2D vector of the physics (positions, velocities, gradients).
pub type Vec2 = nalgebra::Vector2<f64>;
