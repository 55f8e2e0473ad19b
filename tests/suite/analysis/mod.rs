mod bodies;
mod contact_angle;
mod equilibrium;
