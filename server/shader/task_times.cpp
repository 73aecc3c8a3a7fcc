#include "shader/task_times.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace litstream::shader {

TaskTimes task_times(pid_t pid) {
  TaskTimes t;
  std::error_code ec;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  for (const auto& task : std::filesystem::directory_iterator(tasks, ec)) {
    std::ifstream in(task.path() / "schedstat");
    long long ran_ns = 0, waited_ns = 0;
    if (!(in >> ran_ns >> waited_ns)) continue;  // the thread ended meanwhile
    t.ran += std::chrono::nanoseconds(ran_ns);
    t.waited += std::chrono::nanoseconds(waited_ns);
    t.known = true;
  }
  return t;
}

}  // namespace litstream::shader
