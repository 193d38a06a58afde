#pragma once
// Happens-before annotations for ThreadSanitizer (private to the framework).
//
// Debian's oneTBB is not instrumented, so TSan cannot see that tbb::parallel_for's
// fork orders the spawning thread's writes before the tasks and its join orders the
// tasks' writes before what follows. The DMPC loop states both edges here; with them
// a race between two agents' decisions is still reported, and nothing else about
// TBB's internals needs a suppression beyond tests/sanitizers/tsan.supp. Without TSan
// these compile to nothing.
#if defined(__SANITIZE_THREAD__)
#define SKEIN_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SKEIN_THREAD_SANITIZER 1
#endif
#endif

#ifdef SKEIN_THREAD_SANITIZER
#include <sanitizer/tsan_interface.h>
#endif

namespace skein::detail {

// Everything this thread wrote before is visible to a later tsan_acquire(`edge`).
inline void tsan_release([[maybe_unused]] void* edge) {
#ifdef SKEIN_THREAD_SANITIZER
  __tsan_release(edge);
#endif
}
inline void tsan_acquire([[maybe_unused]] void* edge) {
#ifdef SKEIN_THREAD_SANITIZER
  __tsan_acquire(edge);
#endif
}

}  // namespace skein::detail
