//! Threads: how many, and work split over fixed chunks.
//!
//! With the `parallel` feature (default) the work runs on rayon's current thread pool, whose
//! size follows `RAYON_NUM_THREADS` (or every core), a global pool the program built
//! (`stokes --threads N`), or a pool the caller installs (`ThreadPool::install`). Without it,
//! or with one thread, everything is the sequential code.
//!
//! Reductions never use a dynamic split: the work is cut into [`chunks`] that depend only on
//! the problem size and the thread count, each chunk is reduced in order, and the partial
//! results are combined in chunk order — so for a fixed thread count every result is
//! reproducible bit for bit, and with one thread it is the sequential one.

use std::ops::Range;

/// The number of threads the parallel code uses here (1 without the `parallel` feature).
pub fn threads() -> usize {
    #[cfg(feature = "parallel")]
    {
        rayon::current_num_threads().max(1)
    }
    #[cfg(not(feature = "parallel"))]
    {
        1
    }
}

/// faer's parallelism for the current thread count: `Par::Seq` with one thread.
pub(crate) fn faer_par() -> faer::Par {
    match threads() {
        1 => faer::Par::Seq,
        #[cfg(feature = "parallel")]
        n => faer::Par::rayon(n),
        #[cfg(not(feature = "parallel"))]
        _ => faer::Par::Seq,
    }
}

/// `0..n` cut into `parts` contiguous ranges whose lengths differ by at most one (fewer
/// when `n < parts`; one empty range when `n = 0`).
pub fn chunks(n: usize, parts: usize) -> Vec<Range<usize>> {
    let parts = parts.clamp(1, n.max(1));
    (0..parts)
        .map(|p| (n * p / parts)..(n * (p + 1) / parts))
        .collect()
}

/// How many chunks to cut `n` items into: one per thread, but none smaller than `grain`.
pub fn parts(n: usize, grain: usize) -> usize {
    threads().min(n / grain.max(1)).max(1)
}

/// `f` on every range, in parallel when there are several; the results in range order.
pub fn map_ranges<T: Send>(
    ranges: &[Range<usize>],
    f: impl Fn(usize, Range<usize>) -> T + Sync + Send,
) -> Vec<T> {
    #[cfg(feature = "parallel")]
    if ranges.len() > 1 {
        use rayon::prelude::*;
        return ranges
            .par_iter()
            .enumerate()
            .map(|(b, r)| f(b, r.clone()))
            .collect();
    }
    ranges
        .iter()
        .enumerate()
        .map(|(b, r)| f(b, r.clone()))
        .collect()
}

/// Splits `v` (`k` values per item) at the ranges' boundaries into one mutable slice per
/// range (ranges contiguous from 0).
pub fn split_mut<'a, T>(mut v: &'a mut [T], ranges: &[Range<usize>], k: usize) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(ranges.len());
    for r in ranges {
        let (head, tail) = std::mem::take(&mut v).split_at_mut(r.len() * k);
        out.push(head);
        v = tail;
    }
    out
}

/// `f(block, range, slices…)` over the blocks in parallel, with each of `vs` split at the
/// blocks' boundaries (`k` values per item); the results in block order.
pub fn for_blocks<T: Send, const M: usize>(
    ranges: &[Range<usize>],
    k: usize,
    vs: [&mut [f64]; M],
    f: impl Fn(usize, Range<usize>, [&mut [f64]; M]) -> T + Sync + Send,
) -> Vec<T> {
    let mut per: Vec<Vec<&mut [f64]>> = vs.into_iter().map(|v| split_mut(v, ranges, k)).collect();
    let mut blocks: Vec<(usize, Range<usize>, [&mut [f64]; M])> = Vec::with_capacity(ranges.len());
    for (b, r) in ranges.iter().enumerate().rev() {
        let s: [&mut [f64]; M] = std::array::from_fn(|m| per[m].pop().expect("one per block"));
        blocks.push((b, r.clone(), s));
    }
    blocks.reverse();
    #[cfg(feature = "parallel")]
    if blocks.len() > 1 {
        use rayon::prelude::*;
        return blocks.into_par_iter().map(|(b, r, s)| f(b, r, s)).collect();
    }
    blocks.into_iter().map(|(b, r, s)| f(b, r, s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_cover_in_order() {
        for n in [0, 1, 5, 17, 1000] {
            for p in 1..6 {
                let c = chunks(n, p);
                assert_eq!(c[0].start, 0);
                assert_eq!(c.last().unwrap().end, n);
                for w in c.windows(2) {
                    assert_eq!(w[0].end, w[1].start);
                }
                let (lo, hi) = c.iter().fold((usize::MAX, 0), |(a, b), r| {
                    (a.min(r.len()), b.max(r.len()))
                });
                assert!(hi - lo <= 1 || n == 0);
            }
        }
    }

    #[test]
    fn blocks_see_their_slices() {
        let r = chunks(10, 3);
        let mut a = vec![0.0; 20];
        let mut b = vec![0.0; 10];
        let sums = for_blocks(&r, 2, [&mut a], |blk, range, [s]| {
            assert_eq!(s.len(), range.len() * 2);
            s.fill(blk as f64);
            range.len()
        });
        assert_eq!(sums.iter().sum::<usize>(), 10);
        assert_eq!(&a[..2], &[0.0, 0.0]);
        assert_eq!(a[19], 2.0);
        let v = for_blocks(&r, 1, [&mut b], |_, range, [s]| {
            s.iter_mut()
                .zip(range.clone())
                .for_each(|(x, i)| *x = i as f64);
            range.start
        });
        assert_eq!(v, vec![0, 3, 6]);
        assert_eq!(b, (0..10).map(|i| i as f64).collect::<Vec<_>>());
    }
}
