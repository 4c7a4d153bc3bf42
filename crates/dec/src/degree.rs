//! Type-level degrees, dimensions and primality: what makes `d` on the wrong degree a
//! compile error.

use std::fmt::Debug;

/// A form degree k ∈ {0, 1, 2, 3} as a type.
pub trait Degree: Copy + Debug + Default + Send + Sync + 'static {
    /// The degree as a number.
    const K: usize;
}

/// Degree 0.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D0;
/// Degree 1.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D1;
/// Degree 2.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D2;
/// Degree 3.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct D3;

impl Degree for D0 {
    const K: usize = 0;
}
impl Degree for D1 {
    const K: usize = 1;
}
impl Degree for D2 {
    const K: usize = 2;
}
impl Degree for D3 {
    const K: usize = 3;
}

/// Degrees with a successor: the domain of d.
pub trait Succ: Degree {
    /// k + 1.
    type Next: Degree;
}
impl Succ for D0 {
    type Next = D1;
}
impl Succ for D1 {
    type Next = D2;
}
impl Succ for D2 {
    type Next = D3;
}

/// Degrees with a predecessor: the domain of δ.
pub trait Pred: Degree {
    /// k − 1.
    type Prev: Degree;
}
impl Pred for D1 {
    type Prev = D0;
}
impl Pred for D2 {
    type Prev = D1;
}
impl Pred for D3 {
    type Prev = D2;
}

/// The dimension n of the complexes a calculus works on, as a type.
pub trait Dimension: Copy + Debug + Default + Send + Sync + 'static {
    /// n as a number.
    const N: usize;
}

/// Graphs (1-complexes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dim1;
/// Surfaces and images (2-complexes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dim2;
/// Volumes (3-complexes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dim3;

impl Dimension for Dim1 {
    const N: usize = 1;
}
impl Dimension for Dim2 {
    const N: usize = 2;
}
impl Dimension for Dim3 {
    const N: usize = 3;
}

/// Degree k exists in dimension N (k ≤ n), with its complement n − k: the Hodge star maps
/// primal k-forms to dual (n−k)-forms.
pub trait InDim<N: Dimension>: Degree {
    /// n − k.
    type Complement: Degree + InDim<N>;
}

macro_rules! in_dim {
    ($n:ty: $($k:ty => $c:ty),*) => { $(impl InDim<$n> for $k { type Complement = $c; })* };
}
in_dim!(Dim1: D0 => D1, D1 => D0);
in_dim!(Dim2: D0 => D2, D1 => D1, D2 => D0);
in_dim!(Dim3: D0 => D3, D1 => D2, D2 => D1, D3 => D0);

/// Primal or dual, as a type.
pub trait Primality: Copy + Debug + Default + Send + Sync + 'static {
    /// True for dual forms.
    const IS_DUAL: bool;
    /// The other one.
    type Opposite: Primality;
}

/// Forms on the primal complex: one value per primal k-cell.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Primal;
/// Forms on the dual complex: a dual k-form has one value per dual k-cell, that is per
/// primal (n−k)-cell, indexed like those.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dual;

impl Primality for Primal {
    const IS_DUAL: bool = false;
    type Opposite = Dual;
}
impl Primality for Dual {
    const IS_DUAL: bool = true;
    type Opposite = Primal;
}
