//! Reduction of a complex before the Smith normal form: coreductions and elementary
//! collapses, which preserve integral homology and run in linear time in practice.
//!
//! **S-complexes.** Following M. Mrozek and B. Batko, "Coreduction homology algorithm"
//! (Discrete Comput. Geom. 41, 2009), the complex is reduced as an S-complex: a set S of cells
//! with the boundary restricted to S. Two moves keep the restricted boundary a chain complex
//! with the same homology, and need no arithmetic at all (no fill-in, unlike Gaussian
//! elimination of an arbitrary unit pivot):
//!
//! - a *coreduction* removes a cell a with a single face b in S (∂_S a = ±b) together with b
//!   ([`coreduction`]);
//! - an *elementary collapse* removes a cell b with a single coface a in S together with a
//!   ([`collapse`]) — the free-face reductions of the acyclic-subspace algorithm of CHomP and
//!   CAPD::RedHom (Mischaikow, Mrozek and collaborators).
//!
//! Both are the reductions of discrete Morse theory by one matched pair (R. Forman, "Morse
//! theory for cell complexes", Adv. Math. 134, 1998), in the special cases where the Morse
//! boundary is the restriction. When neither move is possible and a vertex is left, it is
//! removed as a critical cell: it accounts for one Z summand of H₀. Cells are taken from
//! queues: a cell is queued when its count of faces or cofaces in S drops to one, so the
//! whole reduction is one pass over the incidences, O(Σ nnz ∂ₖ) with the coface lists.
//!
//! **What is left** (the cells of S at the end, typically a few hundred on a mesh of a
//! million cells, none of them vertices) goes through the sparse unit-pivot elimination and
//! the dense Smith normal form as before, with the restricted boundary: Hₖ(C) = Hₖ(S) ⊕ (Z^c
//! in degree 0, c the number of critical vertices), torsion included.
//!
//! **Generators.** Integer generators of Hₖ(S) computed on the remainder are mapped back to
//! genuine cycles of the complex by the chain maps of the moves ([`lift`]); torsion witnesses
//! σ (∂σ = t·γ) are mapped the same way and stay witnesses.
//!
//! **Preconditions.** The reduction is used when the boundary of every edge has augmentation
//! zero (its coefficients sum to 0, as for every edge with two distinct end points) and
//! every incidence count fits `u32`; otherwise [`homology`](crate::homology) runs the
//! unreduced computation, the oracle in the tests ([`homology_unreduced`](crate::homology_unreduced)).

mod collapse;
mod coreduction;
mod lift;
mod scomplex;

use crate::chain_complex::{ChainComplex, Chains, checked_boundary};
use crate::chains::{HomologyGenerator, SparseChain, generators_of};
use crate::snf::{Column, normalise};
use crate::{Homology, TopologyError, homology_of};
use coreduction::Coreduction;
use scomplex::SComplex;
use stokes_complex::CellComplex;

/// What the reduction did to a complex, from [`reduction_summary`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReductionSummary {
    /// The cell counts (n₀, …, n_dim) of the complex.
    pub cells: Vec<usize>,
    /// The cell counts left for the Smith normal form, per degree.
    pub remaining: Vec<usize>,
    /// The number of coreduction pairs removed.
    pub coreductions: usize,
    /// The number of collapse pairs removed.
    pub collapses: usize,
    /// The number of vertices removed as critical cells (each a Z summand of H₀).
    pub critical_vertices: usize,
    /// False when the complex did not meet the preconditions (an edge whose boundary has
    /// non-zero augmentation, or too many incidences for `u32`): nothing was reduced and
    /// homology runs unreduced.
    pub reduced: bool,
}

/// The S-complex left by the reduction, a chain complex in its own right (degree k: the
/// k-cells left, in increasing order; differential: the restricted boundary).
pub(crate) struct Reduced<'a, C: ?Sized> {
    c: &'a C,
    critical_vertices: Vec<u32>,
    kept: Vec<Vec<u32>>,
    /// The coreductions, by the degree of their cell a (recorded only when asked for).
    log: Vec<Vec<Coreduction>>,
    coreductions: usize,
    collapses: usize,
}

/// True when ∂₁ of every edge has coefficients summing to zero (so H₀ splits off the
/// critical vertices, see [`coreduction`]).
fn augmentation_vanishes<C: CellComplex + ?Sized>(c: &C) -> Result<bool, TopologyError> {
    if c.dim() == 0 {
        return Ok(true);
    }
    let b = checked_boundary(c, 1)?;
    Ok((0..b.ncols()).all(|j| b.column(j).map(|(_, s)| s as i32).sum::<i32>() == 0))
}

/// Reduces `c` by collapses and coreductions (with critical vertices where both stop), and
/// with `RECORD` keeps the coreductions for mapping chains back. `None` when the
/// preconditions fail.
pub(crate) fn reduce<const RECORD: bool, C: CellComplex + ?Sized>(
    c: &C,
) -> Result<Option<Reduced<'_, C>>, TopologyError> {
    for k in 1..=c.dim() {
        checked_boundary(c, k)?;
    }
    if !augmentation_vanishes(c)? {
        return Ok(None);
    }
    let Some(mut s) = SComplex::new(c)? else {
        return Ok(None);
    };
    let mut log = vec![Vec::new(); c.dim() + 1];
    let mut critical_vertices = Vec::new();
    let (mut coreductions, mut collapses) = (0, 0);
    let mut next_vertex = 0;
    loop {
        coreductions += coreduction::coreduce::<RECORD>(&mut s, &mut log);
        collapses += collapse::collapse(&mut s);
        if !s.coreducible.is_empty() {
            continue;
        }
        match coreduction::remove_critical_vertex(&mut s, &mut next_vertex) {
            Some(v) => critical_vertices.push(v),
            None => break,
        }
    }
    let kept = (0..=c.dim()).map(|k| s.remaining(k)).collect();
    Ok(Some(Reduced {
        c,
        critical_vertices,
        kept,
        log,
        coreductions,
        collapses,
    }))
}

impl<C: CellComplex + ?Sized> ChainComplex for Reduced<'_, C> {
    fn top(&self) -> usize {
        self.c.dim()
    }
    fn rank(&self, k: usize) -> usize {
        self.kept.get(k).map_or(0, Vec::len)
    }
    fn differential(&self, k: usize) -> Result<Vec<Column>, TopologyError> {
        let b = checked_boundary(self.c, k)?;
        let rows = &self.kept[k - 1];
        // entries are ±1 and rows do not repeat within a column: normalising cannot overflow
        Ok(self.kept[k]
            .iter()
            .map(|&j| {
                let col: Column = b
                    .column(j as usize)
                    .filter_map(|(r, s)| {
                        let r = rows.binary_search(&(r as u32)).ok()?;
                        Some((r as u32, s as i64))
                    })
                    .collect();
                normalise(col).unwrap_or_default()
            })
            .collect())
    }
    fn overflow(&self, k: usize) -> TopologyError {
        TopologyError::Overflow { degree: k }
    }
}

/// The integral homology of `c` through the reduction (the unreduced computation where its
/// preconditions fail).
pub(crate) fn homology<C: CellComplex + ?Sized>(c: &C) -> Result<Homology, TopologyError> {
    let Some(r) = reduce::<false, C>(c)? else {
        return homology_of(&Chains(c));
    };
    let mut h = homology_of(&r)?;
    h.betti[0] += r.critical_vertices.len();
    Ok(h)
}

/// Generators of Hₖ(c; Z) for every degree through the reduction: those of the remainder
/// mapped back to cycles of `c`, and one free generator per critical vertex in degree 0.
pub(crate) fn generators<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<Vec<Vec<HomologyGenerator>>, TopologyError> {
    let Some(r) = reduce::<true, C>(c)? else {
        return generators_of(&Chains(c));
    };
    let mut gens = generators_of(&r)?;
    let mut scratch: Vec<Vec<i64>> = (0..=c.dim())
        .map(|k| vec![0; if k == 0 { 0 } else { c.num_cells(k - 1) }])
        .collect();
    // chain of the remainder in degree d ↦ chain of c
    let mut back = |d: usize, chain: SparseChain| -> Result<SparseChain, TopologyError> {
        let ids = &r.kept[d];
        let chain: SparseChain = chain
            .into_iter()
            .map(|(i, x)| (ids[i] as usize, x))
            .collect();
        if d == 0 {
            return Ok(chain);
        }
        let b = checked_boundary(c, d)?;
        lift::lift(b, &r.log[d], chain, &mut scratch[d])
            .ok_or(TopologyError::Overflow { degree: d })
    };
    for (k, degree) in gens.iter_mut().enumerate() {
        for g in degree.iter_mut() {
            g.chain = back(k, std::mem::take(&mut g.chain))?;
            if !g.bounding.is_empty() {
                g.bounding = back(k + 1, std::mem::take(&mut g.bounding))?;
            }
        }
    }
    let vertices = r.critical_vertices.iter().map(|&v| HomologyGenerator {
        order: 0,
        chain: vec![(v as usize, 1)],
        bounding: Vec::new(),
    });
    gens[0].splice(0..0, vertices);
    Ok(gens)
}

/// What the reduction does to `c` before the Smith normal form: the cells left per degree,
/// the coreduction and collapse pairs removed and the critical vertices (method in the
/// [module documentation](self)).
///
/// # Errors
/// As [`homology`](crate::homology): [`TopologyError::Complex`] or
/// [`TopologyError::LengthMismatch`] for a boundary operator the complex fails to give.
///
/// ```
/// use stokes_complex::generators;
/// let torus = generators::torus(1.0, 0.3, 40, 20).unwrap();
/// let s = stokes_topology::reduction_summary(&torus).unwrap();
/// assert!(s.reduced && s.critical_vertices == 1);
/// let (left, cells): (usize, usize) = (s.remaining.iter().sum(), s.cells.iter().sum());
/// assert!(left * 10 < cells); // of 4,800 cells
/// ```
pub fn reduction_summary<C: CellComplex + ?Sized>(
    c: &C,
) -> Result<ReductionSummary, TopologyError> {
    let cells = c.cell_counts();
    Ok(match reduce::<false, C>(c)? {
        Some(r) => ReductionSummary {
            remaining: r.kept.iter().map(Vec::len).collect(),
            cells,
            coreductions: r.coreductions,
            collapses: r.collapses,
            critical_vertices: r.critical_vertices.len(),
            reduced: true,
        },
        None => ReductionSummary {
            remaining: cells.clone(),
            cells,
            coreductions: 0,
            collapses: 0,
            critical_vertices: 0,
            reduced: false,
        },
    })
}
