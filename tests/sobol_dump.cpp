// sobol_dump N DIMS: prints the unscrambled Sobol points (direct order) of indices 0..N-1 in
// dimensions 0..DIMS-1 as hexadecimal fixed-point bits, one point per line, for
// tests/check_sobol_scipy.py to compare against SciPy's independent implementation.
#include <cstdio>
#include <cstdlib>

#include "shared/rf_sobol.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: sobol_dump N DIMS\n");
    return 2;
  }
  unsigned n = static_cast<unsigned>(std::atoi(argv[1])), dims = static_cast<unsigned>(std::atoi(argv[2]));
  if (dims > RF_SOBOL_DIMS) dims = RF_SOBOL_DIMS;
  for (unsigned i = 0; i < n; ++i) {
    for (unsigned d = 0; d < dims; ++d) std::printf(d ? " %08x" : "%08x", sobol_bits(i, d));
    std::printf("\n");
  }
  return 0;
}
