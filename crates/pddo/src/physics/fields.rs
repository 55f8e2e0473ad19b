//! The fields of the points that the enabled effects allocate and share: each array has one
//! entry per point (fluid points first, then the fictitious ones) and exists only when an
//! effect that owns it is on, so the outputs hold the fields of the enabled effects only.

use crate::output::{Field, FieldData};
use crate::Vec2;

/// Fields allocated for the enabled effects only; every array has one entry per point.
#[derive(Debug, Clone, Default)]
pub struct Fields {
    /// Temperature (K), with heat.
    pub temperature: Option<Vec<f64>>,
    /// Density (kg/m^3), with flow.
    pub density: Option<Vec<f64>>,
    /// Pressure (Pa), with flow.
    pub pressure: Option<Vec<f64>>,
    /// Velocity (m/s), with flow.
    pub velocity: Option<Vec<Vec2>>,
    /// Acceleration (m/s^2): all forces per unit mass, the one array of the flow's last
    /// evaluation, with flow (filled for the outputs; the first half kick of a restart uses it).
    pub acceleration: Option<Vec<Vec2>>,
    /// Interface normal the curvature and force use (with wetting the corrected n* of Eq. 70),
    /// with surface tension (filled for the outputs).
    pub normal: Option<Vec<Vec2>>,
    /// Interface curvature (1/m), with surface tension (filled for the outputs).
    pub curvature: Option<Vec<f64>>,
    /// Surface force per unit volume (N/m^3), with surface tension (filled for the outputs).
    pub surface_force: Option<Vec<Vec2>>,
    /// Interface normal before the triple-line correction (Eq. 63), with wetting.
    pub raw_normal: Option<Vec<Vec2>>,
    /// Wall normal n_sf (Eq. 66; zero away from the wetting walls), with wetting.
    pub wall_normal: Option<Vec<Vec2>>,
    /// Tangential (Marangoni) force per unit volume (N/m^3, Eq. 83), with Marangoni (filled for
    /// the outputs).
    pub marangoni_force: Option<Vec<Vec2>>,
}

impl Fields {
    /// Output view of the allocated fields, in a fixed order.
    pub fn output(&self) -> Vec<Field<'_>> {
        let mut fields = Vec::new();
        let scalars = [
            ("temperature", "K", &self.temperature),
            ("density", "kg/m^3", &self.density),
            ("pressure", "Pa", &self.pressure),
            ("curvature", "1/m", &self.curvature),
        ];
        for (name, unit, f) in scalars {
            if let Some(v) = f {
                fields.push(Field {
                    name,
                    unit,
                    data: FieldData::Scalar(v),
                });
            }
        }
        for (name, unit, f) in [
            ("velocity", "m/s", &self.velocity),
            ("acceleration", "m/s^2", &self.acceleration),
            ("normal", "1", &self.normal),
            ("surface_force", "N/m^3", &self.surface_force),
            ("raw_normal", "1", &self.raw_normal),
            ("wall_normal", "1", &self.wall_normal),
            ("marangoni_force", "N/m^3", &self.marangoni_force),
        ] {
            if let Some(v) = f {
                fields.push(Field {
                    name,
                    unit,
                    data: FieldData::Vector(v),
                });
            }
        }
        fields
    }

    /// Names of the allocated fields.
    pub fn names(&self) -> Vec<&str> {
        self.output().into_iter().map(|f| f.name).collect()
    }
}
