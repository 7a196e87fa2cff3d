//! The current value of every variable, indexed by value reference.

use model_description::{Kind, ModelDescription};

#[derive(Debug, Clone, Copy, PartialEq)]
enum Slot {
    Unused,
    Real(f64),
    Boolean(bool),
}

/// Values of all variables of one instance: parameters, inputs and outputs.
/// Starts from the start values of the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    slots: Vec<Slot>,
}

impl Values {
    pub fn from_description(md: &ModelDescription) -> Self {
        let len = md
            .variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        let mut slots = vec![Slot::Unused; len];
        for v in &md.variables {
            slots[v.value_reference as usize] = match v.kind {
                Kind::Real { start, .. } => Slot::Real(start.unwrap_or(0.0)),
                Kind::Boolean { start } => Slot::Boolean(start.unwrap_or(false)),
            };
        }
        Self { slots }
    }

    /// The Real with value reference `vr`. A model asking for a value
    /// reference that is not a Real of its own table is a bug in the model.
    pub fn real(&self, vr: u32) -> f64 {
        match self.slots.get(vr as usize) {
            Some(Slot::Real(v)) => *v,
            other => panic!("model bug: vr {vr} is not a Real ({other:?})"),
        }
    }

    pub fn set_real(&mut self, vr: u32, value: f64) {
        match self.slots.get_mut(vr as usize) {
            Some(Slot::Real(v)) => *v = value,
            other => panic!("model bug: vr {vr} is not a Real ({other:?})"),
        }
    }

    pub fn boolean(&self, vr: u32) -> bool {
        match self.slots.get(vr as usize) {
            Some(Slot::Boolean(v)) => *v,
            other => panic!("model bug: vr {vr} is not a Boolean ({other:?})"),
        }
    }

    pub fn set_boolean(&mut self, vr: u32, value: bool) {
        match self.slots.get_mut(vr as usize) {
            Some(Slot::Boolean(v)) => *v = value,
            other => panic!("model bug: vr {vr} is not a Boolean ({other:?})"),
        }
    }
}
