#ifndef KENNING_BASE_CORES_H_
#define KENNING_BASE_CORES_H_

namespace kenning {

//! The cores this process may run on (at least 1), read once: glibc's
//! std::thread::hardware_concurrency opens /sys/devices/system/cpu/online on
//! every call, too slow for a per-request path.
int Cores();

}  // namespace kenning

#endif  // KENNING_BASE_CORES_H_
