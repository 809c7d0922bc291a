//! The sparse factorization of `A(4)` of the triangular model at several lattice spacings
//! (docs/scale.md#storage): the column ordering kept, the entries of the `A^T A` factor that
//! bound `L` and `U`, and the bytes the factors hold (a counting allocator). The growth of
//! the entries is certified by the storage tests; this shows the figures at other sizes.
//!
//! `cargo run --release --example factor_storage [D,D,...]` (default 0.01,0.005,0.0025,0.00125)

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use wing_runtime::gait::sparse_op::SparseSystem;

/// The system allocator, counting the bytes currently allocated.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size(), Ordering::Relaxed);
        System.alloc(layout)
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        System.dealloc(ptr, layout)
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_add(new_size, Ordering::Relaxed);
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// What [`factor_bytes`] measures at one spacing.
struct Storage {
    masses: usize,
    /// Stored entries of the bordered matrix.
    entries: usize,
    /// The column ordering kept and the entries of its `A^T A` factor.
    ordering: String,
    bound: usize,
    /// Bytes held by the symbolic analysis, and by the factorization (the LU factors and the
    /// dense Schur-complement blocks).
    analysis: usize,
    factors: usize,
}

/// [`Storage`] of `A(4)` of the triangular model at spacing `d`.
fn factor_bytes(d: f64) -> Storage {
    let model = common::triangular_at(d).expect("the triangular model");
    let before = LIVE.load(Ordering::Relaxed);
    let system = SparseSystem::new(&model).expect("symbolic analysis");
    let analysis = LIVE.load(Ordering::Relaxed).saturating_sub(before);
    let factors = system.factor(4.0, model.parts.v_y).expect("factors");
    let held = LIVE.load(Ordering::Relaxed).saturating_sub(before);
    drop(factors);
    let (ordering, bound) = system.lu_ordering();
    Storage {
        masses: model.n_masses(),
        entries: system.nnz(),
        ordering: format!("{ordering:?}"),
        bound,
        analysis,
        factors: held - analysis,
    }
}

fn main() {
    // a first factorization allocates what lives for the whole process (thread pools, caches)
    factor_bytes(0.01);
    let spacings = common::spacings(&[0.01, 0.005, 0.0025, 0.00125]);
    println!(
        "| d (m) | masses | entries | ordering | A^T A factor | / (n log2 n) | analysis (bytes) | factors (bytes) | growth exponent of the bytes |"
    );
    println!("|---:|---:|---:|---|---:|---:|---:|---:|---:|");
    let mut last: Option<(usize, usize)> = None;
    for d in spacings {
        // the first factorization at a size can allocate memory it does not free (6,400
        // masses, after the smaller sizes: 134 MB more than the second), so the second counts
        factor_bytes(d);
        let s = factor_bytes(d);
        let n = s.masses as f64;
        let per = s.bound as f64 / (n * n.log2());
        let exponent = last.map_or("-".to_string(), |(n0, f0)| {
            format!("{:.2}", (s.factors as f64 / f0 as f64).ln() / (n / n0 as f64).ln())
        });
        println!(
            "| {d} | {} | {} | {} | {} | {per:.2} | {} | {} | {exponent} |",
            s.masses, s.entries, s.ordering, s.bound, s.analysis, s.factors
        );
        last = Some((s.masses, s.factors));
    }
}
