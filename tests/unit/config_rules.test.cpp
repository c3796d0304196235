// SPDX-License-Identifier: Apache-2.0
// The field rules (core/field.hpp) against the one list of the fields and against validate():
// every field visit_fields names has exactly one rule, and for every number the values
// validate() accepts are exactly those its rule admits (probed at and just beyond each end,
// and at NaN and infinity), with a message that quotes the rule. So the configuration
// reference, printed from the rules, states what the code does.
#include <catch2/catch.hpp>
#include <hympo/hympo.hpp>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

using namespace hympo;

namespace {

/// The numbers a rule's ends suggest: each finite end, the nearest value beyond it, NaN and
/// +-infinity (for integer fields only the values the type holds, and no NaN).
template <class T>
std::vector<double> probes(const FieldRule& r) {
  std::vector<double> v;
  auto add = [&](double x) {
    if constexpr (std::is_integral_v<T>) {
      if (!std::isfinite(x) || x < static_cast<double>(std::numeric_limits<T>::min()) ||
          x > static_cast<double>(std::numeric_limits<T>::max()) || std::abs(x) > 9.007e15 || x != std::floor(x))
        return;
    }
    v.push_back(x);
  };
  constexpr bool integral = std::is_integral_v<T>;
  if (std::isfinite(r.lo)) {
    add(r.lo);
    add(integral ? r.lo - 1 : std::nextafter(r.lo, -INFINITY));
    add(integral ? r.lo + 1 : std::nextafter(r.lo, INFINITY));
  }
  if (std::isfinite(r.hi)) {
    add(r.hi);
    add(integral ? r.hi + 1 : std::nextafter(r.hi, INFINITY));
    add(integral ? r.hi - 1 : std::nextafter(r.hi, -INFINITY));
  }
  add(INFINITY);
  add(-INFINITY);
  if constexpr (!integral) v.push_back(std::nan(""));
  return v;
}

/// The rules that involve two fields, which validate() writes out beside the table's.
bool cross_rules_hold(const AgentConfig& c) {
  return c.policy.init_std > c.policy.min_std && c.replay.capacity >= c.replay.sequence_length + 1;
}

std::string message_of(const auto& validate) {
  try {
    validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

namespace {

/// An end of an interval as the text writes it: a number, "inf", "-inf", "2^k"; nullopt for
/// a symbolic end ("sequence_length + 1", "min_std"), which validate() writes out itself.
std::optional<double> end_value(std::string t) {
  while (!t.empty() && t.front() == ' ') t.erase(t.begin());
  while (!t.empty() && t.back() == ' ') t.pop_back();
  if (t == "inf") return INFINITY;
  if (t == "-inf") return -INFINITY;
  if (t.starts_with("2^")) return std::ldexp(1.0, std::stoi(t.substr(2)));
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end && *end == '\0' && !t.empty()) return v;
  return std::nullopt;
}

/// Checks that `r.allowed` states r's interval: ">= a", "[a, b]" (any of the four brackets, also
/// inside a longer text), "x (note) or [a, b]" (x the low end), "true or false" (a bool: [0, 1]),
/// or no numbers at all (a path: no interval).
void check_text_states_interval(const FieldRule& r) {
  const std::string t(r.allowed);
  INFO(r.name << ": allowed \"" << t << "\", lo " << r.lo << (r.lo_open ? " open" : "") << ", hi " << r.hi
              << (r.hi_open ? " open" : ""));
  if (t == "true or false") {
    CHECK((r.lo == 0 && r.hi == 1 && !r.lo_open && !r.hi_open));
    return;
  }
  if (t.starts_with(">= ")) {
    CHECK(end_value(t.substr(3, t.find(' ', 3) - 3)) == r.lo);
    CHECK((!r.lo_open && r.hi == INFINITY));
    return;
  }
  const auto alt = t.find(" or [");  // "0 (automatic) or [1, 256]"
  const auto open = alt != std::string::npos ? alt + 4 : t.find_first_of("[(");
  if (open == std::string::npos) {
    CHECK((r.lo == -INFINITY && r.hi == INFINITY));
    return;
  }
  const auto comma = t.find(',', open), close = t.find_first_of("])", open);
  REQUIRE(comma != std::string::npos);
  REQUIRE(close != std::string::npos);
  const auto lo = end_value(t.substr(open + 1, comma - open - 1));
  const auto hi = end_value(t.substr(comma + 1, close - comma - 1));
  REQUIRE(hi.has_value());
  CHECK(*hi == r.hi);
  CHECK(r.hi_open == (t[close] == ')'));
  if (alt != std::string::npos) {
    CHECK(end_value(t.substr(0, t.find(' '))) == r.lo);
    CHECK(!r.lo_open);
  } else if (lo) {
    CHECK(*lo == r.lo);
    CHECK(r.lo_open == (t[open] == '('));
  }
}

}  // namespace

TEST_CASE("each rule's allowed text states its interval", "[config][rules]") {
  int checked = 0;
  for (std::span<const FieldRule> rules :
       {std::span<const FieldRule>(AgentConfig::rules), std::span<const FieldRule>(MpoConfig::rules),
        std::span<const FieldRule>(nn::AdamConfig::rules), std::span<const FieldRule>(PolicyConfig::rules),
        std::span<const FieldRule>(QConfig::rules), std::span<const FieldRule>(ReplayConfig::rules),
        std::span<const FieldRule>(TrainOptions::rules)})
    for (const FieldRule& r : rules) {
      check_text_states_interval(r);
      ++checked;
    }
  CHECK(checked == 51);  // 9 + 18 + 4 + 6 + 2 + 3 + 9
  // The text test catches a rule whose interval and words disagree.
  FieldRule wrong{.name = "x", .lo = 0, .hi = 1, .hi_open = true, .allowed = "[0, 1]"};
  CHECK_FALSE(wrong.admits(1.0));
  CHECK(end_value("2^40") == 1099511627776.0);
  CHECK(!end_value("sequence_length + 1"));
}

TEST_CASE("every AgentConfig field has one rule, and every rule is a field", "[config][rules]") {
  std::map<std::string, int> visited;
  const AgentConfig defaults{};
  visit_fields(defaults, [&](const std::string& n, const auto&) {
    ++visited[n];
    INFO(n);
    const FieldRule* r = AgentConfig::field_rule(n);
    REQUIRE(r != nullptr);
    CHECK(!r->allowed.empty());
    CHECK(!r->meaning.empty());
  });
  // Each table's rules are fields: a rule whose field was renamed or removed fails here.
  auto all_visited = [&](std::string_view part, std::span<const FieldRule> rules) {
    for (const FieldRule& r : rules) {
      const std::string name = part.empty() ? std::string(r.name) : std::string(part) + "." + std::string(r.name);
      INFO(name);
      CHECK(visited[name] == 1);
    }
  };
  all_visited("", AgentConfig::rules);
  all_visited("mpo", MpoConfig::rules);
  all_visited("mpo.policy_optimizer", nn::AdamConfig::rules);
  all_visited("mpo.critic_optimizer", nn::AdamConfig::rules);
  all_visited("mpo.dual_optimizer", nn::AdamConfig::rules);
  all_visited("policy", PolicyConfig::rules);
  all_visited("critic", QConfig::rules);
  all_visited("replay", ReplayConfig::rules);
  for (const auto& [name, count] : visited) {
    INFO(name);
    CHECK(count == 1);
  }
  CHECK(AgentConfig::field_rule("mpo.no_such_field") == nullptr);
  CHECK(AgentConfig::field_rule("nowhere.epsilon") == nullptr);
}

TEST_CASE("AgentConfig::validate accepts exactly what each number's rule admits", "[config][rules]") {
  for (const AgentConfig& base : {AgentConfig{}, AgentConfig::small()}) {
    std::vector<std::string> names;
    visit_fields(base, [&](const std::string& n, const auto&) { names.push_back(n); });
    int probed = 0;
    for (const std::string& name : names) {
      AgentConfig c = base;
      visit_fields(c, [&](const std::string& n, auto& field) {
        using T = std::remove_cvref_t<decltype(field)>;
        if (n != name) return;
        const FieldRule& r = *AgentConfig::field_rule(n);
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
          const T saved = field;
          CHECK(r.admits(static_cast<double>(saved)));  // the default is allowed
          for (double v : probes<T>(r)) {
            field = static_cast<T>(v);
            const bool expect = r.admits(v) && cross_rules_hold(c);
            const std::string m = message_of([&] { c.validate(); });
            INFO(n << " = " << v << ": " << m);
            CHECK(m.empty() == expect);
            if (!r.admits(v)) {  // the message names the field and quotes its rule
              CHECK(m.find("AgentConfig." + n + " = ") != std::string::npos);
              CHECK(m.find("allowed: " + std::string(r.allowed)) != std::string::npos);
            }
            ++probed;
          }
          field = saved;
        } else if constexpr (std::is_same_v<T, std::vector<Index>>) {  // layer widths: each entry
          const T saved = field;
          for (double v : probes<Index>(r)) {
            field = {static_cast<Index>(v)};
            const std::string m = message_of([&] { c.validate(); });
            INFO(n << " = {" << v << "}: " << m);
            CHECK(m.empty() == r.admits(v));
            ++probed;
          }
          field = {};
          const std::string m = message_of([&] { c.validate(); });
          CHECK(m == "AgentConfig." + n + " is empty; allowed: " + std::string(r.allowed));
          field = saved;
        }
      });
    }
    CHECK(probed > 150);
  }
}

TEST_CASE("TrainOptions::validate accepts exactly what each number's rule admits", "[config][rules]") {
  std::vector<std::string> names;
  const TrainOptions defaults{};
  visit_fields(defaults, [&](const std::string& n, const auto&) { names.push_back(n); });
  for (const std::string& name : names) {
    INFO(name);
    REQUIRE(detail::find_rule(TrainOptions::rules, name) != nullptr);
    TrainOptions o;
    visit_fields(o, [&](const std::string& n, auto& field) {
      using T = std::remove_cvref_t<decltype(field)>;
      if (n != name) return;
      if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
        const FieldRule& r = *detail::find_rule(TrainOptions::rules, n);
        for (double v : probes<T>(r)) {
          field = static_cast<T>(v);
          const std::string m = message_of([&] { o.validate(); });
          INFO(n << " = " << v << ": " << m);
          CHECK(m.empty() == r.admits(v));
          if (!r.admits(v)) CHECK(m.find("allowed: " + std::string(r.allowed)) != std::string::npos);
        }
      }
    });
  }
  // The learner's own entry point checks the same rule.
  CHECK(mpo::StepThreads::rule.name == "learner_threads");
  CHECK(detail::find_rule(TrainOptions::rules, "learner_threads")->allowed == mpo::StepThreads::rule.allowed);
}

TEST_CASE("the replay's rules hold for a SequenceReplay and a RateLimiter made by hand", "[config][rules]") {
  using Space = HybridSpace<Continuous<1>, Categorical<2>>;
  CHECK_THROWS_WITH((SequenceReplay<Space>(3, 6, 6)),
                    Catch::Equals("SequenceReplay.capacity = 6 is invalid; allowed: [sequence_length + 1, 2^40]"));
  CHECK_THROWS_WITH((SequenceReplay<Space>(3, 100, 0)),
                    Catch::Equals("SequenceReplay.sequence_length = 0 is invalid; allowed: [1, 10000]"));
  CHECK_THROWS_WITH((SequenceReplay<Space>(0, 100, 5)),
                    Catch::Equals("SequenceReplay.observation_dims = 0 is invalid; allowed: >= 1"));
  CHECK_NOTHROW(SequenceReplay<Space>(3, 7, 6));
  CHECK_THROWS_WITH(RateLimiter(-1e-7, 0),
                    Catch::Equals("RateLimiter.max_transition_use = -1e-07 is invalid; allowed: [0, inf) (0: no cap)"));
  CHECK_THROWS_AS(RateLimiter(std::nan(""), 0), ConfigError);
  CHECK_NOTHROW(RateLimiter(0, 0));
}
