//! Arrays of an exact length in the model file: serde reads a `[T; N]` field from the first
//! `N` entries of a longer array and drops the rest silently (strings, a million numbers), so
//! `xyz = [0, 0, 0, "junk"]` read as the origin. Here every fixed-length array is read whole,
//! and one of another length is an error naming its length.

use std::fmt;
use std::marker::PhantomData;

use serde::de::{self, Deserialize, Deserializer, IgnoredAny, SeqAccess, Visitor};

/// `[T; N]`, read from an array of exactly `N` entries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Exactly<T, const N: usize>(pub [T; N]);

impl<'de, T: Deserialize<'de>, const N: usize> Deserialize<'de> for Exactly<T, N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ExactVisitor::<T, N>(PhantomData))
    }
}

/// The visitor of [`Exactly`]: `N` entries as `T`, then any further entry counted (read as
/// anything) for the message.
struct ExactVisitor<T, const N: usize>(PhantomData<T>);

impl<'de, T: Deserialize<'de>, const N: usize> Visitor<'de> for ExactVisitor<T, N> {
    type Value = Exactly<T, N>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of exactly {N} entries")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut items = Vec::with_capacity(N);
        while items.len() < N {
            match seq.next_element::<T>()? {
                Some(x) => items.push(x),
                None => return Err(de::Error::invalid_length(items.len(), &self)),
            }
        }
        let mut extra = 0usize;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            extra += 1;
        }
        if extra > 0 {
            return Err(de::Error::invalid_length(N + extra, &self));
        }
        match items.try_into() {
            Ok(array) => Ok(Exactly(array)),
            Err(_) => Err(de::Error::invalid_length(N, &self)),
        }
    }
}

/// A `[T; N]` field read with [`Exactly`] (`#[serde(deserialize_with = "exact")]`).
pub(crate) fn exact<'de, D, T, const N: usize>(d: D) -> Result<[T; N], D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Exactly::<T, N>::deserialize(d).map(|e| e.0)
}

/// An optional `[T; N]` field read with [`Exactly`] (with `#[serde(default)]`).
pub(crate) fn exact_option<'de, D, T, const N: usize>(d: D) -> Result<Option<[T; N]>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<Exactly<T, N>>::deserialize(d).map(|o| o.map(|e| e.0))
}

/// A universal joint's optional `axes`: two arrays of three numbers, each exactly.
pub(crate) fn exact_axes<'de, D>(d: D) -> Result<Option<[[f64; 3]; 2]>, D::Error>
where
    D: Deserializer<'de>,
{
    Option::<Exactly<Exactly<f64, 3>, 2>>::deserialize(d)
        .map(|o| o.map(|Exactly([a, b])| [a.0, b.0]))
}
