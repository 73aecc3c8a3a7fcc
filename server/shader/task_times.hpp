// How long a process's threads ran on a CPU and how long they waited, runnable, for one: the
// kernel's scheduler statistics (/proc/PID/task/TID/schedstat). A probe child that passes its
// deadline tells by these whether its shader was slow (it ran) or the server was too busy to
// let it run (it waited): the second is no verdict on the student's code.
#pragma once

#include <sys/types.h>

#include <chrono>

namespace litstream::shader {

struct TaskTimes {
  std::chrono::nanoseconds ran{0};     // on a CPU, every thread together
  std::chrono::nanoseconds waited{0};  // runnable, waiting for a CPU
  bool known = false;                  // false: no schedstat here (the kernel lacks it)

  TaskTimes operator-(const TaskTimes& before) const {
    return {ran - before.ran, waited - before.waited, known && before.known};
  }
  // Over `window` it ran less than a quarter of it and waited for a CPU at least a quarter:
  // what it did not finish says little of its own cost. (A probe of a fair shader needs far
  // under a quarter of its deadline; a thread asleep in a hung driver waits for no CPU.)
  bool starved(std::chrono::nanoseconds window) const {
    return known && ran * 4 < window && waited * 4 >= window;
  }
};

// The sums over every thread of `pid` alive now (threads that already ended are not counted).
TaskTimes task_times(pid_t pid);

}  // namespace litstream::shader
