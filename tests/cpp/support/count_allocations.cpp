#include "count_allocations.h"

#include <cerrno>
#include <cstddef>

#include "address_sanitizer.h"

namespace {
// Per thread: the allocations of the thread that runs f(), not those of
// worker threads it starts (a background GP rebuild allocates its model off
// the control thread, which is the point). Static TLS of the executable, so
// reading it never allocates.
thread_local bool t_counting = false;
thread_local long t_allocations = 0;
thread_local long t_frees = 0;
inline void count() {
  if (t_counting) ++t_allocations;
}
inline void count_free(const volatile void* p) {
  if (t_counting && p != nullptr) ++t_frees;
}
}  // namespace

#if MYOCTL_TEST_UNDER_ASAN
// Under AddressSanitizer (make test-sanitize, make test-sanitize-cpp) the sanitizer owns malloc:
// replacing it here would hand glibc blocks to ASan's free. ASan calls this
// weak hook on every allocation it serves (malloc, new, realloc, aligned).
extern "C" void __sanitizer_malloc_hook(const volatile void*, std::size_t) { count(); }
extern "C" void __sanitizer_free_hook(const volatile void* p) { count_free(p); }
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

extern "C" {
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
void free(void* p) {
  count_free(p);
  __libc_free(p);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
#endif

namespace myoctl::test {

long count_allocations(const std::function<void()>& f) { return count_heap_calls(f).allocations; }

HeapCalls count_heap_calls(const std::function<void()>& f) {
  t_allocations = t_frees = 0;
  t_counting = true;
  f();
  t_counting = false;
  return {t_allocations, t_frees};
}

}  // namespace myoctl::test
