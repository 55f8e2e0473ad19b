//! The numerical kernels every effect shares: material points and their periodic bonds, the
//! neighbour search, the PDDO functions, the fictitious-point values of the walls, point
//! shifting and MLS smoothing, and the weight functions they share.

pub mod mls;
pub mod neighbours;
pub mod operators;
pub mod periodic;
pub mod points;
pub mod shifting;
pub mod verlet;
pub mod walls;
pub mod weights;
