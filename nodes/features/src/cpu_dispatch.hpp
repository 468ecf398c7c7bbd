#pragma once
// Internal to visatec_features: builds a function for x86-64-v4, v3 and the baseline,
// chosen once at load time by an ifunc resolver.
//
// Not under ThreadSanitizer: gcc instruments the generated resolver too, and the
// dynamic loader runs it while relocating the library, before TSan has set up the
// thread: every program linking visatec_features died with SIGSEGV before main (in
// __tsan_func_entry, called from the resolver). A TSan build takes the baseline
// code; what it checks (who touches which memory, from which thread) is the same.
#include "visatec/engine/sanitizers.hpp"

#ifdef VISATEC_THREAD_SANITIZER
#define VISATEC_TARGET_CLONES
#else
#define VISATEC_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
