// SearchSpace: what `ratslam tune` tries. Each axis is one setting and the values it takes; the
// trials are every combination (the axes' product, in a fixed order: the first axis varies
// slowest), numbered from 0. A setting is `frontend` (any --frontend that matches sequences,
// fused ones such as raw+gist included) or an INI key `section.key` (the `--set` form, e.g.
// `sequence.length`, `ratslam.template_x_size`), applied to the base configuration as --set
// applies it, so every value is checked as the INI parser checks it.
//
// Declared in a file: INI (one `[space]` section, `setting = value, value, ...` per line) or
// JSON (`{"setting": [value, ...], ...}`, values as strings or numbers).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "config/system_config.hpp"

namespace ratslam::tune {

//! A search space that cannot be used (bad file, unknown setting, a value the setting refuses,
//! too many trials); what() names the file, the setting and the value.
class SearchSpaceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SearchAxis {
  std::string setting;              //!< "frontend" or "section.key"
  std::vector<std::string> values;  //!< at least one
};

struct SearchSpace {
  std::vector<SearchAxis> axes;
  //! Trials in the product (1 for no axes: the base configuration alone).
  std::size_t trials() const;
};

//! One combination: (setting, value) per axis, in axis order.
struct Trial {
  std::size_t index = 0;
  std::vector<std::pair<std::string, std::string>> settings;
  //! The front end (the `frontend` setting, else `default_frontend`).
  std::string frontend(const std::string& default_frontend) const;
  //! `base` with every INI setting applied (apply_config_overrides); throws ConfigError. A
  //! sequence.length above the base's exclude_recent raises exclude_recent to it (as tune's
  //! matching does) unless the trial sets exclude_recent itself.
  SystemConfig config(const SystemConfig& base) const;
  //! "frontend=raw sequence.length=10" (the table's and the log's form).
  std::string label() const;
};

//! The space `ratslam tune` searches without --space: front end raw, gist and raw+gist x
//! sequence length 10, 20 x enhancement radius 5, 10, 20 (18 trials, three encodings; timed on
//! Gardens Point in docs/results.md). Template size, patch normalisation, shifts, speeds,
//! exclude_recent and any other INI key are declared with --space.
SearchSpace default_search_space();
//! Reads an INI or JSON space (by extension: .json is JSON, anything else INI).
SearchSpace load_search_space(const std::string& path);
//! Parses INI text ([space] section); `source` names it in errors.
SearchSpace parse_search_space_ini(const std::string& text, const std::string& source);
//! Parses JSON text.
SearchSpace parse_search_space_json(const std::string& text, const std::string& source);

//! Trial k of the product (k < space.trials()).
Trial trial_of(const SearchSpace& space, std::size_t k);
//! Every trial, each checked against `base` (its configuration must parse and validate, its
//! front end must match sequences). Throws SearchSpaceError naming the first bad trial, or for
//! more than max_trials.
std::vector<Trial> enumerate_trials(const SearchSpace& space, const SystemConfig& base,
                                    const std::string& default_frontend,
                                    std::size_t max_trials = 10000);

}  // namespace ratslam::tune
