#include "shader/glslang_output.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <map>
#include <optional>
#include <set>

namespace litstream::shader {

namespace {

// "S:L" at the start of `text`: the source string and line (0 for "?"); moves past it.
bool read_position(std::string_view& text, int& source, int& line) {
  int s = 0;
  auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), s);
  if (ec != std::errc() || p == text.data() + text.size() || *p != ':') return false;
  text.remove_prefix(std::size_t(p - text.data()) + 1);
  source = s;
  if (text.starts_with("? ")) {
    line = 0;
    text.remove_prefix(2);
    return true;
  }
  if (text.starts_with("?")) {
    line = 0;
    text.remove_prefix(1);
    return true;
  }
  int l = 0;
  auto [q, ec2] = std::from_chars(text.data(), text.data() + text.size(), l);
  if (ec2 != std::errc()) return false;
  text.remove_prefix(std::size_t(q - text.data()));
  line = l;
  return true;
}

std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    std::string_view line = text.substr(0, eol);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    out.push_back(line);
    if (eol == std::string_view::npos) break;
    text.remove_prefix(eol + 1);
  }
  return out;
}

// One node of the printed tree.
struct Node {
  int depth = 0;
  int source = 0;
  int line = 0;
  std::string_view text;
  std::vector<std::size_t> children;
};

std::vector<Node> parse_tree(std::string_view tree) {
  std::vector<Node> nodes;
  std::vector<std::size_t> stack;  // the open node at each depth
  for (std::string_view line : lines_of(tree)) {
    Node n;
    if (!read_position(line, n.source, n.line)) continue;  // file names, "Shader version"
    std::size_t spaces = 0;
    while (spaces < line.size() && line[spaces] == ' ') ++spaces;
    n.depth = int(spaces / 2);
    n.text = line.substr(spaces);
    while (!stack.empty() && nodes[stack.back()].depth >= n.depth) stack.pop_back();
    const std::size_t index = nodes.size();
    if (!stack.empty()) nodes[stack.back()].children.push_back(index);
    nodes.push_back(n);
    stack.push_back(index);
  }
  return nodes;
}

// "name(args;" of "Function Definition: name(args; ( global void)" and of "Function Call: ...".
std::optional<std::string> function_key(std::string_view text, std::string_view prefix) {
  if (!text.starts_with(prefix)) return std::nullopt;
  text.remove_prefix(prefix.size());
  return std::string(text.substr(0, text.find(" (")));
}

// A constant's value of a "Constant:" node: its one child, "8 (const int)" or "0.500000".
struct Value {
  double number = 0.0;
  bool integer = false;
};
std::optional<Value> constant(const std::vector<Node>& nodes, std::size_t index) {
  const Node& n = nodes[index];
  if (n.text != "Constant:" || n.children.size() != 1) return std::nullopt;
  const std::string text(nodes[n.children[0]].text);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v)) return std::nullopt;
  return Value{v, text.find("(const int)") != std::string::npos};
}

// The symbol of "'i' ( temp mediump int)".
std::optional<std::string_view> symbol(std::string_view text) {
  if (!text.starts_with("'")) return std::nullopt;
  const auto end = text.find('\'', 1);
  if (end == std::string_view::npos) return std::nullopt;
  return text.substr(1, end - 1);
}

// A for loop's start, comparison, end and step, as the tree shows them.
struct LoopForm {
  std::string_view index;
  Value start, end;
  std::string_view compare;
  double step = 0.0;
};

// The child of `loop` after its label child `label` ("Loop Condition" ...), or nullopt.
std::optional<std::size_t> labelled(const std::vector<Node>& nodes, std::size_t loop,
                                    std::string_view label) {
  const auto& c = nodes[loop].children;
  for (std::size_t k = 0; k + 1 < c.size(); ++k)
    if (nodes[c[k]].text == label) return c[k + 1];
  return std::nullopt;
}

std::optional<LoopForm> loop_form(const std::vector<Node>& nodes, std::size_t loop,
                                  std::optional<std::size_t> init) {
  LoopForm f;
  // The start: the sequence before the loop, "move second child to first child" of the index.
  if (!init) return std::nullopt;
  std::optional<std::size_t> move;
  for (std::size_t c : nodes[*init].children)
    if (nodes[c].text.starts_with("move second child to first child")) move = c;
  if (!move || nodes[*move].children.size() != 2) return std::nullopt;
  const auto index = symbol(nodes[nodes[*move].children[0]].text);
  const auto start = constant(nodes, nodes[*move].children[1]);
  if (!index || !start) return std::nullopt;
  f.index = *index;
  f.start = *start;
  // The end: "Compare ..." of the index and a constant.
  const auto cond = labelled(nodes, loop, "Loop Condition");
  if (!cond || !nodes[*cond].text.starts_with("Compare ") || nodes[*cond].children.size() != 2)
    return std::nullopt;
  const auto& cc = nodes[*cond].children;
  const auto end = constant(nodes, cc[1]);
  if (symbol(nodes[cc[0]].text) != f.index || !end) return std::nullopt;
  f.end = *end;
  f.compare = nodes[*cond].text.substr(0, nodes[*cond].text.find(" ("));
  // The step: i++, i--, i += c, i -= c.
  const auto term = labelled(nodes, loop, "Loop Terminal Expression");
  if (!term || nodes[*term].children.empty() ||
      symbol(nodes[nodes[*term].children[0]].text) != f.index)
    return std::nullopt;
  const std::string_view t = nodes[*term].text;
  if (t.starts_with("Post-Increment")) {
    f.step = 1.0;
  } else if (t.starts_with("Post-Decrement")) {
    f.step = -1.0;
  } else if (nodes[*term].children.size() == 2 &&
             (t.starts_with("add second child into first child") ||
              t.starts_with("subtract second child into first child"))) {
    const auto step = constant(nodes, nodes[*term].children[1]);
    if (!step) return std::nullopt;
    f.step = t.starts_with("add") ? step->number : -step->number;
  } else {
    return std::nullopt;
  }
  return f;
}

bool holds(std::string_view compare, double i, double end) {
  if (compare == "Compare Less Than") return i < end;
  if (compare == "Compare Less Than or Equal") return i <= end;
  if (compare == "Compare Greater Than") return i > end;
  if (compare == "Compare Greater Than or Equal") return i >= end;
  if (compare == "Compare Equal") return i == end;
  if (compare == "Compare Not Equal") return i != end;
  return true;  // unknown: counts as never ending
}

// How many times the loop runs, counted up to limit + 1 (in the index's own type).
long trip_count(const LoopForm& f, long limit) {
  long count = 0;
  if (f.start.integer) {
    std::int64_t i = std::int64_t(f.start.number);
    const auto step = std::int64_t(f.step);
    while (count <= limit && holds(f.compare, double(i), f.end.number)) {
      i += step;
      ++count;
    }
  } else {
    float i = float(f.start.number);
    const auto step = float(f.step);
    while (count <= limit && holds(f.compare, i, float(f.end.number))) {
      i += step;
      ++count;
    }
  }
  return count;
}

}  // namespace

std::vector<CompilerMessage> glslang_errors(std::string_view output) {
  std::vector<CompilerMessage> out;
  for (std::string_view line : lines_of(output)) {
    if (!line.starts_with("ERROR: ")) continue;
    line.remove_prefix(7);
    CompilerMessage m;
    std::string_view rest = line;
    if (read_position(rest, m.source, m.line) && rest.starts_with(":")) {
      rest.remove_prefix(1);
      while (rest.starts_with(" ")) rest.remove_prefix(1);
    } else {
      m = {};
      rest = line;
    }
    while (!rest.empty() && rest.back() == ' ') rest.remove_suffix(1);
    if (rest == "'' : compilation terminated" || rest.find("compilation errors.") != rest.npos ||
        rest.find("compilation error.") != rest.npos)
      continue;
    m.text = std::string(rest);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<CompilerMessage> driver_errors(std::string_view log) {
  std::vector<CompilerMessage> out = glslang_errors(log);
  for (std::string_view line : lines_of(log)) {
    CompilerMessage m;
    std::string_view rest = line;
    if (!read_position(rest, m.source, m.line) || !rest.starts_with("(")) continue;
    rest.remove_prefix(1);
    auto [p, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), m.column);
    if (ec != std::errc() || !std::string_view(p, rest.data() + rest.size()).starts_with("): "))
      continue;
    rest = std::string_view(p + 3, std::size_t(rest.data() + rest.size() - p - 3));
    if (!rest.starts_with("error: ")) continue;  // warnings are not refusals
    rest.remove_prefix(7);
    m.text = std::string(rest);
    out.push_back(std::move(m));
  }
  if (out.empty()) {
    std::string_view whole = log;
    while (!whole.empty() && (whole.back() == '\n' || whole.back() == ' ')) whole.remove_suffix(1);
    out.push_back({-1, 0, std::string(whole.substr(0, 500))});
  }
  return out;
}

std::vector<CompilerMessage> array_problems(std::string_view tree, long per_array, long total) {
  std::vector<CompilerMessage> problems;
  std::map<std::string, long> sizes;  // array name → elements
  std::vector<std::pair<std::string, const Node*>> first_seen;
  const std::vector<Node> nodes = parse_tree(tree);
  for (const Node& n : nodes) {
    constexpr std::string_view kArray = "-element array of";
    const auto at = n.text.find(kArray);
    if (at == std::string_view::npos) continue;
    auto start = at;
    while (start > 0 && std::isdigit(static_cast<unsigned char>(n.text[start - 1]))) --start;
    long elements = 0;
    const auto [p, ec] = std::from_chars(n.text.data() + start, n.text.data() + at, elements);
    if (ec == std::errc::result_out_of_range) elements = per_array + 1;
    else if (ec != std::errc() || p != n.text.data() + at) continue;
    const std::string name(symbol(n.text).value_or(std::string_view("(an unnamed array)")));
    auto [it, inserted] = sizes.emplace(name, elements);
    if (!inserted) {
      it->second = std::max(it->second, elements);
      continue;
    }
    first_seen.emplace_back(name, &n);
    if (elements > per_array)
      problems.push_back({n.source, n.line,
                          "'" + name + "' : an array of " + std::to_string(elements) +
                              " elements; at most " + std::to_string(per_array)});
  }
  long sum = 0;
  for (const auto& [name, node] : first_seen) {
    sum += std::min(sizes[name], per_array + 1);
    if (sum > total && problems.empty()) {
      problems.push_back({node->source, node->line,
                          "'" + name + "' : the arrays have more than " + std::to_string(total) +
                              " elements in all; at most " + std::to_string(total)});
      break;
    }
  }
  return problems;
}

std::vector<CompilerMessage> loop_problems(std::string_view tree, long limit) {
  const std::vector<Node> nodes = parse_tree(tree);
  std::map<std::string, std::size_t> functions;  // key → its definition node
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (auto key = function_key(nodes[i].text, "Function Definition: ")) functions[*key] = i;

  std::vector<CompilerMessage> problems;
  std::set<std::size_t> reported;
  std::map<std::string, long> weights;  // of a function: how many times its deepest nest runs
  std::set<std::string> active;         // functions being weighed (recursion is not allowed)
  const auto report = [&](std::size_t loop, std::string text) {
    if (reported.insert(loop).second)
      problems.push_back({nodes[loop].source, nodes[loop].line, std::move(text)});
  };
  // How many times the deepest nest below `index` runs; capped at limit + 1.
  std::function<long(std::size_t, std::optional<std::size_t>)> weight =
      [&](std::size_t index, std::optional<std::size_t> before) -> long {
    const Node& n = nodes[index];
    if (auto key = function_key(n.text, "Function Call: ")) {
      const auto def = functions.find(*key);
      if (def == functions.end() || active.contains(*key)) return 1;  // a built-in function
      if (auto w = weights.find(*key); w != weights.end()) return w->second;
      active.insert(*key);
      const long w = weight(def->second, std::nullopt);
      active.erase(*key);
      return weights[*key] = w;
    }
    long inner = 1;
    std::optional<std::size_t> previous;
    for (std::size_t c : n.children) {
      inner = std::max(inner, weight(c, previous));
      previous = c;
    }
    if (!n.text.starts_with("Loop with condition")) return inner;
    const auto form = loop_form(nodes, index, before);
    if (!form) {
      report(index,
             "the checker cannot tell how many times this loop runs: write it as "
             "for (int i = START; i < END; i++) with constant START and END");
      return 1;  // told once, here
    }
    const long trips = trip_count(*form, limit);
    if (trips > limit) {
      report(index, "this for loop runs more than " + std::to_string(limit) + " times (at most " +
                        std::to_string(limit) + ")");
      return 1;  // told once, here
    }
    const long total = std::max(1L, trips) * inner;
    if (total > limit) {
      report(index, "the loops nested here (with those of the functions they call) run " +
                        std::to_string(total) +
                        " times in all; the product of their counts may "
                        "be at most " +
                        std::to_string(limit));
      return 1;
    }
    return total;
  };
  for (const auto& [key, def] : functions) {
    if (weights.contains(key)) continue;
    active.insert(key);
    weights[key] = weight(def, std::nullopt);
    active.erase(key);
  }
  // And whatever is outside a function definition (not GLSL, but then nothing is missed).
  std::vector<bool> child(nodes.size(), false);
  for (const Node& n : nodes)
    for (std::size_t c : n.children) child[c] = true;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (!child[i] && !function_key(nodes[i].text, "Function Definition: ")) weight(i, std::nullopt);
  return problems;
}

}  // namespace litstream::shader
