//! Memory for the large arrays of the acceleration structure (inner nodes, leaf blocks),
//! asked to be backed by 2 MiB pages where the operating system offers them.
//!
//! Incoherent rays visit nodes and leaves all over the tree, so on a large mesh nearly every
//! visit misses not only the caches but the TLB as well (with 4 KiB pages, the 224 MB tree of
//! the 4-million-triangle `sphere_4m` spans 55,000 pages; the TLB holds a couple of
//! thousand). Linux backs a region with transparent huge pages where it is advised to
//! (`madvise(MADV_HUGEPAGE)`, the default policy `madvise` of
//! /sys/kernel/mm/transparent_hugepage/enabled), before its pages are first touched.
//! Embree asks for huge pages the same way. Measured on `sphere_4m`, one thread: incoherent
//! closest hits 0.62 -> 0.70 Mrays/s, any hits 0.77 -> 0.83; the 10 MB dragon is unchanged.
//!
//! Elsewhere (and where the kernel says no) this is an ordinary `Vec`.

/// Arrays smaller than this are left alone (they do not span a huge page).
const HUGE_PAGE: usize = 2 << 20;

/// An empty `Vec` with room for `capacity` elements, whose memory the OS is asked to back
/// with huge pages. Fill it without growing past `capacity` (growing moves it to memory
/// that was not advised).
pub fn vec_with_huge_pages<T>(capacity: usize) -> Vec<T> {
    let v: Vec<T> = Vec::with_capacity(capacity);
    let bytes = v.capacity() * std::mem::size_of::<T>();
    // a refusal (an older kernel, THP not built in) is harmless: ordinary pages then
    let _accepted = advise_huge_pages(v.as_ptr() as usize, bytes);
    v
}

/// Advises the whole 4 KiB pages inside `[address, address + bytes)`, memory just allocated
/// and not yet touched, to be backed by huge pages; whether the kernel took the advice
/// (false for ranges smaller than a huge page, and off Linux).
fn advise_huge_pages(address: usize, bytes: usize) -> bool {
    #[cfg(target_os = "linux")]
    if bytes >= HUGE_PAGE {
        let start = address.next_multiple_of(4096);
        let end = (address + bytes) & !4095;
        // SAFETY: `madvise` reads and writes no memory of ours: MADV_HUGEPAGE changes how
        // pages are backed, never their contents, and a range that is not mapped only gets
        // an error back. The range is whole pages (start rounded up, end down) inside
        // `[address, address + bytes)`, which `vec_with_huge_pages` takes from the `Vec`'s
        // own fresh allocation (`as_ptr()`, `capacity * size_of::<T>()` bytes).
        return end > start
            && unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE)
            } == 0;
    }
    let _ = (address, bytes, HUGE_PAGE);
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The advice is given on whole pages inside the allocation, so a kernel with
    /// transparent huge pages takes it (madvise answers EINVAL for a start that is not on a
    /// page); and the memory behaves as any `Vec`'s.
    #[test]
    fn huge_page_advice_is_taken() {
        let mut v: Vec<u64> = vec_with_huge_pages(1 << 20);
        assert!(v.capacity() >= 1 << 20);
        v.extend(0..1u64 << 20);
        assert_eq!(v.iter().sum::<u64>(), (1u64 << 20) * ((1 << 20) - 1) / 2);
        let small: Vec<u8> = vec_with_huge_pages(10);
        assert!(small.is_empty() && small.capacity() >= 10);
        // an unaligned start, as malloc hands out, and a range too small to advise
        let w: Vec<u8> = Vec::with_capacity(4 << 20);
        let base = w.as_ptr() as usize;
        let thp = std::path::Path::new("/sys/kernel/mm/transparent_hugepage/enabled").exists();
        if cfg!(target_os = "linux") && thp {
            assert!(advise_huge_pages(base + 16, (4 << 20) - 16));
        }
        assert!(!advise_huge_pages(base, 4096));
    }
}
