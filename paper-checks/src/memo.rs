//! Process-wide memos of expensive results (runs, glasses), so that a figure that reads another
//! figure's runs, or a scene built twice, does not compute them again.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use crate::error::{Error, Result};

/// Values of type `V` by string key, computed once per process.
pub struct Memo<V> {
    map: OnceLock<Mutex<HashMap<String, Arc<V>>>>,
}

impl<V> Memo<V> {
    pub const fn new() -> Self {
        Self {
            map: OnceLock::new(),
        }
    }

    /// The value of `key`, computed by `make` on first use (the lock is not held while it
    /// runs).
    pub fn get_or(&self, key: String, make: impl FnOnce() -> Result<V>) -> Result<Arc<V>> {
        let map = self.map.get_or_init(Default::default);
        if let Some(v) = map.lock().map_err(|_| poisoned())?.get(&key) {
            return Ok(v.clone());
        }
        let v = Arc::new(make()?);
        map.lock().map_err(|_| poisoned())?.insert(key, v.clone());
        Ok(v)
    }
}

impl<V> Default for Memo<V> {
    fn default() -> Self {
        Self::new()
    }
}

fn poisoned() -> Error {
    Error::Usage("a memo of computed results was poisoned by a panic".into())
}
