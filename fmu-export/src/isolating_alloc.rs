//! The FMU library's heap: every allocation rounded up to whole 128-byte
//! blocks and aligned to 128 bytes.
//!
//! Why: a master that runs several instances on several threads (a parallel
//! tuner, libcosim's worker threads) writes each instance's small buffers
//! (its values, the model's state vectors) on every step. From the plain heap,
//! two such buffers of two instances can sit in one cache line, so two cores
//! writing "their own" data fight over the line: measured here as a 30 x 100
//! IGWO tuning through the FMUs on 2 threads taking 10.6 s with every
//! instance's memory from one heap (`MALLOC_ARENA_MAX=1`), 8.0 s with this
//! allocator. With no two allocations sharing a 128-byte block (a cache
//! line and the neighbour the adjacent-line prefetcher pulls with it), no
//! instance can slow down another, however the master allocates them.
//!
//! The price is memory: up to 263 bytes per allocation (the rounding, one
//! alignment and a word), for a few hundred allocations per instance. The
//! allocator has no state of its own.

use std::alloc::{GlobalAlloc, Layout, System};

/// Block size and alignment of every allocation, in bytes.
pub const ISOLATION_BYTES: usize = 128;

/// [`System`], with every block widened to whole [`ISOLATION_BYTES`] blocks
/// on an [`ISOLATION_BYTES`] boundary. `isolating_allocator!()` (opt-in)
/// installs it as the FMU library's global allocator.
///
/// Each block is carved out of a plain `malloc` chunk that is one alignment
/// and one word larger: the word before the block records where the chunk
/// starts. That keeps small allocations on malloc's fast path (an aligned
/// `posix_memalign` costs several times more, which a model that allocates
/// per step would feel), and the block's lines lie wholly inside the chunk.
///
/// ```
/// use fmu_export::{IsolatingAllocator, ISOLATION_BYTES};
/// use std::alloc::{GlobalAlloc, Layout};
///
/// let layout = Layout::from_size_align(24, 8).unwrap();
/// // SAFETY: the layout's size is not zero; the block is freed with the same layout.
/// unsafe {
///     let block = IsolatingAllocator.alloc(layout);
///     assert!(!block.is_null());
///     assert_eq!(block as usize % ISOLATION_BYTES, 0);
///     IsolatingAllocator.dealloc(block, layout);
/// }
/// ```
pub struct IsolatingAllocator;

/// Room for the chunk's offset, in front of the block.
const HEADER: usize = std::mem::size_of::<usize>();

/// The plain layout of the chunk that holds a block for `size` bytes at
/// `align`, and the block's alignment; None if it does not fit a layout
/// (the allocation fails).
fn chunk(size: usize, align: usize) -> Option<(Layout, usize)> {
    let align = align.max(ISOLATION_BYTES);
    let block = size
        .checked_next_multiple_of(ISOLATION_BYTES)?
        .max(ISOLATION_BYTES);
    let total = block.checked_add(align)?.checked_add(HEADER)?;
    Some((Layout::from_size_align(total, HEADER).ok()?, align))
}

/// The block inside the chunk at `raw`: the first `align` boundary with room
/// for the header in front; the chunk's offset goes into the header.
///
/// # Safety
/// `raw` is a live chunk made with the layout `chunk` gave for this `align`.
unsafe fn carve(raw: *mut u8, align: usize) -> *mut u8 {
    if raw.is_null() {
        return raw;
    }
    let offset = (raw as usize + HEADER).next_multiple_of(align) - raw as usize;
    // SAFETY: HEADER <= offset < HEADER + align, and the chunk holds
    // HEADER + align bytes before the block's own; the header word is
    // aligned (the block is, and HEADER is a word).
    unsafe {
        let block = raw.add(offset);
        block.sub(HEADER).cast::<usize>().write(offset);
        block
    }
}

/// The chunk that holds `block`.
///
/// # Safety
/// `block` came from [`carve`] and is still allocated.
unsafe fn chunk_of(block: *mut u8) -> *mut u8 {
    // SAFETY: carve wrote the offset in the word before the block.
    unsafe { block.sub(block.sub(HEADER).cast::<usize>().read()) }
}

// SAFETY: every block lies inside a System chunk made with the layout that
// `chunk` derives from the caller's layout, and is freed with that same
// layout; each block is at least as large and as aligned as asked.
unsafe impl GlobalAlloc for IsolatingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        match chunk(layout.size(), layout.align()) {
            // SAFETY: a non-zero size; carve gets the chunk just made.
            Some((l, align)) => unsafe { carve(System.alloc(l), align) },
            None => std::ptr::null_mut(),
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        match chunk(layout.size(), layout.align()) {
            // SAFETY: as in alloc.
            Some((l, align)) => unsafe { carve(System.alloc_zeroed(l), align) },
            None => std::ptr::null_mut(),
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // The layout gave a chunk without failure when this block was made.
        if let Some((l, _)) = chunk(layout.size(), layout.align()) {
            // SAFETY: `ptr` is a block of this allocator (the caller's
            // promise), so its chunk was made by System with `l`.
            unsafe { System.dealloc(chunk_of(ptr), l) }
        }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // A new block, the contents copied, the old one freed: the offset of
        // a block in its chunk is not kept by System's realloc.
        let Ok(new_layout) = Layout::from_size_align(new_size, layout.align()) else {
            return std::ptr::null_mut();
        };
        // SAFETY: new_size is non-zero (the caller's promise); both blocks
        // are live while the bytes both hold are copied; `ptr` is ours.
        unsafe {
            let new = self.alloc(new_layout);
            if !new.is_null() {
                std::ptr::copy_nonoverlapping(ptr, new, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
            new
        }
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
        assert!(chunk(usize::MAX - 3, 8).is_none());
    }

    #[test]
    fn zeroed_and_over_aligned_blocks() {
        let a = IsolatingAllocator;
        for align in [8usize, 128, 4096] {
            let layout = Layout::from_size_align(200, align).unwrap();
            // SAFETY: a non-zero size; freed with the same layout.
            unsafe {
                let p = a.alloc_zeroed(layout);
                assert_eq!(p as usize % align.max(ISOLATION_BYTES), 0, "align {align}");
                assert!((0..200).all(|i| *p.add(i) == 0));
                a.dealloc(p, layout);
            }
        }
    }
}
