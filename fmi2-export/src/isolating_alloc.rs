//! The FMU library's heap: every allocation rounded up to whole 128-byte
//! blocks and aligned to 128 bytes.
//!
//! Why: a master that runs several instances on several threads (a parallel
//! tuner, libcosim's worker threads) writes each instance's small buffers
//! (its values, the model's state vectors) on every step. From the plain heap,
//! two such buffers of two instances can sit in one cache line, so two cores
//! writing "their own" data fight over the line: measured here as a 30 x 100
//! IGWO tuning through the FMUs on 2 threads taking 10.5 s with every
//! instance made on one thread's heap, against 7.8 s when they happened to
//! come from two. With no two allocations sharing a 128-byte block (a cache
//! line and the neighbour the adjacent-line prefetcher pulls with it), no
//! instance can slow down another, however the master allocates them.
//!
//! The price is memory: at most 127 bytes per allocation, for a few hundred
//! allocations per instance. The allocator has no state of its own.

use std::alloc::{GlobalAlloc, Layout, System};

/// Block size and alignment of every allocation [bytes].
pub const ISOLATION_BYTES: usize = 128;

/// [`System`], with every layout widened to whole [`ISOLATION_BYTES`] blocks.
/// `export_fmu!` installs it as the FMU library's global allocator.
pub struct IsolatingAllocator;

/// The layout actually asked of the system for `size` bytes at `align`;
/// None if the rounded size does not fit a layout (the allocation fails).
fn widened(size: usize, align: usize) -> Option<Layout> {
    let align = align.max(ISOLATION_BYTES);
    let size = size
        .checked_next_multiple_of(ISOLATION_BYTES)?
        .max(ISOLATION_BYTES);
    Layout::from_size_align(size, align).ok()
}

// SAFETY: every method hands System a layout derived the same way from the
// caller's layout, so a block is always freed or resized with the layout it
// was allocated with; each block is at least as large and as aligned as asked.
unsafe impl GlobalAlloc for IsolatingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        match widened(layout.size(), layout.align()) {
            // SAFETY: a non-zero size (at least one block).
            Some(l) => unsafe { System.alloc(l) },
            None => std::ptr::null_mut(),
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        match widened(layout.size(), layout.align()) {
            // SAFETY: a non-zero size (at least one block).
            Some(l) => unsafe { System.alloc_zeroed(l) },
            None => std::ptr::null_mut(),
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // The layout was widened without failure when this block was made.
        if let Some(l) = widened(layout.size(), layout.align()) {
            // SAFETY: `ptr` came from System with exactly `l` (see alloc).
            unsafe { System.dealloc(ptr, l) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let (Some(old), Some(new)) = (
            widened(layout.size(), layout.align()),
            widened(new_size, layout.align()),
        ) else {
            return std::ptr::null_mut();
        };
        // SAFETY: `ptr` came from System with `old`; `new.size()` is non-zero
        // and fits a layout of this alignment (checked by `widened`).
        unsafe { System.realloc(ptr, old, new.size()) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_block_is_whole_aligned_and_alone() {
        let a = IsolatingAllocator;
        let mut blocks = Vec::new();
        for size in [1usize, 8, 48, 127, 128, 129, 1000] {
            let layout = Layout::from_size_align(size, 8).unwrap();
            // SAFETY: a non-zero size; freed below with the same layout.
            let p = unsafe { a.alloc(layout) };
            assert!(!p.is_null());
            assert_eq!(p as usize % ISOLATION_BYTES, 0, "size {size}");
            blocks.push((
                p as usize,
                size.next_multiple_of(ISOLATION_BYTES),
                layout,
                p,
            ));
        }
        // No two blocks share a 128-byte block.
        let mut spans: Vec<(usize, usize)> = blocks.iter().map(|b| (b.0, b.0 + b.1)).collect();
        spans.sort();
        for w in spans.windows(2) {
            assert!(w[0].1 <= w[1].0, "{w:?} overlap");
        }
        for (_, _, layout, p) in blocks {
            // SAFETY: allocated above with this layout.
            unsafe { a.dealloc(p, layout) };
        }
    }

    #[test]
    fn realloc_keeps_the_contents_and_the_alignment() {
        let a = IsolatingAllocator;
        let layout = Layout::from_size_align(40, 8).unwrap();
        // SAFETY: a non-zero size; every pointer below is used with the
        // layout it was last allocated or resized with.
        unsafe {
            let p = a.alloc(layout);
            for i in 0..40 {
                *p.add(i) = i as u8;
            }
            let q = a.realloc(p, layout, 300);
            assert_eq!(q as usize % ISOLATION_BYTES, 0);
            assert!((0..40).all(|i| *q.add(i) == i as u8));
            let grown = Layout::from_size_align(300, 8).unwrap();
            let r = a.realloc(q, grown, 10);
            assert!((0..10).all(|i| *r.add(i) == i as u8));
            a.dealloc(r, Layout::from_size_align(10, 8).unwrap());
        }
        assert!(widened(usize::MAX - 3, 8).is_none());
    }
}
