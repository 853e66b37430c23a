// check.cpp: what a failed RF_CHECK (shared/rf_platform.h) does in a build with checks on.
#include <cstdio>
#include <cstdlib>

#include "shared/rf_platform.h"

#if defined(RF_CHECKS) && RF_CHECKS
void rf_check_failed(const char* file, int line, const char* cond) {
  std::fprintf(stderr, "rayfilm: check failed: %s:%d: %s\n", file, line, cond);
  std::abort();
}
#endif
