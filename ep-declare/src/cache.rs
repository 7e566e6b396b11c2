//! The cache of declarations: declaring a text that was declared recently again (a notebook
//! cell run twice, a loop over parameter values) reuses its checked, derived and compiled
//! declaration instead of deriving and compiling it anew.
//!
//! It keeps the [`CAPACITY`] most recently declared texts (with their back end), the least
//! recently used evicted first; everything else a declaration holds (tapes, native code,
//! metadata) is freed when its last clone is dropped. A hit with other parameter values
//! specializes the tapes for them; native code reads the values at run time and is reused
//! as it is (first-order declarations: compiled anew for the values).

use std::collections::{BTreeMap, VecDeque};
use std::sync::{Mutex, PoisonError};

use crate::backend::Backend;
use crate::declaration::Declaration;

/// How many declarations the cache keeps.
pub const CAPACITY: usize = 16;

struct Entry {
    text: String,
    backend: Backend,
    declaration: Declaration,
}

static CACHE: Mutex<VecDeque<Entry>> = Mutex::new(VecDeque::new());

/// The cached declaration of `text` made with `backend`, at the parameter values `params`,
/// or `None` (not cached, or `params` not exactly one finite value per parameter: the
/// uncached path then reports what is wrong).
pub(crate) fn lookup(
    text: &str,
    params: &BTreeMap<String, f64>,
    backend: Backend,
) -> Option<Declaration> {
    // A panic elsewhere while the cache was locked leaves it consistent (entries are moved
    // whole), so a poisoned lock is still usable.
    let mut cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
    let k = cache
        .iter()
        .position(|e| e.backend == backend && e.text == text)?;
    let entry = cache.remove(k)?;
    let mut d = entry.declaration.clone();
    cache.push_front(entry);
    drop(cache);
    let names = d.parameter_names();
    if params.len() != names.len() {
        return None;
    }
    let values = names
        .iter()
        .map(|n| params.get(n).copied().filter(|v| v.is_finite()))
        .collect::<Option<Vec<f64>>>()?;
    d.set_values(values);
    Some(d)
}

/// Keep `declaration` of `text` (made with `backend`), evicting the least recently used
/// beyond [`CAPACITY`].
pub(crate) fn insert(text: &str, backend: Backend, declaration: &Declaration) {
    let mut cache = CACHE.lock().unwrap_or_else(PoisonError::into_inner);
    cache.retain(|e| !(e.backend == backend && e.text == text));
    cache.push_front(Entry {
        text: text.to_string(),
        backend,
        declaration: declaration.clone(),
    });
    cache.truncate(CAPACITY);
}

/// Empty the cache (its declarations are freed with their last clone).
pub fn clear() {
    CACHE.lock().unwrap_or_else(PoisonError::into_inner).clear();
}
