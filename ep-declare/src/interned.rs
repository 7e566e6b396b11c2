//! The `'static` metadata ep-core's traits ask for (`&'static SystemInfo`, the LaTeX, a
//! gauge), interned: a value made at run time can only be `'static` by living for the rest of
//! the program, so each distinct value is leaked once and every later declaration with the
//! same metadata shares it. A notebook that declares the same system in a loop (a fit, a scan
//! of parameter values, which are not part of the metadata) therefore leaks nothing after the
//! first time; memory grows only with the number of distinct declarations whose `'static`
//! metadata is asked for, and with what is new in them: strings are interned one by one
//! ([`interned_str`]), so names shared with earlier declarations are not copied again.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock, PoisonError};

type Table = HashMap<(TypeId, String), &'static (dyn Any + Send + Sync)>;

static TABLE: OnceLock<Mutex<Table>> = OnceLock::new();

/// The value interned under `key` (a complete description of it: equal keys must mean equal
/// values), made by `make` and leaked the first time.
pub(crate) fn interned<T: Any + Send + Sync>(key: String, make: impl FnOnce() -> T) -> &'static T {
    let table = TABLE.get_or_init(|| Mutex::new(HashMap::new()));
    // A panic elsewhere while the table was locked leaves it consistent (entries are only
    // ever inserted whole), so a poisoned lock is still usable.
    let lock = || table.lock().unwrap_or_else(PoisonError::into_inner);
    let slot = (TypeId::of::<T>(), key);
    if let Some(value) = lock().get(&slot).and_then(|v| v.downcast_ref::<T>()) {
        return value;
    }
    // Made without the lock: `make` may intern the parts of its value.
    let made = make();
    let mut table = lock();
    if let Some(value) = table.get(&slot).and_then(|v| v.downcast_ref::<T>()) {
        // Another thread interned the same key meanwhile; `made` is dropped.
        return value;
    }
    let value: &'static T = Box::leak(Box::new(made));
    table.insert(slot, value);
    value
}

/// `s` with the `'static` lifetime, one copy per distinct string however many declarations
/// use it (names such as `p1` or `energy` recur across declarations, so a new declaration
/// leaks only the strings no earlier one had).
pub(crate) fn interned_str(s: &str) -> &'static str {
    interned(s.to_string(), || s.to_string()).as_str()
}

/// The list `v` of interned strings, itself interned (`v` is its own key).
pub(crate) fn interned_strs(v: &[String]) -> &'static [&'static str] {
    let key = format!("{v:?}");
    interned(key, || {
        v.iter().map(|s| interned_str(s)).collect::<Vec<_>>()
    })
    .as_slice()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_keys_share_one_value_and_types_do_not_collide() {
        let a = interned("k".to_string(), || vec![1.0_f64, 2.0]);
        let b = interned("k".to_string(), || vec![3.0_f64]);
        assert!(std::ptr::eq(a, b));
        assert_eq!(*b, vec![1.0, 2.0]);
        let c = interned("k".to_string(), || String::from("other type"));
        assert_eq!(c, "other type");
        let d = interned("k2".to_string(), || vec![3.0_f64]);
        assert!(!std::ptr::eq(a, d));
    }
}
