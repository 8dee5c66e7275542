//! Arrays that Embree reads in place instead of copying: shared, immutable, and padded the way
//! Embree asks of shared buffers (its 16-byte loads may read past the last element).

use std::sync::Arc;

/// An immutable array with room for one more element after its last; cloning shares it.
#[derive(Debug, Clone, PartialEq)]
pub struct SharedBuffer<T>(Arc<Vec<T>>);

impl<T> SharedBuffer<T> {
    /// The first element's address: Embree reads `len() + 1` elements' worth of bytes from it.
    pub(crate) fn as_ptr(&self) -> *const T {
        self.0.as_ptr()
    }

    /// A handle that keeps the array alive while Embree holds its address.
    pub(crate) fn keep_alive(&self) -> Arc<dyn Send + Sync>
    where
        T: Send + Sync + 'static,
    {
        self.0.clone()
    }
}

impl<T> From<Vec<T>> for SharedBuffer<T> {
    fn from(mut items: Vec<T>) -> Self {
        // The padding: never written, only there to be readable.
        items.reserve_exact(1);
        SharedBuffer(Arc::new(items))
    }
}

impl<T> Default for SharedBuffer<T> {
    fn default() -> Self {
        Vec::new().into()
    }
}

impl<T> std::ops::Deref for SharedBuffer<T> {
    type Target = [T];

    fn deref(&self) -> &[T] {
        &self.0
    }
}

impl<T> FromIterator<T> for SharedBuffer<T> {
    fn from_iter<I: IntoIterator<Item = T>>(items: I) -> Self {
        items.into_iter().collect::<Vec<T>>().into()
    }
}

impl<'a, T> IntoIterator for &'a SharedBuffer<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}
