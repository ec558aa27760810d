//! Groups: up to 32 named sets of atoms, one bit each in the per-atom mask (LAMMPS `group.cpp`).
//! Group `all` is bit 0 and always exists. Membership is static: `group` assigns bits to the atoms
//! present when it is issued; atoms created later join `all` and whatever group their creator says.

use crate::error::{Diag, Result};

pub const MAX_GROUPS: usize = 32;

#[derive(Clone, Debug, PartialEq)]
pub struct Groups {
    /// name of each bit; None for a free slot
    pub names: Vec<Option<String>>,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; MAX_GROUPS];
        names[0] = Some("all".to_string());
        Groups { names }
    }
}

impl Groups {
    pub fn bit(&self, name: &str) -> Option<u32> {
        self.names
            .iter()
            .position(|n| n.as_deref() == Some(name))
            .map(|k| 1u32 << k)
    }

    /// The bit of a group that must exist.
    pub fn require(&self, name: &str) -> Result<u32> {
        self.bit(name).ok_or_else(|| {
            let known: Vec<&str> = self.names.iter().flatten().map(|s| s.as_str()).collect();
            let mut d = Diag::new(format!(
                "no group with this ID: defined groups are {}",
                known.join(", ")
            ))
            .word(name);
            if let Some(h) = crate::error::did_you_mean(name, known.iter().copied()) {
                d = d.help(h);
            }
            d
        })
    }

    /// The bit of `name`, creating the group if needed.
    pub fn find_or_create(&mut self, name: &str) -> Result<u32> {
        if let Some(b) = self.bit(name) {
            return Ok(b);
        }
        let slot =
            self.names.iter().position(|n| n.is_none()).ok_or_else(|| {
                Diag::new("too many groups: LAMMPS and sable allow 32").word(name)
            })?;
        self.names[slot] = Some(name.to_string());
        Ok(1 << slot)
    }

    pub fn delete(&mut self, name: &str) -> Result<u32> {
        if name == "all" {
            return Err(Diag::new("group all cannot be deleted").word(name));
        }
        let b = self.require(name)?;
        self.names[b.trailing_zeros() as usize] = None;
        Ok(b)
    }
}
