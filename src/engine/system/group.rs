//! Groups as bitmasks, as LAMMPS keeps them: `all` is bit 0, at most 32 groups.

#[derive(Debug, Clone)]
pub struct Groups {
    pub names: Vec<Option<String>>,
    /// Dynamic groups: (parent group bit, region, variable, every) evaluated by the run loop.
    pub dynamic: Vec<Option<DynamicGroup>>,
}

#[derive(Debug, Clone)]
pub struct DynamicGroup {
    pub parent: usize,
    pub region: Option<String>,
    pub variable: Option<String>,
    pub property: Option<String>,
    pub every: u64,
}

impl Default for Groups {
    fn default() -> Self {
        let mut names = vec![None; 32];
        names[0] = Some("all".to_string());
        Groups {
            names,
            dynamic: vec![None; 32],
        }
    }
}

impl Groups {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n.as_deref() == Some(name))
    }
    pub fn bit(&self, name: &str) -> Option<u32> {
        self.find(name).map(|g| 1u32 << g)
    }
    /// Find or create a group; error when all 32 slots are used.
    pub fn find_or_create(&mut self, name: &str) -> Result<usize, String> {
        if let Some(g) = self.find(name) {
            return Ok(g);
        }
        match self.names.iter().position(|n| n.is_none()) {
            Some(g) => {
                self.names[g] = Some(name.to_string());
                Ok(g)
            }
            None => Err("Too many groups".into()),
        }
    }
    pub fn delete(&mut self, g: usize) {
        self.names[g] = None;
        self.dynamic[g] = None;
    }
    pub fn list(&self) -> impl Iterator<Item = &str> {
        self.names.iter().filter_map(|n| n.as_deref())
    }
}
