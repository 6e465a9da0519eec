// Invariant checks for the fuzz harnesses: a violated invariant aborts, which libFuzzer reports
// as a crash (and saves the input) and which fails the corpus replay under CTest.
#pragma once

#include <cstdio>
#include <cstdlib>

#define FUZZ_CHECK(cond)                                                                      \
    do {                                                                                      \
        if (!(cond)) {                                                                        \
            std::fprintf(stderr, "%s:%d: fuzz invariant violated: %s\n", __FILE__, __LINE__, \
                         #cond);                                                              \
            std::abort();                                                                     \
        }                                                                                     \
    } while (0)
