// cpus.h: the cores this process may run on.
#pragma once

namespace rf {

// The CPUs in this process's affinity mask (what mpirun's or taskset's binding leaves it), at
// least 1; std::thread::hardware_concurrency counts the machine's, which a bound process
// would oversubscribe.
int usable_cpus();

}  // namespace rf
