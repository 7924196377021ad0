#include "cli/common.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/command.hpp"
#include "merge/scenario/scenario_io.hpp"

namespace merge::cli {

std::vector<Command>& registry() {
  static std::vector<Command> r;
  return r;
}

std::vector<Command> list_commands() {
  std::vector<Command> c = registry();
  std::sort(c.begin(), c.end(), [](const Command& a, const Command& b) {
    return std::string(a.name) < std::string(b.name);
  });
  return c;
}

const Command* find_command(const std::string& name) {
  for (const auto& c : registry())
    if (name == c.name) return &c;
  return nullptr;
}

std::optional<std::string> ParsedArgs::get(const std::string& name) const {
  std::optional<std::string> v;
  for (const auto& [n, val] : options)
    if (n == name) v = val;
  return v;
}

std::vector<std::string> ParsedArgs::all(const std::string& name) const {
  std::vector<std::string> v;
  for (const auto& [n, val] : options)
    if (n == name) v.push_back(val);
  return v;
}

ParsedArgs parse_args(const std::vector<std::string>& args, const std::vector<std::string>& valued,
                      const std::vector<std::string>& flags) {
  ParsedArgs p;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      bool has_value = false;
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_value = true;
      }
      const bool is_valued = std::find(valued.begin(), valued.end(), name) != valued.end();
      const bool is_flag = std::find(flags.begin(), flags.end(), name) != flags.end();
      if (!is_valued && !is_flag) throw UsageError("unknown option --" + name);
      if (is_flag) {
        if (has_value) throw UsageError("option --" + name + " takes no value");
        p.options.emplace_back(name, "");
        continue;
      }
      if (!has_value) {
        if (i + 1 >= args.size()) throw UsageError("option --" + name + " needs a value");
        value = args[++i];
      }
      p.options.emplace_back(name, value);
    } else {
      p.positional.push_back(a);
    }
  }
  return p;
}

namespace {
/// The unescaped tokens of a JSON pointer ("/a/b~1c" -> {"a", "b/c"}).
std::vector<std::string> split_pointer(const std::string& ptr) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < ptr.size() && ptr[i] == '/') {
    const std::size_t next = ptr.find('/', i + 1);
    std::string tok = ptr.substr(i + 1, next == std::string::npos ? std::string::npos : next - i - 1);
    for (std::size_t k = 0; (k = tok.find('~', k)) != std::string::npos; ++k)
      if (k + 1 < tok.size()) tok.replace(k, 2, tok[k + 1] == '1' ? "/" : "~");
    out.push_back(tok);
    if (next == std::string::npos) break;
    i = next;
  }
  return out;
}

nlohmann::json parse_value(const std::string& v) {
  try {
    return nlohmann::json::parse(v);
  } catch (const nlohmann::json::parse_error&) {
    return nlohmann::json(v);
  }
}
}  // namespace

std::vector<Override> single_overrides(const ParsedArgs& p, const std::string& command) {
  std::vector<Override> ov;
  for (const auto& s : p.all("set")) {
    auto axis = parse_set(s);
    if (axis.size() != 1)
      throw UsageError(command + ": --set takes one value, got '" + s + "' (use batch for sweeps)");
    ov.push_back(axis.front());
  }
  return ov;
}

std::vector<Override> parse_set(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("--set wants key=value, got '" + kv + "'");
  std::string key = kv.substr(0, eq);
  const std::string val = kv.substr(eq + 1);
  if (key.front() != '/') {
    std::string ptr;
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (part.empty()) throw UsageError("--set: empty path element in '" + key + "'");
      ptr += "/" + part;
    }
    key = ptr;
  }
  nlohmann::json::json_pointer pointer;
  try {
    pointer = nlohmann::json::json_pointer(key);
  } catch (const nlohmann::json::exception& e) {
    throw UsageError("--set: bad key '" + key + "': " + e.what());
  }
  std::vector<std::string> values;
  const bool whole_json = nlohmann::json::accept(val);
  if (whole_json || val.find(',') == std::string::npos) {
    values.push_back(val);
  } else {
    std::stringstream ss(val);
    std::string part;
    while (std::getline(ss, part, ',')) values.push_back(part);
  }
  std::vector<Override> out;
  for (const auto& v : values) out.push_back({pointer, parse_value(v), kv.substr(0, eq) + "=" + v});
  return out;
}

std::vector<std::vector<Override>> sweep(const std::vector<std::string>& sets) {
  std::vector<std::vector<Override>> combos{{}};
  for (const auto& s : sets) {
    const auto axis = parse_set(s);
    std::vector<std::vector<Override>> next;
    for (const auto& c : combos)
      for (const auto& o : axis) {
        auto n = c;
        n.push_back(o);
        next.push_back(std::move(n));
      }
    combos = std::move(next);
  }
  return combos;
}

scenario::Scenario load_with_overrides(const std::filesystem::path& file,
                                       const std::vector<Override>& overrides) {
  if (overrides.empty()) return scenario::load_scenario(file);
  const std::string name = file.string();
  nlohmann::json j = scenario::load_scenario_json(file);
  for (const auto& o : overrides) {
    // nlohmann fills an array with nulls up to a too large index: "vehicles.999999999.v_mps"
    // would allocate gigabytes. An index may name an element or append one, nothing beyond.
    {
      const nlohmann::json* node = &j;
      std::string walked;
      for (const std::string& tok : split_pointer(o.pointer.to_string())) {
        walked += "/" + tok;
        if (node->is_array()) {
          const bool digits = !tok.empty() && tok.size() <= 9 &&
                              tok.find_first_not_of("0123456789") == std::string::npos;
          if (!digits || std::stoul(tok) > node->size())
            throw scenario::ScenarioError(name, walked, "cannot apply --set " + o.text +
                                                            ": no such array element (size " +
                                                            std::to_string(node->size()) + ")");
          if (std::stoul(tok) == node->size()) break;
          node = &(*node)[std::stoul(tok)];
        } else if (node->is_object() && node->contains(tok)) {
          node = &(*node)[tok];
        } else {
          break;
        }
      }
    }
    try {
      j[o.pointer] = o.value;
    } catch (const nlohmann::json::exception& e) {
      throw scenario::ScenarioError(name, o.pointer.to_string(),
                                    "cannot apply --set " + o.text + ": " + e.what());
    }
  }
  return scenario::scenario_from_json(j, name);
}

void write_output(const std::string& out, const std::string& text) {
  if (out.empty() || out == "-") {
    std::cout << text;
    std::cout.flush();
    return;
  }
  scenario::write_file_atomically(out, text);
}

std::vector<study::PlannerConfig> planner_list(const std::string& list) {
  try {
    return study::parse_planner_list(list);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--planners: ") + e.what());
  }
}

double median(std::vector<double> x) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

std::string fixed(double x, int digits) {
  if (std::isnan(x)) return "-";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << x;
  return os.str();
}

}  // namespace merge::cli
