// Small statistics and clock helpers for the bench: percentiles, process CPU time.
#pragma once

#include <vector>

namespace litstream::bench {

// The p-th percentile (0..100) by nearest rank; 0 for an empty set.
double percentile(std::vector<double> values, double p);
double mean(const std::vector<double>& values);
// CPU time of this process (every thread, llvmpipe's included), milliseconds.
double process_cpu_ms();
// The 1-minute load average from /proc/loadavg (-1 when unreadable).
double load_average_1m();

}  // namespace litstream::bench
