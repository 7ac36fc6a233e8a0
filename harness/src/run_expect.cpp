// A scenario's methods and `expect` block, checked before a run and evaluated after it.
#include <iomanip>
#include <sstream>

#include "ades/harness/run_loop.hpp"
#include "run_report.hpp"

namespace ades::harness {
namespace {

const nlohmann::json* lookup(const nlohmann::json& j, const std::string& dotted) {
  const nlohmann::json* cur = &j;
  size_t start = 0;
  while (start <= dotted.size()) {
    const size_t dot = std::min(dotted.find('.', start), dotted.size());
    const std::string key = dotted.substr(start, dot - start);
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    start = dot + 1;
  }
  return cur;
}

void listNumbers(const nlohmann::json& j, const std::string& prefix,
                 std::vector<std::string>& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
    if (it->is_object())
      listNumbers(*it, path, out);
    else if (it->is_number() || it->is_null())
      out.push_back(path);
  }
}

bool isNumber(const nlohmann::json* v) {
  return v && (v->is_number() || v->is_null());
}

// The schema of a run of these methods: metricsJson of an empty result.
nlohmann::json schemaOf(const sim::Scenario& sc, const MethodSelection& methods) {
  RunResult r;
  r.methods = methods;
  return metricsJson(r, sc);
}

// The first method whose metrics hold the path (it must run for the expectation to mean
// anything); empty when none does.
std::string methodOf(const sim::Scenario& sc, const std::string& metric) {
  for (const auto& m : laneMethods())
    if (isNumber(lookup(schemaOf(sc, MethodSelection{{m.name}, {}}), metric))) return m.name;
  for (const auto& d : signDetectors())
    if (isNumber(lookup(schemaOf(sc, MethodSelection{{}, {d.name}}), metric))) return d.name;
  return "";
}

}  // namespace

MethodSelection resolveMethods(const sim::Scenario& sc, const std::optional<MethodSelection>& cli) {
  if (cli) return *cli;
  if (sc.methods.empty()) return defaultMethods();
  std::vector<std::string> names;
  for (const auto& m : sc.methods) {
    try {
      parseMethods({m.name});
    } catch (const std::invalid_argument& e) {
      throw sim::ScenarioError(sc.source_file, m.line, m.column, "methods", e.what());
    }
    names.push_back(m.name);
  }
  return parseMethods(names);
}

void validateExpectations(const sim::Scenario& sc) {
  validateExpectations(sc, resolveMethods(sc));
}

void validateExpectations(const sim::Scenario& sc, const MethodSelection& methods) {
  const nlohmann::json schema = schemaOf(sc, methods);
  for (const auto& x : sc.expectations) {
    if (isNumber(lookup(schema, x.metric))) continue;
    const std::string owner = methodOf(sc, x.metric);
    if (!owner.empty())
      throw sim::ScenarioError(sc.source_file, x.line, x.column, "expect." + x.metric,
                               "metric of method '" + owner + "', which does not run (methods: " +
                                   methods.str() + "); add it to `methods` or --methods");
    std::vector<std::string> known;
    listNumbers(schemaOf(sc, allMethods()), "", known);
    std::string list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    throw sim::ScenarioError(sc.source_file, x.line, x.column, "expect." + x.metric,
                             "unknown metric; expected one of: " + list);
  }
}

std::vector<ExpectationResult> checkExpectations(const sim::Scenario& sc, const RunResult& r) {
  const nlohmann::json m = metricsJson(r, sc);
  std::vector<ExpectationResult> out;
  for (const auto& x : sc.expectations) {
    ExpectationResult e;
    e.expectation = x;
    const nlohmann::json* v = lookup(m, x.metric);
    e.value = v && v->is_number() ? v->get<double>() : NAN;
    e.passed = std::isfinite(e.value) && e.value >= x.min && e.value <= x.max;
    out.push_back(e);
  }
  return out;
}

void printExpectations(const std::vector<ExpectationResult>& results, std::ostream& os) {
  if (results.empty()) return;
  os << "\nexpectations\n";
  for (const auto& e : results) {
    std::ostringstream bound;
    if (std::isfinite(e.expectation.min)) bound << ">= " << e.expectation.min;
    if (std::isfinite(e.expectation.min) && std::isfinite(e.expectation.max)) bound << " and ";
    if (std::isfinite(e.expectation.max)) bound << "<= " << e.expectation.max;
    os << "  " << (e.passed ? "PASS  " : "FAIL  ") << std::left << std::setw(28)
       << e.expectation.metric << std::right << std::setw(10) << std::fixed << std::setprecision(4)
       << e.value << std::defaultfloat << "  (" << bound.str() << ")\n";
  }
}

}  // namespace ades::harness
