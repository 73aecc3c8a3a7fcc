// The bench's output: a readable table on a stream, the same figures as JSON, and the targets
// of issue 6 checked against them.
#pragma once

#include <nlohmann/json.hpp>
#include <ostream>

#include "bench/results.hpp"

namespace litstream::bench {

void print_table(const BenchResult& r, std::ostream& out);
nlohmann::json to_json(const BenchResult& r);

}  // namespace litstream::bench
