#pragma once
// Which sanitizer this translation unit is built under, for gcc
// (__SANITIZE_ADDRESS__, __SANITIZE_THREAD__) and clang (__has_feature):
// VISATEC_ADDRESS_SANITIZER and VISATEC_THREAD_SANITIZER, defined to 1 or not at all.
#if defined(__SANITIZE_ADDRESS__)
#define VISATEC_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VISATEC_ADDRESS_SANITIZER 1
#endif
#endif

#if defined(__SANITIZE_THREAD__)
#define VISATEC_THREAD_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define VISATEC_THREAD_SANITIZER 1
#endif
#endif
