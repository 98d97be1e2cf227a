// The search space: its files, its product and the checks of each trial.
#include "tune/search_space.hpp"

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/ini_config.hpp"
#include "registry/frontend_registry.hpp"

namespace ratslam::tune {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

void check_axis(const SearchAxis& axis, const SearchSpace& space, const std::string& where) {
  if (axis.setting != "frontend" && axis.setting.find('.') == std::string::npos)
    throw SearchSpaceError(where + ": setting '" + axis.setting +
                           "' is neither 'frontend' nor an INI key 'section.key'");
  if (axis.values.empty())
    throw SearchSpaceError(where + ": setting '" + axis.setting + "' has no values");
  for (const SearchAxis& a : space.axes)
    if (a.setting == axis.setting)
      throw SearchSpaceError(where + ": setting '" + axis.setting + "' given twice");
}

}  // namespace

std::size_t SearchSpace::trials() const {
  std::size_t n = 1;
  for (const SearchAxis& a : axes) n *= a.values.size();
  return n;
}

std::string Trial::frontend(const std::string& default_frontend) const {
  for (const auto& [setting, value] : settings)
    if (setting == "frontend") return value;
  return default_frontend;
}

SystemConfig Trial::config(const SystemConfig& base) const {
  std::vector<std::string> assignments;
  bool sets_exclude_recent = false;
  long long length = -1;
  for (const auto& [setting, value] : settings) {
    if (setting == "frontend") continue;
    assignments.push_back(setting + "=" + value);
    sets_exclude_recent = sets_exclude_recent || setting == "sequence.exclude_recent";
    if (setting == "sequence.length") {
      char* end = nullptr;
      length = std::strtoll(value.c_str(), &end, 10);
      if (end == value.c_str() || *end != '\0') length = -1;  // the parser names it below
    }
  }
  // Tune raises exclude_recent to L as `ratslam match` does (a line must not reach into the
  // query's own frames), so a length axis longer than the base's exclude_recent is a trial, not
  // an error; a space that sets exclude_recent itself is taken as it is.
  if (!sets_exclude_recent && length > base.sequence.exclude_recent)
    assignments.push_back("sequence.exclude_recent=" + std::to_string(length));
  return apply_config_overrides(base, assignments);
}

std::string Trial::label() const {
  std::string text;
  for (const auto& [setting, value] : settings)
    text += (text.empty() ? "" : " ") + setting + "=" + value;
  return text.empty() ? "(base configuration)" : text;
}

SearchSpace default_search_space() {
  SearchSpace s;
  s.axes.push_back({"frontend", {"raw", "gist", "raw+gist"}});
  s.axes.push_back({"sequence.length", {"10", "20"}});
  s.axes.push_back({"sequence.enhancement_radius", {"5", "10", "20"}});
  return s;
}

SearchSpace parse_search_space_ini(const std::string& text, const std::string& source) {
  SearchSpace space;
  std::istringstream in(text);
  std::string line;
  bool in_space = false;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::string t = trim(line);
    const std::string where = source + ":" + std::to_string(number);
    if (t.empty() || t[0] == '#' || t[0] == ';') continue;
    if (t.front() == '[') {
      if (t != "[space]")
        throw SearchSpaceError(where + ": unknown section " + t + " (only [space])");
      in_space = true;
      continue;
    }
    if (!in_space) throw SearchSpaceError(where + ": a setting before [space]");
    const auto eq = t.find('=');
    if (eq == std::string::npos)
      throw SearchSpaceError(where + ": expected 'setting = v1, v2, ...'");
    SearchAxis axis;
    axis.setting = trim(t.substr(0, eq));
    std::istringstream values(t.substr(eq + 1));
    for (std::string v; std::getline(values, v, ',');) {
      v = trim(v);
      if (v.empty()) throw SearchSpaceError(where + ": an empty value of '" + axis.setting + "'");
      axis.values.push_back(v);
    }
    check_axis(axis, space, where);
    space.axes.push_back(std::move(axis));
  }
  return space;
}

SearchSpace parse_search_space_json(const std::string& text, const std::string& source) {
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw SearchSpaceError(source + ": not JSON: " + e.what());
  }
  if (!j.is_object())
    throw SearchSpaceError(source + ": expected an object {\"setting\": [values]}");
  SearchSpace space;
  for (const auto& [setting, values] : j.items()) {
    SearchAxis axis;
    axis.setting = setting;
    if (!values.is_array()) throw SearchSpaceError(source + ": '" + setting + "' is not a list");
    for (const auto& v : values) {
      if (v.is_string())
        axis.values.push_back(v.get<std::string>());
      else if (v.is_number())
        axis.values.push_back(v.dump());
      else
        throw SearchSpaceError(source + ": '" + setting +
                               "' has a value that is neither a string nor a number");
    }
    check_axis(axis, space, source);
    space.axes.push_back(std::move(axis));
  }
  return space;
}

SearchSpace load_search_space(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SearchSpaceError(path + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  const bool json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  return json ? parse_search_space_json(text.str(), path)
              : parse_search_space_ini(text.str(), path);
}

Trial trial_of(const SearchSpace& space, std::size_t k) {
  if (k >= space.trials())
    throw SearchSpaceError("trial " + std::to_string(k) + " does not exist (the space has " +
                           std::to_string(space.trials()) + ")");
  Trial t;
  t.index = k;
  // Mixed radix, the last axis fastest.
  std::vector<std::size_t> digit(space.axes.size());
  for (std::size_t a = space.axes.size(); a-- > 0;) {
    digit[a] = k % space.axes[a].values.size();
    k /= space.axes[a].values.size();
  }
  for (std::size_t a = 0; a < space.axes.size(); ++a)
    t.settings.emplace_back(space.axes[a].setting, space.axes[a].values[digit[a]]);
  return t;
}

std::vector<Trial> enumerate_trials(const SearchSpace& space, const SystemConfig& base,
                                    const std::string& default_frontend, std::size_t max_trials) {
  for (const SearchAxis& a : space.axes)
    if (a.values.empty()) throw SearchSpaceError("setting '" + a.setting + "' has no values");
  const std::size_t n = space.trials();
  if (n > max_trials)
    throw SearchSpaceError("the search space has " + std::to_string(n) + " trials, more than " +
                           std::to_string(max_trials) + ": declare fewer values");
  std::vector<Trial> trials;
  for (std::size_t k = 0; k < n; ++k) {
    Trial t = trial_of(space, k);
    const std::string fe = t.frontend(default_frontend);
    const FrontEndEntry* e = find_front_end(fe);
    if (!e || !e->make_frame_descriptor_encoder)
      throw SearchSpaceError("trial " + std::to_string(k) + " (" + t.label() + "): front end '" +
                             fe + "' does not match sequences (valid: " +
                             join_front_end_names(sequence_matching::sequence_frontend_names()) +
                             ", or several joined by '+')");
    try {
      SystemConfig c = t.config(base);
      if (!c.sequence.enabled())
        throw SearchSpaceError("trial " + std::to_string(k) + " (" + t.label() +
                               "): sequence.length is 0 (tune matches sequences)");
    } catch (const ConfigError& e) {
      throw SearchSpaceError("trial " + std::to_string(k) + " (" + t.label() + "): " + e.what());
    }
    trials.push_back(std::move(t));
  }
  return trials;
}

}  // namespace ratslam::tune
