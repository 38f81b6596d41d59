#include "base/cores.h"

#include <algorithm>
#include <thread>

namespace kenning {

int Cores() {
  static const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return cores;
}

}  // namespace kenning
