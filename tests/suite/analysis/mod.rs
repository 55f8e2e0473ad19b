mod contact_angle;
mod equilibrium;
