//! The fields of the points that the enabled effects allocate and share. Each effect declares
//! the keys of the fields it owns (a [`FieldKey`]: name, unit, scalar or vector) and allocates
//! them when it is built; another effect reads them through the owner's keys. Every array has
//! one entry per point (fluid points first, then the fictitious ones) and exists only while an
//! effect that owns it is on, so the outputs hold the fields of the enabled effects only, the
//! scalars first and each kind in the order the effects allocated them.

use std::marker::PhantomData;

use crate::output::{Field, FieldData};
use crate::Vec2;

/// The name, unit and kind (`f64` or `Vec2`) of a field.
#[derive(Debug)]
pub struct FieldKey<T> {
    pub name: &'static str,
    /// SI unit, `1` for a dimensionless field.
    pub unit: &'static str,
    kind: PhantomData<fn() -> T>,
}

impl<T> Clone for FieldKey<T> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<T> Copy for FieldKey<T> {}

impl FieldKey<f64> {
    pub const fn scalar(name: &'static str, unit: &'static str) -> FieldKey<f64> {
        FieldKey {
            name,
            unit,
            kind: PhantomData,
        }
    }
}

impl FieldKey<Vec2> {
    pub const fn vector(name: &'static str, unit: &'static str) -> FieldKey<Vec2> {
        FieldKey {
            name,
            unit,
            kind: PhantomData,
        }
    }
}

/// The allocated fields of one kind, in the order of allocation: (name, unit, values).
type Slots<T> = Vec<(&'static str, &'static str, Vec<T>)>;

/// The kinds of values a field holds.
pub trait FieldKind: Sized {
    fn slots(fields: &Fields) -> &Slots<Self>;
    fn slots_mut(fields: &mut Fields) -> &mut Slots<Self>;
}

impl FieldKind for f64 {
    fn slots(fields: &Fields) -> &Slots<f64> {
        &fields.scalars
    }

    fn slots_mut(fields: &mut Fields) -> &mut Slots<f64> {
        &mut fields.scalars
    }
}

impl FieldKind for Vec2 {
    fn slots(fields: &Fields) -> &Slots<Vec2> {
        &fields.vectors
    }

    fn slots_mut(fields: &mut Fields) -> &mut Slots<Vec2> {
        &mut fields.vectors
    }
}

/// Fields allocated for the enabled effects only; every array has one entry per point.
#[derive(Debug, Clone, Default)]
pub struct Fields {
    scalars: Slots<f64>,
    vectors: Slots<Vec2>,
}

impl Fields {
    /// Allocates the field of `key` with `values` (or replaces its values).
    pub fn insert<T: FieldKind>(&mut self, key: FieldKey<T>, values: Vec<T>) {
        let slots = T::slots_mut(self);
        match slots.iter_mut().find(|(name, ..)| *name == key.name) {
            Some(slot) => slot.2 = values,
            None => slots.push((key.name, key.unit, values)),
        }
    }

    /// The field of `key`, when an enabled effect allocated it.
    pub fn get<T: FieldKind>(&self, key: FieldKey<T>) -> Option<&[T]> {
        T::slots(self)
            .iter()
            .find(|(name, ..)| *name == key.name)
            .map(|(.., values)| values.as_slice())
    }

    pub fn get_mut<T: FieldKind>(&mut self, key: FieldKey<T>) -> Option<&mut [T]> {
        T::slots_mut(self)
            .iter_mut()
            .find(|(name, ..)| *name == key.name)
            .map(|(.., values)| values.as_mut_slice())
    }

    /// Several fields of one kind at once, when all are allocated and the keys differ.
    pub fn get_disjoint_mut<T: FieldKind, const N: usize>(
        &mut self,
        keys: [FieldKey<T>; N],
    ) -> Option<[&mut [T]; N]> {
        let slots = T::slots_mut(self);
        let mut indices = [0; N];
        for (index, key) in indices.iter_mut().zip(keys) {
            *index = slots.iter().position(|(name, ..)| *name == key.name)?;
        }
        let chosen = slots.get_disjoint_mut(indices).ok()?;
        Some(chosen.map(|(.., values)| values.as_mut_slice()))
    }

    /// Output view of the allocated fields: the scalars, then the vectors, each in the order
    /// of allocation.
    pub fn output(&self) -> Vec<Field<'_>> {
        let scalars = self.scalars.iter().map(|(name, unit, values)| Field {
            name,
            unit,
            data: FieldData::Scalar(values),
        });
        let vectors = self.vectors.iter().map(|(name, unit, values)| Field {
            name,
            unit,
            data: FieldData::Vector(values),
        });
        scalars.chain(vectors).collect()
    }

    /// Names of the allocated fields, in the order of [`Fields::output`].
    pub fn names(&self) -> Vec<&str> {
        self.output().into_iter().map(|f| f.name).collect()
    }
}
