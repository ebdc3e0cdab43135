#pragma once
// Transparent huge pages for glint's heap, and what a render reports of its memory (docs/dev/architecture.md,
// "Memory"). On the machines glint targets a fresh 4 KiB page costs a fault of several microseconds (far more in a VM),
// so touching a new 30 MB framebuffer, a decoded texture or a 24 MB glTF buffer cost ~2.5 ms per MB; in 2 MiB pages it
// costs a few percent of that. glibc (2.35 and later) advises huge pages for what malloc maps when its tunable
// glibc.malloc.hugetlb=1 is set, and tunables are read only at exec, so glint execs itself once with the tunable added.
namespace glint::cli {

// Re-executes this process (/proc/self/exe, same arguments) with GLIBC_TUNABLES extended by
// glibc.malloc.hugetlb=1, unless: the tunable is already there (set by the user or by the first exec),
// GLINT_HUGE_PAGES=0, or the kernel's transparent huge pages are off ("never"). Returns only where it does not
// re-execute (exec failed too: glint then runs as it is).
void reexec_with_huge_pages(char** argv);

// Whether this process's malloc was started with glibc.malloc.hugetlb set.
bool malloc_huge_pages();

// What `glint render --json` reports under "memory": peak_rss_kb (VmHWM), anon_huge_pages_kb (what is mapped in
// huge pages now, from /proc/self/smaps_rollup) and malloc_huge_pages; -1 where /proc does not say.
struct MemoryReport {
  long peak_rss_kb = -1;
  long anon_huge_pages_kb = -1;
  bool malloc_huge_pages = false;
};
MemoryReport memory_report();

}  // namespace glint::cli
