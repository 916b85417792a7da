// Counts heap allocations, to prove that a per-step path does not allocate. It replaces the
// global operator new/delete: include it from exactly one translation unit of a test program
// (each test_*.cpp that uses it is its own executable).
//
// Every replaceable form is replaced (plain, array, nothrow, sized, aligned), and all of them
// allocate with malloc/aligned_alloc and free with free. Replacing only some of them mixes the
// library's allocator with ours (e.g. std::stable_sort's nothrow new freed by our delete), which
// AddressSanitizer reports as alloc-dealloc-mismatch.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {
std::size_t g_allocation_count = 0;

// noinline: inlined into callers, GCC 12 at -O1/-Os reports a false -Wmismatched-new-delete.
[[gnu::noinline]] void* counted_allocate(std::size_t size) noexcept {
  ++g_allocation_count;
  return std::malloc(size == 0 ? 1 : size);
}
[[gnu::noinline]] void* counted_allocate(std::size_t size, std::align_val_t align) noexcept {
  ++g_allocation_count;
  const auto alignment = static_cast<std::size_t>(align);
  // aligned_alloc wants a size that is a non-zero multiple of the alignment.
  const std::size_t rounded =
      size == 0 ? alignment : (size + alignment - 1) / alignment * alignment;
  return std::aligned_alloc(alignment, rounded);
}
[[gnu::noinline]] void counted_free(void* p) noexcept { std::free(p); }
}  // namespace

// Throwing forms.
[[gnu::noinline]] void* operator new(std::size_t size) {
  if (void* p = counted_allocate(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size) {
  if (void* p = counted_allocate(size)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t align) {
  if (void* p = counted_allocate(size, align)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t align) {
  if (void* p = counted_allocate(size, align)) return p;
  throw std::bad_alloc();
}

// Nothrow forms.
[[gnu::noinline]] void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted_allocate(size);
}
[[gnu::noinline]] void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_allocate(size);
}
[[gnu::noinline]] void* operator new(std::size_t size, std::align_val_t align,
                                     const std::nothrow_t&) noexcept {
  return counted_allocate(size, align);
}
[[gnu::noinline]] void* operator new[](std::size_t size, std::align_val_t align,
                                       const std::nothrow_t&) noexcept {
  return counted_allocate(size, align);
}

// Deallocation: plain, sized, aligned, sized and aligned, nothrow; single and array.
[[gnu::noinline]] void operator delete(void* p) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  counted_free(p);
}
[[gnu::noinline]] void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
[[gnu::noinline]] void operator delete[](void* p, const std::nothrow_t&) noexcept {
  counted_free(p);
}
[[gnu::noinline]] void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  counted_free(p);
}
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t,
                                         const std::nothrow_t&) noexcept {
  counted_free(p);
}
