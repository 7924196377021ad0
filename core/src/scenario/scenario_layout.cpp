// Writing a scenario in the layout of the file it was read from (scenario_layout.hpp).
#include "merge/scenario/scenario_layout.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "merge/scenario/scenario_io.hpp"

namespace merge::scenario {

namespace {

using ordered = nlohmann::ordered_json;
using full = nlohmann::json;

ordered to_ordered(const full& j) { return ordered::parse(j.dump()); }

// A scalar written as the original wrote it: a whole number stays an integer.
ordered scalar_like(const ordered& o, const ordered& f) {
  if (o.is_number_integer() && f.is_number_float()) {
    const double x = f.get<double>();
    if (std::floor(x) == x && std::abs(x) < 9e15) return static_cast<std::int64_t>(x);
  }
  return f;
}

ordered merge(const ordered& o, const ordered& b, const ordered& f);

// The fields of f that the original object left out: only those that differ from the loaded b.
void add_new_keys(ordered& out, const ordered& o, const ordered& b, const ordered& f) {
  for (auto it = f.begin(); it != f.end(); ++it) {
    const std::string& k = it.key();
    if (o.contains(k) || out.contains(k)) continue;
    const bool known = b.is_object() && b.contains(k);
    if (known && b[k] == *it) continue;
    if (known && it->is_object() && b[k].is_object()) {
      const ordered sub = merge(ordered::object(), b[k], *it);
      if (!sub.empty()) out[k] = sub;
    } else {
      out[k] = *it;
    }
  }
}

// `horizon_s` of a lattice object: the steps of f times its dt_s, copied when unchanged.
void horizon_seconds(ordered& out, const ordered& o, const ordered& b, const ordered& f) {
  if (b.contains("horizon_steps") && b["horizon_steps"] == f["horizon_steps"] &&
      b["dt_s"] == f["dt_s"]) {
    out["horizon_s"] = o["horizon_s"];
    return;
  }
  out["horizon_s"] = f["horizon_steps"].get<double>() * f["dt_s"].get<double>();
}

ordered merge_object(const ordered& o, const ordered& b, const ordered& f) {
  ordered out = ordered::object();
  for (auto it = o.begin(); it != o.end(); ++it) {
    const std::string& k = it.key();
    if (k == "horizon_s" && f.contains("horizon_steps")) {
      horizon_seconds(out, o, b, f);
      out["horizon_steps"] = nullptr;  // marks it written (removed below)
    } else if (f.contains(k)) {
      out[k] = merge(*it, b.is_object() && b.contains(k) ? b[k] : ordered(), f[k]);
    }
  }
  add_new_keys(out, o, b, f);
  if (out.contains("horizon_steps") && out["horizon_steps"].is_null()) out.erase("horizon_steps");
  return out;
}

ordered merge_array(const ordered& o, const ordered& b, const ordered& f) {
  ordered out = ordered::array();
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (i < o.size())
      out.push_back(merge(o[i], b.is_array() && i < b.size() ? b[i] : ordered(), f[i]));
    else
      out.push_back(f[i]);
  }
  return out;
}

// o: the original's subtree; b: the same as loaded (full form); f: the scenario's (full form).
ordered merge(const ordered& o, const ordered& b, const ordered& f) {
  if (!b.is_null() && b == f && !o.is_null()) return o;  // unchanged: verbatim
  if (o.is_object() && f.is_object()) return merge_object(o, b, f);
  if (o.is_array() && f.is_array()) return merge_array(o, b, f);
  return scalar_like(o, f);
}

}  // namespace

std::string scenario_text_like(const Scenario& s, const std::string& original) {
  const full fresh_full = scenario_to_json(s);
  const std::string fallback = fresh_full.dump(2) + "\n";
  try {
    const ordered o = ordered::parse(original);
    const Scenario loaded = scenario_from_json(full::parse(original));
    const ordered out = merge(o, to_ordered(scenario_to_json(loaded)), to_ordered(fresh_full));
    const std::string text = out.dump(2) + "\n";
    if (scenario_from_json(full::parse(text)) == s) return text;
  } catch (const std::exception&) {
  }
  return fallback;
}

}  // namespace merge::scenario
