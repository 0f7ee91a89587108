//! A vector formed on request and kept until what it was formed from
//! changes, in storage reused from one forming to the next.

use std::cell::{Cell, OnceCell};

/// A vector formed on the first request after it was forgotten, and kept
/// until it is forgotten again, in storage reused from one forming to the
/// next (so that forming it does not allocate). Used for the velocity of
/// the lazy representation and for the velocity a
/// [`Simulation`](crate::problem::Simulation) scatters to all DOFs.
pub(crate) struct FormedOnRequest {
    formed: OnceCell<Vec<f64>>,
    /// The storage of `formed` between uses.
    spare: Cell<Vec<f64>>,
}

impl FormedOnRequest {
    /// Not formed yet, with storage for `len` values.
    pub(crate) fn with_capacity(len: usize) -> FormedOnRequest {
        FormedOnRequest {
            formed: OnceCell::new(),
            spare: Cell::new(Vec::with_capacity(len)),
        }
    }

    /// Formed already, as `values`.
    pub(crate) fn formed(values: Vec<f64>) -> FormedOnRequest {
        FormedOnRequest {
            formed: OnceCell::from(values),
            spare: Cell::new(Vec::new()),
        }
    }

    /// The vector, formed now by `form` (which sizes and fills the storage
    /// it is given) if it was forgotten.
    pub(crate) fn get_or_form(&self, form: impl FnOnce(&mut Vec<f64>)) -> &[f64] {
        self.formed.get_or_init(|| {
            let mut values = self.spare.take();
            form(&mut values);
            values
        })
    }

    /// Whether the vector is formed.
    pub(crate) fn is_formed(&self) -> bool {
        self.formed.get().is_some()
    }

    /// Forget the vector (what it was formed from changed), keeping its
    /// storage.
    pub(crate) fn forget(&mut self) {
        if let Some(values) = self.formed.take() {
            self.spare.set(values);
        }
    }

    /// The vector, if formed, handed over (it is forgotten).
    pub(crate) fn take(&mut self) -> Option<Vec<f64>> {
        self.formed.take()
    }

    /// Storage to form the vector in next time.
    pub(crate) fn keep_storage(&mut self, storage: Vec<f64>) {
        self.spare.set(storage);
    }

    /// Formed as a copy of `values` (in the kept storage).
    pub(crate) fn set(&mut self, values: &[f64]) {
        self.forget();
        let mut storage = self.spare.take();
        storage.clear();
        storage.extend_from_slice(values);
        self.formed = OnceCell::from(storage);
    }
}

impl std::fmt::Debug for FormedOnRequest {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FormedOnRequest")
            .field("formed", &self.formed.get().is_some())
            .finish()
    }
}
